// The editor's changes to a scenario (openapi.yaml, Scenario), as functions of a copy of its
// parsed JSON: each changes only the members it names, so that everything else in the
// document (fields the editor does not show, unknown ones too) stays as it was. No DOM here.
'use strict';

const ScenarioEdit = (() => {
  // The examples' origin, at sea in the western Baltic: a fresh map's first buoy sets it.
  const DEFAULT_ORIGIN = { lat: 54.5, lon: 10.4 };
  const DEFAULT_DATA_BITS = 1e8;
  const DEFAULT_BATTERY_J = 40000;
  // Each mission type's members (openapi.yaml, TransitMission ... FleetMission). Switching
  // type drops the old type's members the new one lacks; members of no type are kept.
  const MISSION_MEMBERS = {
    transit: ['type', 'start', 'end', 'duration_s', 'start_velocity', 'end_velocity'],
    cyclical: ['type', 'laps', 'pattern', 'center', 'start'],
    tour: ['type', 'start', 'end', 'loiter_bits', 'cluster_radius_m'],
    fleet: ['type', 'uavs', 'objective', 'loiter_bits', 'cluster_radius_m'],
  };
  // The speed envelope of each airframe preset (docs/model.md, "Defaults"; the realistic small
  // fixed wing of examples/small_fixed_wing_6G_wind5_M15.json and api/airframe.h's limits).
  // The paper's are the defaults, so choosing it removes the three from `params`.
  const PRESETS = {
    paper: { label: "the paper's envelope (stall 3, limit 100 m/s, 5 m/s²)",
             values: { v_stall: 3, v_max: 100, a_max: 5 } },
    small_fixed_wing: { label: 'realistic small fixed wing (stall 12, limit 30 m/s, 4 m/s²)',
                        values: { v_stall: 12, v_max: 30, a_max: 4 } },
  };
  const ENVELOPE = ['v_stall', 'v_max', 'a_max'];

  const round = (v, decimals) => Number(v.toFixed(decimals));
  const isObject = (v) => v !== null && typeof v === 'object' && !Array.isArray(v);

  // A position written as the old one was: [x, y] metres, or {lat, lon} through the frame.
  function position(old, at, frame) {
    if (isObject(old) && 'lat' in old && frame) {
      const g = frame.toGeo(at);
      return { lat: round(g.lat, 7), lon: round(g.lon, 7) };
    }
    return [round(at[0], 1), round(at[1], 1)];
  }

  const fresh = () => ({ origin: { ...DEFAULT_ORIGIN }, buoys: [], mission: { type: 'cyclical' } });

  function nextId(items, prefix) {
    const taken = new Set(items.map((b, i) => (b && b.id) || `${prefix}${i + 1}`));
    let n = items.length + 1;
    while (taken.has(`${prefix}${n}`)) n += 1;
    return `${prefix}${n}`;
  }

  function addBuoy(s, at, frame) {
    if (!Array.isArray(s.buoys)) s.buoys = [];
    const like = s.buoys.find((b) => b && b.position);
    s.buoys.push({ id: nextId(s.buoys, 'b'), position: position(like && like.position, at, frame),
                   data_bits: DEFAULT_DATA_BITS });
  }

  function addAircraft(s, at, frame) {
    s.mission = isObject(s.mission) ? s.mission : { type: 'fleet' };
    if (!Array.isArray(s.mission.uavs)) s.mission.uavs = [];
    s.mission.uavs.push({ id: nextId(s.mission.uavs, 'uav'), start: position(null, at, frame),
                          battery_J: DEFAULT_BATTERY_J });
  }

  // A marker dragged to `at` (target: {kind: buoy|start|end|uav, index}).
  function move(s, target, at, frame) {
    const m = isObject(s.mission) ? s.mission : (s.mission = {});
    if (target.kind === 'buoy' && s.buoys[target.index])
      s.buoys[target.index].position = position(s.buoys[target.index].position, at, frame);
    else if (target.kind === 'uav' && m.uavs && m.uavs[target.index])
      m.uavs[target.index].start = position(m.uavs[target.index].start, at, frame);
    else if (target.kind === 'start' || target.kind === 'end')
      m[target.kind] = position(m[target.kind], at, frame);
  }

  // Where a new start or end goes: beside the buoys, west or east of them.
  function besideBuoys(s, side, local) {
    const points = (s.buoys || []).map((b) => b && local(b.position)).filter(Boolean);
    if (!points.length) return [side * 1000, 0];
    const xs = points.map((p) => p[0]);
    const y = points.reduce((sum, p) => sum + p[1], 0) / points.length;
    return [round((side < 0 ? Math.min(...xs) : Math.max(...xs)) + side * 500, 1), round(y, 1)];
  }

  function setMissionType(s, type, local) {
    const old = isObject(s.mission) ? s.mission : {};
    if (old.type === type) return;
    const known = new Set(Object.values(MISSION_MEMBERS).flat());
    const mission = { type };
    for (const [k, v] of Object.entries(old))
      if (k !== 'type' && (!known.has(k) || MISSION_MEMBERS[type].includes(k))) mission[k] = v;
    const launch = old.start ?? (old.uavs && old.uavs[0] && old.uavs[0].start) ??
      besideBuoys(s, -1, local);
    if (type === 'transit' || type === 'tour') {
      mission.start = mission.start ?? launch;
      mission.end = mission.end ?? besideBuoys(s, +1, local);
    }
    if (type === 'fleet' && !Array.isArray(mission.uavs))
      mission.uavs = [{ id: 'uav1', start: launch, battery_J: DEFAULT_BATTERY_J }];
    s.mission = mission;
  }

  // {fromDeg, speed, std, ensemble} of the scenario's wind, whichever way it is given.
  function windOf(s) {
    const w = isObject(s.wind) ? s.wind : {};
    const u = isObject(w.uncertainty) ? w.uncertainty : {};
    let fromDeg = Number.isFinite(w.from_deg) ? w.from_deg : null;
    let speed = Number.isFinite(w.speed) ? w.speed : null;
    if (Array.isArray(w.velocity) && w.velocity.length === 2) {
      // velocity is where the air moves to; from_deg where it comes from, clockwise from north.
      const [vx, vy] = w.velocity;
      speed = Math.hypot(vx, vy);
      fromDeg = speed > 0 ? round(((Math.atan2(-vx, -vy) * 180) / Math.PI + 360) % 360, 1) : null;
    }
    const std = Number.isFinite(u.std_mps) ? u.std_mps
      : Array.isArray(u.std_mps) ? Math.max(...u.std_mps) : null;
    return { fromDeg, speed, std, ensemble: Array.isArray(u.samples) };
  }

  // The wind as speed and from_deg (a velocity given before is replaced by them).
  function setWind(s, { fromDeg, speed }) {
    const w = isObject(s.wind) ? s.wind : (s.wind = {});
    const now = windOf(s);
    delete w.velocity;
    w.speed = speed ?? now.speed ?? 0;
    w.from_deg = fromDeg ?? now.fromDeg ?? 0;
  }

  // wind.uncertainty.std_mps, or none (null): the uncertainty's other members stay.
  function setUncertainty(s, std) {
    const w = isObject(s.wind) ? s.wind : null;
    if (!w && std === null) return;
    if (!w) setWind(s, {});
    const u = isObject(s.wind.uncertainty) ? s.wind.uncertainty : {};
    if (std === null) delete u.std_mps;
    else u.std_mps = std;
    if (Object.keys(u).length === 0 || (!('std_mps' in u) && !('samples' in u)))
      delete s.wind.uncertainty;
    else s.wind.uncertainty = u;
  }

  // The preset whose envelope the scenario's params give (defaults: the paper's), or 'custom'.
  function presetOf(s) {
    const params = isObject(s.params) ? s.params : {};
    for (const [name, preset] of Object.entries(PRESETS))
      if (ENVELOPE.every((k) => (params[k] ?? PRESETS.paper.values[k]) === preset.values[k]))
        return name;
    return 'custom';
  }

  function setPreset(s, name) {
    const params = isObject(s.params) ? s.params : {};
    for (const k of ENVELOPE)
      if (name === 'paper') delete params[k];
      else params[k] = PRESETS[name].values[k];
    if (Object.keys(params).length) s.params = params;
    else delete s.params;
  }

  return { DEFAULT_ORIGIN, PRESETS, MISSION_MEMBERS, fresh, addBuoy, addAircraft, move,
           setMissionType, windOf, setWind, setUncertainty, presetOf, setPreset };
})();
