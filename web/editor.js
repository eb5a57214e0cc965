// The scenario editor: the map (map.js) and controls for the buoys, the launch points, the
// wind, the mission and the airframe, with the JSON textarea as the second view. The textarea
// is the one truth: the editor reads it on every `input` event and writes it whole (then
// dispatches `input`), changing only the members an edit names (scenario_edit.js). Text that
// does not parse is never overwritten: the editor says so and waits until it parses.
'use strict';

const Editor = (() => {
  const { html } = Dom;

  const labelled = (text, control) => html('label', {}, `${text} `, control);
  const numberInput = (attrs) => html('input', { type: 'number', inputmode: 'decimal', ...attrs });
  const finite = (input) => (input.value.trim() === '' ? null : Number(input.value));
  const shown = (v, decimals) => (Number.isFinite(v) ? String(Number(v.toFixed(decimals))) : '');

  // Sets a control's value unless the user is typing in it.
  function put(control, value) {
    if (document.activeElement !== control && control.value !== value) control.value = value;
  }

  const TOOLS = [['pan', 'moves the map'], ['buoy', 'places a buoy'],
                 ['start', 'sets the start'], ['end', 'sets the end'],
                 ['aircraft', 'places an aircraft']];
  const TOOL_TYPES = { start: ['transit', 'cyclical', 'tour'], end: ['transit', 'tour'],
                       aircraft: ['fleet'] };

  function buildTools() {
    const group = html('fieldset', { class: 'editor-tools' },
      html('legend', {}, 'A click on the map'));
    for (const [value, words] of TOOLS) {
      const checked = value === 'pan' ? { checked: '' } : {};
      group.append(html('label', { 'data-tool': value },
        html('input', { type: 'radio', name: 'map-tool', value, ...checked }), ` ${words}`));
    }
    return group;
  }

  function buildControls() {
    const c = {
      type: html('select', { id: 'mission-type' }),
      laps: numberInput({ min: 1, step: 1, placeholder: 'searched' }),
      pattern: html('select', {}),
      duration: numberInput({ min: 0, step: 'any', placeholder: 'searched' }),
      startX: numberInput({ step: 'any' }), startY: numberInput({ step: 'any' }),
      endX: numberInput({ step: 'any' }), endY: numberInput({ step: 'any' }),
      fromDeg: numberInput({ min: 0, max: 360, step: 'any' }),
      speed: numberInput({ min: 0, step: 'any' }),
      std: numberInput({ min: 0, max: 100, step: 'any', placeholder: 'none' }),
      preset: html('select', { id: 'airframe-preset' }),
      lat: numberInput({ min: -90, max: 90, step: 'any' }),
      lon: numberInput({ min: -180, max: 180, step: 'any' }),
      buoys: html('tbody'), uavs: html('tbody'),
      addBuoy: html('button', { type: 'button' }, 'add a buoy'),
      addAircraft: html('button', { type: 'button' }, 'add an aircraft'),
    };
    for (const t of Object.keys(ScenarioEdit.MISSION_MEMBERS))
      c.type.append(html('option', { value: t }, t));
    for (const p of ['auto', 'circle', 'eight', 'loops'])
      c.pattern.append(html('option', { value: p }, p));
    for (const [name, p] of Object.entries(ScenarioEdit.PRESETS))
      c.preset.append(html('option', { value: name }, p.label));
    c.preset.append(html('option', { value: 'custom', disabled: '' },
                         'custom (params in the JSON)'));
    return c;
  }

  function layout(c, compassBox) {
    const group = (title, cls, ...children) =>
      html('fieldset', { class: `editor-group ${cls}` }, html('legend', {}, title), ...children);
    const point = (name, x, y) => html('span', { class: `editor-point ${name}` },
      labelled(`${name} x (m)`, x), labelled(`${name} y (m)`, y));
    const table = (caption, head, body) => html('table', { class: 'editor-table' },
      html('caption', {}, caption),
      html('thead', {}, html('tr', {}, ...head.map((h) => html('th', { scope: 'col' }, h)))), body);
    return [
      group('Mission', 'mission', labelled('type', c.type),
        html('span', { class: 'only-cyclical' }, labelled('laps', c.laps),
             labelled('pattern', c.pattern)),
        html('span', { class: 'only-transit' }, labelled('flight time (s)', c.duration)),
        html('span', { class: 'only-start' }, point('start', c.startX, c.startY)),
        html('span', { class: 'only-end' }, point('end', c.endX, c.endY)),
        html('div', { class: 'only-fleet' },
          table('Aircraft', ['id', 'start x (m)', 'start y (m)', 'battery (kJ)', ''], c.uavs),
          c.addAircraft)),
      group('Wind', 'wind', compassBox, labelled('from (° from north)', c.fromDeg),
        labelled('speed (m/s)', c.speed), labelled('uncertainty, 1σ (m/s)', c.std)),
      group('Airframe and place', 'airframe', labelled('airframe', c.preset),
        labelled('origin latitude (°N)', c.lat), labelled('origin longitude (°E)', c.lon)),
      html('div', { class: 'editor-buoys' },
        table('Buoys', ['id', 'data (Mbit)', 'x (m)', 'y (m)', ''], c.buoys), c.addBuoy),
    ];
  }

  function mount({ panel, textarea }) {
    const status = html('p', { class: 'editor-status', role: 'status' });
    const tools = buildTools();
    const mapBox = html('div', { class: 'editor-map' });
    const c = buildControls();
    const compassBox = html('div', { class: 'compass-box' });
    const controls = html('fieldset', { class: 'editor-controls' },
      html('legend', { class: 'visually-hidden' }, 'Scenario'), ...layout(c, compassBox));
    panel.append(html('h2', {}, 'Map'), status, tools, mapBox, controls);
    const map = MapView.create(mapBox);

    const state = { scenario: null, error: null, ids: '', writing: false };
    const tool = () => tools.querySelector('input:checked').value;
    const local = (p) => (Array.isArray(p) ? p
      : p && map.frame() && Number.isFinite(p.lat) ? map.frame().toLocal(p.lon, p.lat) : null);

    // One edit: a copy of the scenario changed by `change`, written to the textarea.
    function edit(change) {
      if (state.error) return; // never over text that does not parse
      const next = state.scenario ? structuredClone(state.scenario) : ScenarioEdit.fresh();
      change(next);
      textarea.value = JSON.stringify(next, null, 2);
      state.writing = true; // dispatchEvent runs the listeners at once, read() among them
      try {
        textarea.dispatchEvent(new Event('input', { bubbles: true }));
      } finally {
        state.writing = false;
      }
    }

    // A marker (target: {kind, index}) moved to `at`, from the map or the rows' x and y.
    const moveTo = (target, at) => edit((n) => ScenarioEdit.move(n, target, at, map.frame()));

    function read(fromEditor) {
      const text = textarea.value;
      state.error = null;
      if (text.trim() === '') state.scenario = null;
      else {
        try {
          const parsed = JSON.parse(text);
          if (parsed === null || typeof parsed !== 'object' || Array.isArray(parsed))
            throw new Error('a scenario is a JSON object');
          state.scenario = parsed;
        } catch (e) {
          state.error = e.message;
        }
      }
      render(fromEditor);
    }

    function render(fromEditor) {
      controls.disabled = Boolean(state.error);
      panel.classList.toggle('json-invalid', Boolean(state.error));
      status.textContent = state.error
        ? `The JSON does not parse (${state.error}): the map shows the last scenario that did; ` +
          'edits here wait until the JSON is fixed.'
        : state.scenario ? '' : 'No scenario yet: a click with "places a buoy" starts one ' +
          `(origin ${ScenarioEdit.DEFAULT_ORIGIN.lat}° N ${ScenarioEdit.DEFAULT_ORIGIN.lon}° E).`;
      if (state.error) return;
      const s = state.scenario || ScenarioEdit.fresh();
      map.setScenario(state.scenario, { fallbackOrigin: ScenarioEdit.DEFAULT_ORIGIN });
      const ids = JSON.stringify((s.buoys || []).map((b) => b && b.id));
      if (!fromEditor && ids !== state.ids) map.fit(); // another scenario, not an edit of this one
      state.ids = ids;
      renderMission(s);
      renderWind(s);
      put(c.preset, ScenarioEdit.presetOf(s));
      put(c.lat, shown(s.origin && s.origin.lat, 7));
      put(c.lon, shown(s.origin && s.origin.lon, 7));
      renderBuoys(s);
    }

    function renderMission(s) {
      const m = s.mission && typeof s.mission === 'object' ? s.mission : {};
      const type = m.type || 'cyclical';
      put(c.type, type);
      panel.dataset.mission = type;
      for (const [name, types] of Object.entries({ cyclical: ['cyclical'], transit: ['transit'],
        start: TOOL_TYPES.start, end: TOOL_TYPES.end, fleet: ['fleet'] }))
        for (const e of controls.querySelectorAll(`.only-${name}`))
          e.hidden = !types.includes(type);
      for (const [name, types] of Object.entries(TOOL_TYPES))
        tools.querySelector(`[data-tool="${name}"]`).hidden = !types.includes(type);
      put(c.laps, shown(m.laps, 0));
      put(c.pattern, m.pattern || 'auto');
      put(c.duration, shown(m.duration_s, 3));
      const start = local(m.start) || [];
      const end = local(m.end) || [];
      put(c.startX, shown(start[0], 1));
      put(c.startY, shown(start[1], 1));
      put(c.endX, shown(end[0], 1));
      put(c.endY, shown(end[1], 1));
      const uavs = Array.isArray(m.uavs) ? m.uavs : [];
      rows(c.uavs, uavs, (u, i) => [
        text(`aircraft ${i + 1} id`, u.id, (v) => edit((n) => { n.mission.uavs[i].id = v; })),
        ...xy(`aircraft ${i + 1}`, u.start, (at) => moveTo({ kind: 'uav', index: i }, at)),
        number(`aircraft ${i + 1} battery (kJ)`, shown(u.battery_J / 1e3, 3),
               (v) => edit((n) => { n.mission.uavs[i].battery_J = v * 1e3; })),
        remove(`remove aircraft ${i + 1}`, () => edit((n) => n.mission.uavs.splice(i, 1))),
      ]);
    }

    function renderWind(s) {
      const w = ScenarioEdit.windOf(s);
      put(c.fromDeg, shown(w.fromDeg, 1));
      put(c.speed, shown(w.speed, 2));
      put(c.std, shown(w.std, 2));
      c.std.disabled = w.ensemble; // an ensemble's members are the JSON's to edit
      c.std.title = w.ensemble
        ? 'the uncertainty is an ensemble (samples): edit it in the JSON' : '';
      compass.show(w.speed ? w.fromDeg : null);
    }

    function renderBuoys(s) {
      rows(c.buoys, Array.isArray(s.buoys) ? s.buoys : [], (b, i) => {
        const name = b.id || `b${i + 1}`;
        return [
          text(`buoy ${i + 1} id`, b.id, (v) => edit((n) => {
            if (v) n.buoys[i].id = v;
            else delete n.buoys[i].id;
          })),
          number(`${name} data (Mbit)`, shown(b.data_bits / 1e6, 3),
                 (v) => edit((n) => { n.buoys[i].data_bits = v * 1e6; })),
          ...xy(name, b.position, (at) => moveTo({ kind: 'buoy', index: i }, at)),
          remove(`remove ${name}`, () => edit((n) => n.buoys.splice(i, 1))),
        ];
      });
    }

    // The table's rows made again when their number changes, else their values updated (so
    // that the cell being typed in keeps its focus).
    function rows(body, items, cellsOf) {
      const made = items.map((item, i) => cellsOf(item && typeof item === 'object' ? item : {}, i));
      if (body.rows.length !== made.length) {
        body.replaceChildren(...made.map((cells) =>
          html('tr', {}, ...cells.map((e) => html('td', {}, e)))));
        return;
      }
      made.forEach((cells, r) => cells.forEach((cell, k) => {
        const old = body.rows[r].cells[k].firstChild;
        if (old.tagName === 'INPUT') put(old, cell.value);
        old.oninput = cell.oninput;
        old.onclick = cell.onclick;
        old.setAttribute('aria-label', cell.getAttribute('aria-label'));
      }));
    }

    function text(label, value, write) {
      const e = html('input', { type: 'text', 'aria-label': label });
      e.value = value || '';
      // From the event: rows() moves these handlers onto the row's existing inputs.
      e.oninput = (event) => write(event.target.value.trim());
      return e;
    }

    function number(label, value, write) {
      const e = numberInput({ step: 'any', 'aria-label': label });
      e.value = value;
      e.oninput = (event) => Number.isFinite(finite(event.target)) && write(finite(event.target));
      return e;
    }

    const xy = (name, position, write) => {
      const at = local(position) || [];
      const x = number(`${name} x (m)`, shown(at[0], 1), (v) => write([v, at[1] ?? 0]));
      const y = number(`${name} y (m)`, shown(at[1], 1), (v) => write([at[0] ?? 0, v]));
      return [x, y];
    };

    function remove(label, action) {
      const e = html('button', { type: 'button', 'aria-label': label }, '×');
      e.onclick = action;
      return e;
    }

    const compass = Compass.create(compassBox,
      (fromDeg) => edit((n) => ScenarioEdit.setWind(n, { fromDeg })));

    function wire() {
      const onNumber = (input, write) => input.addEventListener('input', () => {
        const v = finite(input);
        if (v === null || Number.isFinite(v)) edit((n) => write(n, v));
      });
      const onChange = (select, write) =>
        select.addEventListener('change', () => edit((n) => write(n, select.value)));
      const mission = (n) =>
        (n.mission && typeof n.mission === 'object' ? n.mission : (n.mission = {}));
      const setOrDrop = (object, key, v) => {
        if (v === null) delete object[key];
        else object[key] = v;
      };
      onChange(c.type, (n, type) => ScenarioEdit.setMissionType(n, type, local));
      onNumber(c.laps, (n, v) => setOrDrop(mission(n), 'laps', v));
      onChange(c.pattern, (n, p) => setOrDrop(mission(n), 'pattern', p === 'auto' ? null : p));
      onNumber(c.duration, (n, v) => setOrDrop(mission(n), 'duration_s', v));
      for (const [key, x, y] of [['start', c.startX, c.startY], ['end', c.endX, c.endY]])
        for (const input of [x, y])
          onNumber(input, (n) => Number.isFinite(finite(x)) && Number.isFinite(finite(y)) &&
            ScenarioEdit.move(n, { kind: key }, [finite(x), finite(y)], map.frame()));
      onNumber(c.fromDeg, (n, v) => v !== null && ScenarioEdit.setWind(n, { fromDeg: v }));
      onNumber(c.speed, (n, v) => v !== null && ScenarioEdit.setWind(n, { speed: v }));
      onNumber(c.std, (n, v) => ScenarioEdit.setUncertainty(n, v));
      onChange(c.preset, (n, name) => ScenarioEdit.setPreset(n, name));
      for (const [key, input] of [['lat', c.lat], ['lon', c.lon]])
        onNumber(input, (n, v) => {
          if (v === null) return;
          n.origin = { ...(n.origin || ScenarioEdit.DEFAULT_ORIGIN), [key]: v };
        });
      const addBuoy = (at) => edit((n) => ScenarioEdit.addBuoy(n, at, map.frame()));
      const addAircraft = (at) => edit((n) => ScenarioEdit.addAircraft(n, at, map.frame()));
      c.addBuoy.addEventListener('click', () => addBuoy([0, 0]));
      c.addAircraft.addEventListener('click', () => addAircraft([0, 0]));
      map.onEdit((e) => {
        if (e.type === 'move') moveTo(e.target, e.at);
        else if (tool() === 'buoy') addBuoy(e.at);
        else if (tool() === 'aircraft') addAircraft(e.at);
        else if (tool() === 'start' || tool() === 'end') moveTo({ kind: tool() }, e.at);
      });
      textarea.addEventListener('input', () => read(state.writing));
    }

    wire();
    read(false);
    // map: the MapView (setPlans, fit).
    return { map };
  }

  return { mount };
})();
