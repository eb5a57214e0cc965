// Plan documents (openapi.yaml, Plan and ReplanAnswer) as what the map draws:
// [{key, label, colour, tracks: [[[x, y], ...], ...], buoys: [{id, position: [x, y]}]}],
// in the local frame (metres), as MapView.setPlans takes them.
'use strict';

const PlanTracks = (() => {
  // The server's fleet palette (api/fleet_plan.cpp): an aircraft has one colour in the page's
  // table, on the map and in the SVG and KML downloads.
  const COLOURS = ['#4e79a7', '#f28e2b', '#e15759', '#76b7b2', '#59a14f', '#edc948', '#b07aa1',
                   '#ff9da7', '#9c755f', '#bab0ac'];

  const points = (trajectory) =>
    (Array.isArray(trajectory) ? trajectory : []).map((p) => [p.x, p.y]);

  // A plan's points (metres about its own origin) in the map's frame (MapGeo.frame), through
  // latitude and longitude: plans of other origins, or none, share one map. Unchanged when
  // either has no origin, or both the same.
  function reframer(plan, into) {
    const from = plan.origin;
    if (!into || !from || (from.lat === into.origin.lat && from.lon === into.origin.lon))
      return (p) => p;
    const own = MapGeo.frame(from);
    return (p) => {
      const g = own.toGeo(p);
      return into.toLocal(g.lon, g.lat);
    };
  }

  const inFrame = (entry, move) => ({
    ...entry,
    tracks: entry.tracks.map((t) => t.map(move)),
    buoys: entry.buoys.map((b) => ({ ...b, position: move(b.position) })),
  });

  // A flight's tracks: a cyclical plan's entry leg (from the mission's start, or a replan's
  // rest of the current lap) and its one lap, flown `laps` times over the same track; a
  // transit's or a tour's whole flight (a tour's `trajectory` holds every leg and lap).
  function flightTracks(plan) {
    const tracks = [];
    if (plan.entry) tracks.push(points(plan.entry.trajectory));
    tracks.push(points(plan.trajectory));
    return tracks.filter((t) => t.length >= 2);
  }

  const buoysOf = (plan, ids = null) => (plan.buoys || [])
    .filter((b) => ids === null || ids.includes(b.id))
    .filter((b) => Array.isArray(b.position))
    .map((b) => ({ id: b.id, position: b.position }));

  function defaultLabel(plan) {
    const type = plan.mission ? plan.mission.type : 'plan';
    if (plan.replan) return `rest of the mission from t = ${Math.round(plan.replan.from_time_s)} s`;
    if (type === 'cyclical' && plan.laps) return `cyclical, ${plan.laps} laps of ${plan.pattern}`;
    return type;
  }

  // One plan: one entry, or for a fleet one per aircraft with a tour (an aircraft with nothing
  // to do has no plan and no track), each in its own colour, from COLOURS[colourIndex] on.
  // options: {key = 'plan', label (default: its mission), colourIndex = 0, into: the map's
  // frame (MapView.frame()), null to draw in the plan's own}.
  function of(plan, { key = 'plan', label = null, colourIndex = 0, into = null } = {}) {
    if (!plan || typeof plan !== 'object') return [];
    const move = reframer(plan, into);
    return entriesOf(plan, key, label ?? defaultLabel(plan), colourIndex)
      .map((entry) => inFrame(entry, move));
  }

  function entriesOf(plan, key, label, colourIndex) {
    if (Array.isArray(plan.fleet)) {
      // Colours by the aircraft's place in the fleet, idle ones included, as the server's.
      return plan.fleet.map((part, i) => part.plan && {
        key: `${key}/${part.uav}`,
        label: `${label}: ${part.uav}`,
        colour: COLOURS[(colourIndex + i) % COLOURS.length],
        tracks: flightTracks(part.plan),
        buoys: buoysOf(plan, part.buoys),
      }).filter(Boolean);
    }
    return [{ key, label, colour: COLOURS[colourIndex % COLOURS.length],
              tracks: flightTracks(plan), buoys: buoysOf(plan) }];
  }

  // Several plans on one map (a comparison): [{key, label, plan}] -> entries, colours in turn
  // across all of them (a fleet's aircraft take one each), in the frame `into` (see of()).
  function compare(items, into = null) {
    const entries = [];
    let colourIndex = 0;
    for (const { key, label, plan } of items) {
      entries.push(...of(plan, { key, label, colourIndex, into }));
      colourIndex += Array.isArray(plan && plan.fleet) ? plan.fleet.length : 1;
    }
    return entries;
  }

  return { COLOURS, of, compare };
})();
