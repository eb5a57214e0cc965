// The scenario's map: an SVG in the scenario's local frame (x east, y north, metres about its
// `origin`), with the coastlines and a lon/lat graticule when it has an origin (a metre grid
// when not), a scale bar, the origin, the scenario's buoys and launch points, and plans drawn
// over it in their colours. Pan by dragging, zoom by wheel, the +/- buttons or the keyboard.
// It edits nothing itself: it reports clicks and drags to onEdit's callback (editor.js).
'use strict';

const MapView = (() => {
  const { html, svg } = Dom;
  const DRAG_PX = 4; // a press that moves less is a click
  const MIN_M_PER_PX = 0.05;
  const MAX_VIEW_M = 1.2e6; // the coastlines end ~550 km from the origin (map_geo.js)

  const pointsOf = (line) => line.map(([x, y]) => `${x.toFixed(1)},${y.toFixed(1)}`).join('L');
  const pathOf = (lines, closed) => lines.filter((l) => l.length >= 2)
    .map((l) => `M${pointsOf(l)}${closed ? 'Z' : ''}`)
    .join('');

  const isPoint = (p) => Array.isArray(p) && p.length === 2 && p.every(Number.isFinite);
  const isLatLon = (p) => p && typeof p === 'object' && Number.isFinite(p.lat) &&
    Number.isFinite(p.lon);
  const validOrigin = (o) => isLatLon(o) && Math.abs(o.lat) <= 90 && Math.abs(o.lon) <= 180;

  // The scenario's points to draw, each with what an edit of it names: buoys, the mission's
  // start and end, each fleet aircraft's start.
  function markersOf(scenario, local) {
    const markers = [];
    const add = (target, label, position) => {
      const at = local(position);
      if (at) markers.push({ target, label, at });
    };
    (Array.isArray(scenario.buoys) ? scenario.buoys : []).forEach((b, i) =>
      b && add({ kind: 'buoy', index: i }, b.id || `b${i + 1}`, b.position));
    const mission = scenario.mission || {};
    add({ kind: 'start' }, 'start', mission.start);
    add({ kind: 'end' }, 'end', mission.end);
    (Array.isArray(mission.uavs) ? mission.uavs : []).forEach((u, i) =>
      u && add({ kind: 'uav', index: i }, u.id || `uav ${i + 1}`, u.start));
    return markers;
  }

  function create(container) {
    const root = html('div', { class: 'map-view' });
    const box = svg('svg', { class: 'map', tabindex: '0', role: 'img',
      'aria-label': 'Map of the scenario: drag to pan, wheel or + and - to zoom, arrows to pan' });
    const layers = {};
    for (const name of ['sea', 'world', 'overlay', 'scale'])
      layers[name] = box.appendChild(svg('g', { class: `map-${name}` }));
    layers.sea.append(svg('rect', { class: 'map-sea', x: 0, y: 0, width: '100%', height: '100%' }));
    for (const name of ['land', 'grid', 'plans'])
      layers[name] = layers.world.appendChild(svg('g', { class: `map-${name}` }));
    const controls = html('div', { class: 'map-controls' });
    const button = (label, text, action) => {
      const b = controls.appendChild(html('button', { type: 'button', 'aria-label': label }, text));
      b.addEventListener('click', action);
    };
    const note = html('p', { class: 'map-note', role: 'status' });
    const legend = html('ul', { class: 'map-legend', 'aria-label': 'Plans on the map' });
    root.append(box, controls, note, legend);
    container.append(root);

    const state = {
      scenario: null, origin: null, frame: null, land: [], landKey: null, world: null,
      plans: [], view: null, size: { w: 0, h: 0 }, edit: () => {}, drag: null,
      fallbackOrigin: null,
    };

    // --- the frame ------------------------------------------------------------------------
    const local = (p) => {
      if (isPoint(p)) return p;
      if (isLatLon(p) && state.frame) return state.frame.toLocal(p.lon, p.lat);
      return null;
    };
    const toScreen = ([x, y]) => {
      const { cx, cy, m } = state.view;
      return [state.size.w / 2 + (x - cx) / m, state.size.h / 2 - (y - cy) / m];
    };
    const fromScreen = ([sx, sy]) => {
      const { cx, cy, m } = state.view;
      return [cx + (sx - state.size.w / 2) * m, cy - (sy - state.size.h / 2) * m];
    };
    // Within the SVG's content box (its border excluded), where the drawing's (0, 0) is.
    const eventPoint = (e) => {
      const r = box.getBoundingClientRect();
      return [e.clientX - r.left - box.clientLeft, e.clientY - r.top - box.clientTop];
    };

    // --- drawing --------------------------------------------------------------------------
    function drawLand() {
      const key = state.origin && state.world ? `${state.origin.lat},${state.origin.lon}` : null;
      if (key === state.landKey) return;
      state.landKey = key;
      state.land = key ? MapGeo.landNear(state.world, state.frame) : [];
      layers.land.replaceChildren();
      if (state.land.length)
        layers.land.append(svg('path', { class: 'map-coast', d: pathOf(state.land, true),
                                         'fill-rule': 'evenodd' }));
      box.dataset.landRings = String(state.land.length);
    }

    function visibleBox() {
      const { w, h } = state.size;
      const corners = [[0, 0], [w, 0], [0, h], [w, h], [w / 2, 0], [w / 2, h], [0, h / 2],
                       [w, h / 2]].map((s) => state.frame.toGeo(fromScreen(s)));
      const region = MapGeo.region(state.origin);
      const lons = corners.map((g) => g.lon);
      const lats = corners.map((g) => g.lat);
      return { west: Math.max(region.west, Math.min(...lons)),
               east: Math.min(region.east, Math.max(...lons)),
               south: Math.max(region.south, Math.min(...lats)),
               north: Math.min(region.north, Math.max(...lats)) };
    }

    // Meridians and parallels with the origin; a metre grid without one.
    function drawGrid() {
      const labels = [];
      const lines = [];
      if (state.frame) {
        const geoBox = visibleBox();
        const middle = [(geoBox.west + geoBox.east) / 2, (geoBox.south + geoBox.north) / 2];
        for (const line of MapGeo.graticule(geoBox)) {
          lines.push(line.points.map(([lon, lat]) => state.frame.toLocal(lon, lat)));
          const digits = Math.max(0, -Math.floor(Math.log10(line.step) + 1e-9));
          const meridian = line.kind === 'meridian';
          const at = toScreen(meridian ? state.frame.toLocal(line.value, middle[1])
                                       : state.frame.toLocal(middle[0], line.value));
          const text = `${Math.abs(line.value).toFixed(digits)}° ${meridian
            ? (line.value < 0 ? 'W' : 'E') : (line.value < 0 ? 'S' : 'N')}`;
          labels.push(meridian ? svg('text', { x: at[0] + 3, y: 12 }, text)
                               : svg('text', { x: 4, y: at[1] - 3 }, text));
        }
      } else {
        const [x0, y1] = fromScreen([0, 0]);
        const [x1, y0] = fromScreen([state.size.w, state.size.h]);
        const step = MapGeo.niceStep(Math.max(x1 - x0, y1 - y0) / 6);
        for (let x = Math.ceil(x0 / step) * step; x <= x1; x += step)
          lines.push([[x, y0], [x, y1]]);
        for (let y = Math.ceil(y0 / step) * step; y <= y1; y += step)
          lines.push([[x0, y], [x1, y]]);
      }
      layers.grid.replaceChildren(svg('path', { class: 'map-graticule', d: pathOf(lines, false) }));
      const labelGroup = svg('g', { class: 'map-grid-labels' });
      labelGroup.append(...labels);
      layers.grid.dataset.lines = String(lines.length);
      return labelGroup;
    }

    function drawPlans() {
      layers.plans.replaceChildren();
      legend.replaceChildren();
      for (const plan of state.plans) {
        const g = layers.plans.appendChild(svg('g', { class: 'map-plan', 'data-key': plan.key }));
        g.append(svg('path', { class: 'map-track', stroke: plan.colour,
                               d: pathOf(plan.tracks || [], false) }));
        const item = legend.appendChild(html('li', { 'data-key': plan.key }));
        item.append(html('span', { class: 'swatch', style: `background:${plan.colour}` }),
                    document.createTextNode(plan.label));
      }
      legend.hidden = state.plans.length === 0;
    }

    function markerShape(marker) {
      const [x, y] = toScreen(marker.at);
      const kind = marker.target.kind;
      const g = svg('g', { class: `map-marker ${kind}`,
                           transform: `translate(${x.toFixed(1)},${y.toFixed(1)})`,
                           'data-kind': kind, 'data-index': marker.target.index ?? '' });
      if (kind === 'buoy') g.append(svg('circle', { r: 7 }));
      else if (kind === 'end') g.append(svg('rect', { x: -6, y: -6, width: 12, height: 12 }));
      else g.append(svg('path', { d: 'M0,-9L8,6L-8,6Z' }));
      g.append(svg('text', { x: 10, y: -8 }, marker.label));
      const [mx, my] = marker.at.map((v) => v.toFixed(0));
      g.append(svg('title', {}, `${marker.label}: x ${mx} m, y ${my} m (drag to move)`));
      return g;
    }

    function drawOverlay(gridLabels) {
      layers.overlay.replaceChildren(gridLabels);
      for (const plan of state.plans)
        for (const b of plan.buoys || []) {
          const [x, y] = toScreen(b.position);
          layers.overlay.append(svg('circle', { class: 'map-plan-buoy', cx: x, cy: y, r: 11,
                                                stroke: plan.colour }));
        }
      if (state.origin || state.scenario) {
        const [x, y] = toScreen([0, 0]);
        layers.overlay.append(svg('path', { class: 'map-origin',
                                            d: `M${x - 8},${y}h16M${x},${y - 8}v16` }));
      }
      const markers = state.scenario ? markersOf(state.scenario, local) : [];
      layers.overlay.append(...markers.map(markerShape));
    }

    function drawScale() {
      const metres = MapGeo.niceStep(80 * state.view.m);
      const px = metres / state.view.m;
      const y = state.size.h - 10;
      const words = metres >= 1000 ? `${metres / 1000} km` : `${metres} m`;
      layers.scale.replaceChildren(
        svg('path', { class: 'map-scale-bar', d: `M10,${y - 5}v5h${px.toFixed(1)}v-5` }),
        svg('text', { x: 10 + px / 2, y: y - 8, 'text-anchor': 'middle' }, words));
      layers.scale.dataset.metres = String(metres);
    }

    function draw() {
      state.size = { w: box.clientWidth || 600, h: box.clientHeight || 400 };
      if (!state.view) fit();
      const { cx, cy, m } = state.view;
      layers.world.setAttribute('transform', `translate(${state.size.w / 2},${state.size.h / 2}) ` +
        `scale(${1 / m},${-1 / m}) translate(${-cx},${-cy})`);
      drawLand();
      drawOverlay(drawGrid());
      drawScale();
      note.textContent = !state.origin
        ? 'No origin: a metre grid. Coastlines need the scenario\'s origin {lat, lon} ' +
          '(placing the first buoy on a fresh map sets one).'
        : !state.world ? 'Loading the coastlines…' : '';
      note.hidden = note.textContent === '';
    }

    // --- the view ---------------------------------------------------------------------------
    function setView(cx, cy, m) {
      const largest = MAX_VIEW_M / Math.max(state.size.w, state.size.h, 1);
      state.view = { cx, cy, m: Math.min(largest, Math.max(MIN_M_PER_PX, m)) };
      draw();
    }

    function zoom(factor, about = [state.size.w / 2, state.size.h / 2]) {
      const fixed = fromScreen(about);
      const m = state.view.m / factor;
      const { w, h } = state.size;
      setView(fixed[0] - (about[0] - w / 2) * m, fixed[1] + (about[1] - h / 2) * m, m);
    }

    function pan(dxPx, dyPx) {
      setView(state.view.cx - dxPx * state.view.m, state.view.cy + dyPx * state.view.m,
              state.view.m);
    }

    // Everything drawn in view, with a margin; 4 km about the origin when there is nothing.
    function fit() {
      const points = state.scenario ? markersOf(state.scenario, local).map((mk) => mk.at) : [];
      for (const plan of state.plans) for (const t of plan.tracks || []) points.push(...t);
      if (state.origin || points.length === 0) points.push([0, 0]);
      const xs = points.map((p) => p[0]);
      const ys = points.map((p) => p[1]);
      const span = Math.max(Math.max(...xs) - Math.min(...xs), Math.max(...ys) - Math.min(...ys),
                            points.length > 1 ? 400 : 4000);
      const { w, h } = state.size.w ? state.size : { w: 600, h: 400 };
      state.view = { cx: (Math.max(...xs) + Math.min(...xs)) / 2,
                     cy: (Math.max(...ys) + Math.min(...ys)) / 2,
                     m: (span * 1.3) / Math.min(w, h) };
      if (state.size.w) draw();
    }

    // --- input ------------------------------------------------------------------------------
    box.addEventListener('wheel', (e) => {
      e.preventDefault();
      zoom(Math.exp(-e.deltaY * 0.0015), eventPoint(e));
    }, { passive: false });
    box.addEventListener('pointerdown', (e) => {
      const marker = e.target.closest('.map-marker');
      state.drag = { start: eventPoint(e), last: eventPoint(e), moved: false,
                     target: marker ? { kind: marker.dataset.kind,
                                        index: marker.dataset.index === '' ? undefined
                                          : Number(marker.dataset.index) } : null };
      box.setPointerCapture(e.pointerId);
      box.focus({ preventScroll: true });
    });
    box.addEventListener('pointermove', (e) => {
      const d = state.drag;
      if (!d) return;
      const p = eventPoint(e);
      d.moved = d.moved || Math.hypot(p[0] - d.start[0], p[1] - d.start[1]) >= DRAG_PX;
      if (!d.moved) return;
      if (d.target) state.edit({ type: 'move', target: d.target, at: fromScreen(p), final: false });
      else pan(p[0] - d.last[0], p[1] - d.last[1]);
      d.last = p;
    });
    const release = (e) => {
      const d = state.drag;
      state.drag = null;
      if (!d || e.type === 'pointercancel') return;
      const p = eventPoint(e);
      if (d.target && d.moved)
        state.edit({ type: 'move', target: d.target, at: fromScreen(p), final: true });
      else if (!d.target && !d.moved) state.edit({ type: 'place', at: fromScreen(p) });
    };
    box.addEventListener('pointerup', release);
    box.addEventListener('pointercancel', release);
    box.addEventListener('keydown', (e) => {
      const step = Math.min(state.size.w, state.size.h) / 8;
      const keys = { '+': () => zoom(1.5), '=': () => zoom(1.5), '-': () => zoom(1 / 1.5),
                     ArrowLeft: () => pan(step, 0), ArrowRight: () => pan(-step, 0),
                     ArrowUp: () => pan(0, step), ArrowDown: () => pan(0, -step), 0: fit };
      if (!keys[e.key]) return;
      e.preventDefault();
      keys[e.key]();
    });
    button('Zoom in', '+', () => zoom(1.5));
    button('Zoom out', '−', () => zoom(1 / 1.5));
    button('Fit the scenario and plans in view', 'fit', fit);
    new ResizeObserver(() => state.view && draw()).observe(box);

    MapGeo.loadWorld().then((world) => {
      state.world = world;
      draw();
    }).catch((e) => {
      note.hidden = false;
      note.textContent = `No coastlines: ${e.message}`;
    });

    return {
      // The scenario as parsed from its JSON (positions [x, y] or {lat, lon}), or null; an
      // origin to draw the coastlines of when the scenario has none (a fresh map's).
      setScenario(scenario, { fallbackOrigin = null } = {}) {
        state.scenario = scenario && typeof scenario === 'object' ? scenario : null;
        const origin = state.scenario ? state.scenario.origin : fallbackOrigin;
        state.origin = validOrigin(origin) ? { lat: origin.lat, lon: origin.lon } : null;
        const same = state.frame && state.origin && state.frame.origin.lat === state.origin.lat &&
          state.frame.origin.lon === state.origin.lon;
        if (!same) state.frame = state.origin ? MapGeo.frame(state.origin) : null;
        draw();
      },
      // [{key, label, colour, tracks: [[[x, y], ...], ...], buoys: [{id, position: [x, y]}]}]
      // (PlanTracks.of / PlanTracks.compare), drawn over the scenario; [] clears them.
      setPlans(plans) {
        state.plans = Array.isArray(plans) ? plans : [];
        drawPlans();
        draw();
      },
      fit,
      // cb({type: 'place', at: [x, y]}) for a click on the map (not on a marker), and
      // cb({type: 'move', target: {kind: 'buoy'|'start'|'end'|'uav', index}, at, final}) while
      // a marker is dragged (final on release). at: metres in the local frame.
      onEdit(cb) {
        state.edit = cb;
      },
      // The local frame's conversions ({toLocal(lon, lat), toGeo([x, y])}), null with no origin.
      frame: () => state.frame,
    };
  }

  return { create };
})();
