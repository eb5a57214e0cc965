// The dispatcher page (/) and the API reference (/docs) in a real browser: Debian's chromium
// driven by playwright-core, against the real `buoyplan serve` on 127.0.0.1, once with the
// memory store and once with a real redis-server started here; each on a desktop (1400x1000)
// and then a phone (390x844, and a tablet's 768 px) viewport.
// Desktop: validation errors beside their fields; a plan of every mission type (cyclical,
// transit, tour, fleet, risk), each figure shown compared with the plan document's (summary,
// bits per buoy, risk and its plots, each aircraft's row, colour, battery bar and download);
// labels and table captions; a plan with nothing to fly (no zero figures, downloads off with
// their reason, the error shown); a double-click submits once, each submission with its own
// Idempotency-Key; an example over edits asks; a job's name, and its scenario when opened
// (when the server has them); a job gone (opened, deleted) is said to be; plans compared,
// and the compare hook; a replan's list (when the server has GET /replans); progress, each
// update's best energy, the queue ("next", "1 ahead"), cancel. Phone: every plan again (from
// the result cache) with no horizontal overflow. No console error, no request off the server.
// BUOYPLAN_SCREENSHOTS=1 (`make screenshots`) writes docs/screenshots/page-*.png and docs.png.
// Environment: BUOYPLAN (the binary), SOURCE_DIR; CHROMIUM (default /usr/bin/chromium).
'use strict';

const fs = require('node:fs');
const os = require('node:os');
const path = require('node:path');
const { chromium } = require('playwright-core');
const { SOURCE_DIR, CHROMIUM, HOST, checks, check, freePort, start, startServer: serve } =
  require('./browser_harness');

const STEP_TIMEOUT_MS = 60000; // a bound on each wait, not a measure of speed

async function startRedis() {
  const port = await freePort();
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'buoyplan-page-redis-'));
  const { child } = await start('redis-server', ['--bind', HOST, '--port', String(port), '--dir',
    dir, '--save', '', '--appendonly', 'no'], /Ready to accept connections/, 'redis-server');
  return { child, url: `redis://${HOST}:${port}`, dir };
}

const startServer = (store) => serve(['--workers', '1', '--store', store]);

const SCREENSHOTS = process.env.BUOYPLAN_SCREENSHOTS === '1';
const SCREENSHOT_DIR = path.join(SOURCE_DIR, 'docs', 'screenshots');
const DESKTOP = { width: 1400, height: 1000 };
const PHONE = { width: 390, height: 844 };
const TABLET = { width: 768, height: 1024 };

async function screenshot(page, name, options = {}) {
  if (SCREENSHOTS) await page.screenshot({ path: path.join(SCREENSHOT_DIR, name), ...options });
}

const example = (name) =>
  JSON.parse(fs.readFileSync(path.join(SOURCE_DIR, 'examples', name), 'utf8'));
const getJson = async (base, route) => (await fetch(`${base}${route}`)).json();
const planOf = (base, id) => getJson(base, `/v1/jobs/${id}/result?format=json`);

const BAD_SCENARIO = {
  buoys: [{ id: 'b1', position: [0, 0], data_bits: -5 }],
  wind: { speed: -3, from_deg: 0 },
  mission: { type: 'transit', start: [-600, 0] },
};

// A small tour: three buoys, no loiter (a few seconds' solve).
const SMALL_TOUR = {
  origin: { lat: 54.5, lon: 10.4 },
  buoys: [{ id: 't1', position: [800, 100], data_bits: 1e8 },
          { id: 't2', position: [2000, -200], data_bits: 1.5e8 },
          { id: 't3', position: [3000, 500], data_bits: 1e8 }],
  wind: { velocity: [-5, 0] },
  mission: { type: 'tour', start: [0, 0], end: [4000, 0] },
};

// Each mission type, small and fast; the second viewport's submissions are answered by the
// result cache.
const MISSIONS = [
  { label: 'cyclical', example: 'cyclical_6G_calm_M6_eight.json', shot: 'page-plan.png' },
  { label: 'transit', example: 'chain_calm_600M.json' },
  { label: 'tour', scenario: SMALL_TOUR },
  { label: 'fleet', example: 'fleet_two_aircraft.json', shot: 'page-fleet.png' },
  { label: 'risk', example: 'cyclical_6G_wind10_M15_eight_risk.json', shot: 'page-risk.png' },
];

// --- the page's figures, written out here again from the plan document (not borrowed from
// app.js): each one formatted as the page formats it.
const fixed = (x, d) => (typeof x === 'number' && Number.isFinite(x) ? x.toFixed(d) : 'n/a');
const scaled = (x, by) => (typeof x === 'number' ? x / by : null);
const kJ = (j) => `${fixed(scaled(j, 1e3), 2)} kJ`;
const Mbit = (b) => `${fixed(scaled(b, 1e6), 1)} Mbit`;
const pct = (x, decimals = 1) => `${fixed(scaled(x, 0.01), decimals)} %`;
const secs = (x, decimals = 1) => `${fixed(x, decimals)} s`;
function wind(velocity) {
  const speed = Math.hypot(velocity[0], velocity[1]);
  if (!(speed > 0)) return 'calm';
  const from = Math.round(((Math.atan2(-velocity[0], -velocity[1]) * 180) / Math.PI + 360) % 360);
  return `${speed.toFixed(1)} m/s from ${String(from % 360).padStart(3, '0')}°`;
}
const withInterval = (p) =>
  `${pct(p.value)} (95 %: ${(p.ci95[0] * 100).toFixed(1)}–${pct(p.ci95[1])})`;
const flies = (plan) => plan.trajectory.length > 0 || (plan.fleet || []).some((a) => a.plan);

function summaryShown(plan) {
  const rows = { caption: 'Plan', 'energy (mission)': kJ(plan.energy_J),
                 'lower bound': kJ(plan.lower_bound_J),
                 'gap to the bound': pct(plan.gap_to_lower_bound),
                 'mission time': secs(plan.duration_s) };
  if (plan.laps) {
    Object.assign(rows, { laps: String(plan.laps), 'energy (one lap)': kJ(plan.lap.energy_J),
                          'period (one lap)': secs(plan.lap.duration_s), pattern: plan.pattern });
  }
  if (plan.legs) rows.legs = String(plan.legs.length);
  if (plan.fleet) {
    Object.assign(rows, { aircraft: String(plan.fleet.length), objective: plan.objective,
      makespan: secs(plan.makespan_s), 'baseline energy': kJ(plan.baseline.energy_J),
      'energy saved vs baseline': pct(plan.baseline.energy_gain),
      'baseline makespan': secs(plan.baseline.makespan_s),
      'makespan saved vs baseline': pct(plan.baseline.makespan_gain) });
  } else if (flies(plan)) {
    rows.slot = plan.slot_s === undefined ? 'one per leg' : secs(plan.slot_s, 2);
  }
  rows.wind = wind(plan.wind.velocity);
  return rows;
}

function buoysShown(plan) {
  const rows = { caption: 'Bits per buoy' };
  plan.buoys.forEach((b, k) => {
    const lap = plan.laps ? ` (${Mbit(plan.lap.collected_bits[k])} per lap)` : '';
    rows[b.id] = `${Mbit(plan.collected_bits[k])} of ${Mbit(b.data_bits)}${lap}`;
  });
  return rows;
}

function riskShown(risk) {
  const fresh = risk.out_of_sample ? ', fresh draws' : '';
  const { probability: p, energy_J: energy, worst_buoy_fraction: worst } = risk;
  return {
    caption: `risk (${risk.samples} draws, seed ${risk.seed}${fresh})`,
    'P(any failure)': withInterval(p.any),
    'P(data shortfall)': withInterval(p.data_shortfall),
    'P(envelope breach)': withInterval(p.envelope),
    'P(battery flat)': p.battery ? withInterval(p.battery) : 'no battery given',
    'energy mean / p95': `${(energy.mean / 1e3).toFixed(2)} / ${(energy.p95 / 1e3).toFixed(2)} kJ`,
    "worst buoy's share p5 / min": `${pct(worst.p5, 2)} / ${pct(worst.min, 2)}`,
  };
}

// A two-column table as {caption, name: value}.
const tableShown = (page, selector) => page.$eval(selector, (table) => ({
  caption: table.caption ? table.caption.textContent : null,
  ...Object.fromEntries([...table.rows].map((tr) => [tr.cells[0].textContent,
                                                     tr.cells[1].textContent])),
}));
// A table with column headers as its body's rows of cell texts.
const gridShown = (page, selector) => page.$$eval(`${selector} tbody tr`,
  (trs) => trs.map((tr) => [...tr.cells].map((td) => td.textContent.trim())));

function same(what, shown, expected) {
  return check(JSON.stringify(shown) === JSON.stringify(expected), what,
               `${JSON.stringify(shown)}\n     expected ${JSON.stringify(expected)}`);
}

// --- steps ---------------------------------------------------------------------------------

// Every control has a name a screen reader says; every table a caption and scoped headers.
async function accessible(page, label) {
  const unnamed = await page.$$eval('input, select, textarea, button', (controls) =>
    controls.filter((c) => !(c.labels && c.labels.length) && !c.getAttribute('aria-label') &&
      !(c.tagName === 'BUTTON' && c.textContent.trim())).map((c) => c.outerHTML.slice(0, 80)));
  check(unnamed.length === 0, `${label}: every control is labelled`, unnamed.join(' '));
  const tables = await page.$$eval('table', (all) => all.filter((t) => t.rows.length > 0)
    .filter((t) => !t.caption || [...t.querySelectorAll('th')].some((th) => !th.scope))
    .map((t) => t.id || t.outerHTML.slice(0, 60)));
  check(tables.length === 0, `${label}: every table has a caption and scoped headers`,
        tables.join(' '));
}

// No horizontal scrolling of the page, and the plan's panel and buttons within the width.
async function fitsWidth(page, label) {
  const layout = await page.evaluate(() => {
    const width = window.innerWidth;
    const outside = [...document.querySelectorAll('#plan-panel, #submit, #plan-panel a, button')]
      .filter((e) => e.offsetParent !== null && !e.closest('.scroll'))
      .filter((e) => {
        const box = e.getBoundingClientRect();
        return box.left < 0 || box.right > width + 0.5;
      }).map((e) => e.id || e.textContent.slice(0, 20));
    return { scroll: document.documentElement.scrollWidth, width, outside };
  });
  check(layout.scroll <= layout.width && layout.outside.length === 0,
        `${label}: no horizontal overflow at ${layout.width} px`, JSON.stringify(layout));
}

// Each error listed under the row of its field: /mission/end is missing, so under /mission.
async function validationErrors(page, label) {
  await page.fill('#scenario', JSON.stringify(BAD_SCENARIO, null, 2));
  await page.click('#submit');
  await page.waitForSelector('#fields:not([hidden]) .field-error', { timeout: STEP_TIMEOUT_MS });
  const shown = await page.$$eval('.field-error', (errors) => errors.map((e) => ({
    pointer: e.dataset.pointer,
    field: e.previousElementSibling.dataset.pointer,
    text: e.textContent,
  })));
  const find = (pointer) => shown.find((e) => e.pointer === pointer);
  for (const [pointer, field] of [['/buoys/0/data_bits', '/buoys/0/data_bits'],
                                  ['/wind/speed', '/wind/speed'], ['/mission/end', '/mission']]) {
    const e = find(pointer);
    check(e && e.field === field && e.text.length > 0,
          `${label}: the error at ${pointer} is shown beside ${field}`, JSON.stringify(shown));
  }
  check(!(await page.isVisible('#job-panel')), `${label}: no job was created`);
  await screenshot(page, 'page-validation.png');
}

// Puts a mission's scenario in the editor: an example through the picker, else typed.
async function loadMission(page, mission) {
  if (mission.example) {
    await page.selectOption('#example', '');
    await page.selectOption('#example', mission.example);
    await page.waitForFunction((text) => document.getElementById('scenario').value === text,
      JSON.stringify(example(mission.example), null, 2));
  } else {
    await page.fill('#scenario', JSON.stringify(mission.scenario, null, 2));
  }
}

// Submits the editor's scenario and waits for the new job's plan (and its drawing).
async function submitForPlan(page) {
  const before = await page.textContent('#job-id');
  await page.click('#submit');
  await page.waitForFunction((old) => document.getElementById('job-id').textContent !== old
    && ['succeeded', 'failed'].includes(document.getElementById('job-state').textContent)
    && !document.getElementById('plan-panel').hidden
    && (document.querySelector('#plan-svg svg') || /nothing to fly/.test(
      document.getElementById('plan-svg').textContent)), before, { timeout: STEP_TIMEOUT_MS });
  return page.textContent('#job-id');
}

// Every figure the plan panel shows is the plan document's.
async function planFigures(page, base, id, label) {
  const plan = await planOf(base, id);
  same(`${label}: every summary figure is the plan's`, await tableShown(page, '#plan-summary'),
       summaryShown(plan));
  same(`${label}: every buoy's bits are the plan's`, await tableShown(page, '#plan-buoys'),
       buoysShown(plan));
  if (plan.risk) {
    same(`${label}: every risk figure is the plan's`, await tableShown(page, '#plan-risk'),
         riskShown(plan.risk));
    await riskPlot(page, plan.risk, label);
  } else {
    check(!(await page.isVisible('#plan-risk')) && (await page.$$('#plan-risk tr')).length === 0
          && !(await page.isVisible('#risk-plots')), `${label}: no risk without uncertainty`);
  }
  if (plan.fleet) await fleetTable(page, base, id, plan, label);
  else check(!(await page.isVisible('#plan-fleet')), `${label}: no aircraft table`);
  const links = await page.$$eval('#downloads a', (a) => a.map((l) => l.dataset.format));
  const registry = await getJson(base, '/ui/formats.json');
  check(registry.every((f) => links.includes(f.name)),
        `${label}: a download for every format of the registry`, links.join(' '));
  return plan;
}

// The energy's and the duration's spreads, each mark at its figure of the plan's risk.
async function riskPlot(page, risk, label) {
  const marks = await page.$$eval('#risk-plots svg', (svgs) => svgs.map((svg) =>
    Object.fromEntries([...svg.querySelectorAll('line.mark')].map((m) =>
      [m.dataset.stat, m.querySelector('title').textContent]))));
  const spread = (s, by, unit, d) => Object.fromEntries(['p50', 'mean', 'p95', 'max']
    .map((k) => [k, `${k} ${(s[k] / by).toFixed(d)} ${unit}`]));
  same(`${label}: the energy and duration plots mark the risk's mean, p50, p95 and max`, marks,
       [spread(risk.energy_J, 1e3, 'kJ', 2), spread(risk.duration_s, 1, 's', 1)]);
}

// A row per aircraft in the server's colour for it (its track's in the plan's SVG), its
// battery as a bar of its use, its own downloads (?uav=).
async function fleetTable(page, base, id, plan, label) {
  const rows = await gridShown(page, '#fleet-table');
  const expected = plan.fleet.map((a) => [a.uav, a.buoys.join(', ') || 'none', kJ(a.energy_J),
    secs(a.duration_s), `${pct(a.battery_used)} of ${kJ(a.battery_J)}`]);
  same(`${label}: each aircraft's figures are the plan's`, rows.map((r) => r.slice(0, 5)),
       expected);
  const colours = await page.evaluate(() => [...document.querySelectorAll('#fleet-table tbody tr')]
    .map((tr) => {
      const uav = tr.querySelector('[data-uav]').dataset.uav;
      // Each track is drawn over a dark shadow of itself: its colour is the last stroke's.
      const strokes = [...document.querySelectorAll(
        `#plan-svg g.aircraft[data-uav="${uav}"] polyline[stroke]`)];
      const bar = tr.querySelector('.battery-used');
      return { uav, swatch: getComputedStyle(tr.querySelector('.swatch')).backgroundColor,
               bar: getComputedStyle(bar).backgroundColor, width: parseFloat(bar.style.width),
               track: strokes.length ? strokes[strokes.length - 1].getAttribute('stroke') : null };
    }));
  const rgb = (hex) => `rgb(${[1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16)).join(', ')})`;
  check(colours.length === plan.fleet.length && colours.every((c) => c.track &&
        c.swatch === rgb(c.track) && c.bar === rgb(c.track)),
        `${label}: each aircraft in its track's colour of the server's SVG`, JSON.stringify(colours));
  // The style's width holds about 6 digits.
  check(colours.every((c, i) =>
    Math.abs(c.width - Math.min(100, plan.fleet[i].battery_used * 100)) < 1e-3),
        `${label}: each battery bar is its use`, JSON.stringify(colours.map((c) => c.width)));
  const uav = plan.fleet[0].uav;
  const [download] = await Promise.all([page.waitForEvent('download'),
    page.click(`#fleet-table a[data-format=csv][href*="uav=${uav}"]`)]);
  const file = fs.readFileSync(await download.path(), 'utf8');
  const direct = await (await fetch(`${base}/v1/jobs/${id}/result?format=csv&uav=${uav}`)).text();
  check(file === direct && file.includes(','), `${label}: ${uav}'s csv is GET /result?uav=`);
}

async function missionPlans(page, base, label, viewport) {
  const ids = {};
  for (const mission of MISSIONS) {
    const what = `${label}: ${mission.label}`;
    await loadMission(page, mission);
    const id = await (mission.label === 'transit' ? submitHoldingDrawing(page, what)
      : submitForPlan(page));
    ids[mission.label] = id;
    check((await page.textContent('#job-state')) === 'succeeded', `${what}: the job succeeded`);
    check((await page.textContent('#submit-message')).startsWith('succeeded'),
          `${what}: beside Submit, the job's state`, await page.textContent('#submit-message'));
    await planFigures(page, base, id, what);
    if (viewport !== DESKTOP) await fitsWidth(page, what);
    if (mission.shot && viewport === DESKTOP) await screenshot(page, mission.shot, { fullPage: true });
    if (mission.label === 'cyclical' && viewport === PHONE) await screenshot(page, 'page-phone.png');
  }
  const [download] = await Promise.all([page.waitForEvent('download'),
                                        page.click('#downloads a[data-format=csv]')]);
  const file = fs.readFileSync(await download.path(), 'utf8');
  const direct = await (await fetch(`${base}/v1/jobs/${ids.risk}/result?format=csv`)).text();
  check(download.suggestedFilename() === `${ids.risk}.csv` && file === direct && file.includes(','),
        `${label}: the csv download is GET /result?format=csv`, download.suggestedFilename());
  return ids;
}

// The previous plan's drawing must not sit beside this plan's figures: this job's drawing is
// held back until the page shows its figures.
async function submitHoldingDrawing(page, what) {
  const isSvg = (url) => url.searchParams.get('format') === 'svg';
  let release;
  const held = new Promise((resolve) => { release = resolve; });
  await page.route(isSvg, async (route) => {
    await held;
    await route.continue();
  });
  const before = await page.textContent('#job-id');
  await page.click('#submit');
  await page.waitForFunction((old) => document.getElementById('job-id').textContent !== old
    && !document.getElementById('plan-panel').hidden, before);
  check((await page.$('#plan-svg svg')) === null,
        `${what}: the previous plan's drawing is gone before this plan's arrives`);
  release();
  await page.waitForSelector('#plan-panel:not([hidden]) #plan-svg svg');
  await page.unroute(isSvg);
  return page.textContent('#job-id');
}

// A risk-bounded plan of the risk example with a battery: its risk from fresh draws (a seed
// above 2^53, held rounded by the page and this test alike), each figure the plan's.
async function riskBounded(page, base, label) {
  await loadMission(page, MISSIONS.find((m) => m.label === 'risk'));
  const scenario = JSON.parse(await page.inputValue('#scenario'));
  scenario.params = { ...(scenario.params || {}), battery_J: 90000 };
  scenario.solver = { risk: { samples: 200, max_probability: 0.05 } };
  await page.fill('#scenario', JSON.stringify(scenario, null, 2));
  const id = await submitForPlan(page);
  const plan = await planFigures(page, base, id, `${label}: a risk-bounded plan`);
  check(plan.risk && plan.risk.out_of_sample && plan.risk.probability.battery !== null,
        `${label}: the risk-bounded plan's risk is out of sample, with a battery`);
}

// Issue 21: a failed plan with no trajectory (the small fixed wing in 10 m/s wind) showed
// 0.00 kJ. Its figures are n/a, only its plan document is offered, no drawing is fetched, and
// the job's error is shown.
async function nothingToFly(page, base, label) {
  const scenario = example('small_fixed_wing_6G_wind5_M15.json');
  scenario.wind.speed = 10;
  await page.fill('#scenario', JSON.stringify(scenario, null, 2));
  const id = await submitForPlan(page);
  check((await page.textContent('#job-state')) === 'failed', `${label}: the job failed`);
  const panel = await page.textContent('#plan-panel');
  check(!/0\.00 kJ|0\.0 %|0\.00 s/.test(panel), `${label}: no 0.00 kJ, 0.0 % or 0.00 s figure`,
        panel);
  const plan = await planOf(base, id);
  same(`${label}: its figures are the plan's (n/a)`, await tableShown(page, '#plan-summary'),
       summaryShown(plan));
  check(!(await page.isVisible('#plan-violations')), `${label}: no table of zero violations`);
  const links = await page.$$eval('#downloads a', (a) => a.map((l) => l.dataset.format));
  const off = await page.$$eval('#downloads span.off', (s) => s.map((e) => e.title));
  check(links.join(' ') === 'json' && off.length > 0
        && off.every((title) => title === 'the plan has nothing to fly'),
        `${label}: only its plan document is offered, each other with its reason`,
        `${links} / ${off}`);
  const job = await getJson(base, `/v1/jobs/${id}`);
  check(await page.isVisible('#job-error') &&
        (await page.textContent('#job-error')) === `${job.error.code}: ${job.error.message}`,
        `${label}: the job's error is shown`, await page.textContent('#job-error'));
  return id;
}

// A double-click makes one job: the button is off while its request is in flight, each
// submission with an Idempotency-Key of its own.
async function doubleClick(page, base, label) {
  await loadMission(page, MISSIONS[1]); // answered by the result cache: at once
  const count = async () => (await getJson(base, '/v1/jobs?limit=100')).jobs.length;
  const before = await count();
  const keys = [];
  const onRequest = (r) => {
    if (r.method() === 'POST' && new URL(r.url()).pathname === '/v1/jobs')
      keys.push(r.headers()['idempotency-key']);
  };
  page.on('request', onRequest);
  await page.dblclick('#submit');
  await page.waitForFunction(() => !document.getElementById('submit').disabled &&
    document.getElementById('job-state').textContent === 'succeeded');
  await loadMission(page, MISSIONS[0]);
  await submitForPlan(page);
  page.off('request', onRequest);
  check((await count()) === before + 2, `${label}: a double-click on Submit makes one job`,
        `${before} -> ${await count()} after a double-click and a click`);
  check(keys.length === 2 && keys.every((k) => /^[0-9a-f]{32}$/.test(k)) && keys[0] !== keys[1],
        `${label}: each submission has an Idempotency-Key of its own`, keys.join(' '));
}

// Picking an example over edits asks first; no replaces nothing.
async function examplesAsk(page, label) {
  await loadMission(page, MISSIONS[1]);
  const edited = (await page.inputValue('#scenario')).replace('"buoys"', '"buoys" ');
  await page.fill('#scenario', edited);
  const asked = page.dialogs.length;
  page.dismissNextDialog = true;
  await page.selectOption('#example', 'chain_calm_200M.json');
  await page.waitForFunction(() => document.getElementById('example').value === '');
  check(page.dialogs.length === asked + 1 && (await page.inputValue('#scenario')) === edited,
        `${label}: an example over edits asks, and no keeps the edits`, page.dialogs.join(' '));
  await page.selectOption('#example', 'chain_calm_200M.json');
  await page.waitForFunction((text) => document.getElementById('scenario').value === text,
    JSON.stringify(example('chain_calm_200M.json'), null, 2));
  check(page.dialogs.length === asked + 2, `${label}: yes replaces them with the example`);
}

// A name given on submission is in the job list; opening a job puts its scenario (as the job
// ran it) in the editor. Both need the server's routes (?name=, GET /scenario): without them
// the page shows no name and leaves the editor alone.
async function namesAndReopen(page, base, ids, label) {
  await loadMission(page, { scenario: { ...SMALL_TOUR, wind: { velocity: [-4, 0] } } });
  await page.fill('#job-name', 'morning tour');
  const id = await submitForPlan(page);
  const job = await getJson(base, `/v1/jobs/${id}`);
  await page.click('#refresh');
  await page.waitForSelector(`#jobs tr[data-id="${id}"]`);
  const listed = await page.textContent(`#jobs tr[data-id="${id}"] td.name`);
  check(job.name === 'morning tour' && listed === 'morning tour',
        `${label}: the job's name is sent and shown in the list`, `${job.name} / ${listed}`);
  const scenario = await getJson(base, `/v1/jobs/${ids.cyclical}/scenario`);
  await page.click(`#jobs tr[data-id="${ids.cyclical}"] button`);
  await page.waitForFunction((jid) => document.getElementById('job-id').textContent === jid &&
    !document.getElementById('plan-panel').hidden, ids.cyclical);
  await page.waitForFunction((text) => document.getElementById('scenario').value === text,
    JSON.stringify(scenario, null, 2)).catch(() => null);
  check((await page.inputValue('#scenario')) === JSON.stringify(scenario, null, 2),
        `${label}: opening a job puts its scenario in the editor`);
  const onMap = await page.$$eval('#map-panel svg.map .map-marker.buoy text',
                                  (labels) => labels.map((t) => t.textContent));
  check(scenario.buoys.every((b) => onMap.includes(b.id)),
        `${label}: the opened job's buoys are on the map`, JSON.stringify(onMap));
}

// A job that is gone (deleted elsewhere): opening it, or deleting it, says so and refreshes
// the list, with no uncaught error.
async function goneJobs(page, base, label) {
  await loadMission(page, { scenario: { ...SMALL_TOUR, wind: { velocity: [-3, 0] } } });
  const id = await submitForPlan(page);
  await page.click('#refresh');
  await page.waitForSelector(`#jobs tr[data-id="${id}"]`);
  await fetch(`${base}/v1/jobs/${id}`, { method: 'DELETE' });
  await page.click(`#jobs tr[data-id="${id}"] button`);
  await page.waitForFunction((jid) => !document.getElementById('notice').hidden &&
    !document.querySelector(`#jobs tr[data-id="${jid}"]`), id);
  check((await page.textContent('#notice')).includes(`${id} is gone`),
        `${label}: opening a deleted job says it is gone and drops it from the list`);
  await loadMission(page, { scenario: { ...SMALL_TOUR, wind: { velocity: [-2, 0] } } });
  const second = await submitForPlan(page);
  await page.waitForSelector(`#jobs tr[data-id="${second}"]`); // listed, then deleted elsewhere
  await fetch(`${base}/v1/jobs/${second}`, { method: 'DELETE' });
  await page.click('#delete');
  const ended = await page.waitForFunction((jid) => document.getElementById('job-panel').hidden &&
    !document.querySelector(`#jobs tr[data-id="${jid}"]`), second).then(() => true, () => false);
  check(ended && (await page.isHidden('#plan-panel')),
        `${label}: deleting a job already gone ends quietly, the list refreshed`);
}

// Two or more jobs ticked in the list, side by side; the map's hook gets their plans.
async function compare(page, base, ids, label) {
  await page.evaluate(() => {
    window.compared = null;
    whenPlansCompared((plans) => { window.compared = plans; });
  });
  await page.click('#refresh');
  const picked = [ids.cyclical, ids.transit, ids.risk];
  for (const id of picked) await page.check(`#jobs tr[data-id="${id}"] input.compare`);
  await page.click('#compare');
  await page.waitForSelector('#compare-panel:not([hidden]) #compare-grid');
  const rows = await gridShown(page, '#compare-grid');
  const expected = [];
  for (const id of picked) {
    const plan = await planOf(base, id);
    expected.push([id, plan.mission.type, kJ(plan.energy_J), secs(plan.duration_s),
      plan.laps ? String(plan.laps) : 'n/a', plan.pattern || 'n/a', wind(plan.wind.velocity),
      plan.risk ? withInterval(plan.risk.probability.any) : 'n/a']);
  }
  expected.sort();
  same(`${label}: the compared plans' figures are theirs`, [...rows].sort(), expected);
  const hooked = await page.evaluate(() => (window.compared || []).map((c) => [c.id,
    c.plan.energy_J]));
  check(hooked.length === 3 && picked.every((id) => hooked.some(([h]) => h === id)) &&
        hooked.every(([, energy]) => typeof energy === 'number'),
        `${label}: the compare hook receives the plan documents`, JSON.stringify(hooked));
  const plans = await Promise.all(picked.map((id) => planOf(base, id)));
  const drawn = await tracksDrawn(page, '#compare-panel');
  const legend = await page.textContent('#compare-panel .map-legend');
  check(JSON.stringify(drawn.map((d) => d.tracks)) === JSON.stringify(plans.map(trackCount)) &&
        new Set(drawn.map((t) => t.colour)).size === picked.length &&
        picked.every((id) => legend.includes(id)),
        `${label}: the compared plans' tracks on one map, each in its colour, named`,
        `${JSON.stringify(drawn)} ${legend}`);
  await screenshot(page, 'page-compare.png', { fullPage: true });
}

// Two replans of the cyclical plan in two winds, listed, with the latest's figures and its rest
// of the mission on the map.
async function replans(page, base, ids, label) {
  const plan = await planOf(base, ids.cyclical);
  const points = plan.trajectory;
  const point = points[Math.floor(points.length / 2)];
  const state = { position: [point.x, point.y], velocity: [point.vx, point.vy],
                  time_s: 2 * points[points.length - 1].t + point.t, lap: 3,
                  collected_bits: plan.buoys.map((b) => 0.5 * b.data_bits) };
  const asked = (velocity) => fetch(`${base}/v1/jobs/${ids.cyclical}/replan`, { method: 'POST',
    headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify({ state, wind: { velocity } }) });
  await asked([0.5, 1]);
  const replan = await asked([1.5, -0.5]); // the latest
  const rest = await replan.json();
  const listed = await fetch(`${base}/v1/jobs/${ids.cyclical}/replans`);
  await page.click(`#jobs tr[data-id="${ids.transit}"] button`);
  await page.waitForFunction((id) => document.getElementById('job-id').textContent === id,
                             ids.transit);
  await page.click(`#jobs tr[data-id="${ids.cyclical}"] button`);
  await page.waitForFunction((id) => document.getElementById('job-id').textContent === id &&
    !document.getElementById('plan-panel').hidden && document.querySelector('#plan-svg svg'),
    ids.cyclical);
  check(listed.ok, `${label}: GET /replans answers`, listed.status);
  await page.waitForSelector('#plan-replans:not([hidden])');
  const records = (await listed.json()).replans;
  same(`${label}: each replan's time, wind, energy and status`,
       await gridShown(page, '#replan-list'), records.map((r) => [String(r.index),
         secs(r.plan.replan.from_time_s), wind(r.plan.replan.wind), kJ(r.plan.energy_J),
         r.plan.status]));
  const latest = records[records.length - 1];
  check(records.length >= 2 && JSON.stringify(latest.plan.replan.wind) === '[1.5,-0.5]' &&
        JSON.stringify(latest.plan.replan.wind) !== JSON.stringify(records[0].plan.replan.wind),
        `${label}: the latest replan is the last one asked for`,
        JSON.stringify(records.map((r) => r.plan.replan.wind)));
  const figures = await tableShown(page, '#replan-latest');
  same(`${label}: the latest replan's figures are its plan's`, { ...figures, caption: null },
       { ...summaryShown(latest.plan), caption: null });
  check(replan.ok && rest.replan, `${label}: the replan was made`);
  await page.waitForFunction((index) => new RegExp(`latest replan \\(${index}\\)`).test(
    document.querySelector('#map-panel .map-legend').textContent), latest.index);
  const drawn = await tracksDrawn(page, '#map-panel');
  const expected = [trackCount(plan), trackCount(latest.plan)];
  check(JSON.stringify(drawn.map((d) => d.tracks)) === JSON.stringify(expected) &&
        new Set(drawn.map((t) => t.colour)).size === 2,
        `${label}: the map draws the plan and the latest replan's rest, each in its colour`,
        `${JSON.stringify(drawn)} of ${expected}`);
}

// What PlanTracks draws of a (non-fleet) plan: its entry leg, when it has one, and its flight.
const trackCount = (plan) => (plan.entry && plan.entry.trajectory.length > 1 ? 1 : 0) +
  (plan.trajectory.length > 1 ? 1 : 0);

// The plans a map in `panel` draws (a path each): their colours and tracks (subpaths).
const tracksDrawn = (page, panel) => page.$$eval(`${panel} svg.map .map-plan path.map-track`,
  (paths) => paths.map((p) => ({ colour: p.getAttribute('stroke'),
                                 tracks: (p.getAttribute('d').match(/M/g) || []).length })));

// A long job (a cyclical sweep by sca in wind) with two behind it: the one behind a running
// job is next, the one behind that 1 ahead. Each progress event's best energy is shown at
// once; cancel ends each.
async function progressQueueCancel(page, base, label) {
  const scenario = example('cyclical_6G_wind10_auto.json');
  scenario.solver = { ...(scenario.solver || {}), method: 'sca', time_limit_s: 300 };
  await page.fill('#scenario', JSON.stringify(scenario, null, 2));
  await page.evaluate(() => {
    window.seen = [];
    const text = document.getElementById('progress-text');
    const bar = document.getElementById('progress-bar');
    new MutationObserver(() => window.seen.push({ text: text.textContent, value: bar.value }))
      .observe(text, { childList: true, characterData: true, subtree: true });
  });
  await page.click('#submit');
  await page.waitForFunction(() => new Set(window.seen.filter((s) => /iteration/.test(s.text))
    .map((s) => s.value)).size >= 2, null, { timeout: STEP_TIMEOUT_MS });
  const long = await page.textContent('#job-id');
  const seen = await page.evaluate(() => window.seen.filter((s) => /iteration/.test(s.text)));
  const values = seen.map((s) => s.value);
  check(values.every((v, i) => i === 0 || v >= values[i - 1]) &&
        values[values.length - 1] > values[0],
        `${label}: the progress bar moves (${values.map((v) => v.toFixed(3)).join(' ')})`);
  check(/s of 300 s/.test(seen[seen.length - 1].text),
        `${label}: phase and elapsed time are shown`, seen[seen.length - 1].text);
  await page.waitForFunction(() => window.progressShown.some((p) => p.best !== null));
  const progress = await page.evaluate(() => window.progressShown);
  const wrong = progress.filter((p) => !p.text.includes(p.best === null ? 'iteration'
    : `best ${(p.best / 1e3).toFixed(2)} kJ`));
  check(wrong.length === 0, `${label}: each progress event's best energy is shown`,
        JSON.stringify(wrong.slice(0, 3)));
  check((await page.textContent('#submit-message')) === 'running',
        `${label}: beside Submit, running`, await page.textContent('#submit-message'));

  const queued = [];
  for (const velocity of [[-1, 0], [-1.5, 0]]) {
    await loadMission(page, { scenario: { ...SMALL_TOUR, wind: { velocity } } });
    await page.click('#submit');
    await page.waitForFunction((known) => !known.includes(
      document.getElementById('job-id').textContent), [long, ...queued]);
    queued.push(await page.textContent('#job-id'));
  }
  const positions = await Promise.all(queued.map(async (id) =>
    (await getJson(base, `/v1/jobs/${id}`)).queue_position));
  check(positions[0] === 0 && positions[1] === 1 &&
        (await page.textContent('#submit-message')) === 'queued, 1 ahead' &&
        (await page.textContent('#progress-text')) === 'queued, 1 ahead',
        `${label}: the second job behind a running one is 1 ahead`,
        `${positions} / ${await page.textContent('#submit-message')}`);
  await page.click('#cancel');
  await page.waitForFunction(() => document.getElementById('job-state').textContent ===
    'cancelled');
  await page.click('#refresh');
  await page.click(`#jobs tr[data-id="${queued[0]}"] button`);
  await page.waitForFunction((id) => document.getElementById('job-id').textContent === id &&
    document.getElementById('progress-text').textContent === 'queued, next', queued[0]);
  check(true, `${label}: the job behind a running one is next`);
  await page.click('#cancel');
  await page.waitForFunction(() => document.getElementById('job-state').textContent ===
    'cancelled');
  check(!(await page.isVisible('#plan-panel')) && await page.isVisible('#job-error') &&
        /cancelled/.test(await page.textContent('#job-error')),
        `${label}: a job cancelled while queued shows why, and no plan`);
  await page.click(`#jobs tr[data-id="${long}"] button`);
  await page.waitForFunction((id) => document.getElementById('job-id').textContent === id, long);
  await page.click('#cancel');
  await page.waitForFunction(() => document.getElementById('job-state').textContent ===
    'cancelled', null, { timeout: STEP_TIMEOUT_MS });
  check(true, `${label}: cancel ends the running job cancelled`);
  return long;
}

// Records, right after the page handles each progress event, its best energy and the words
// shown: the page must show what each update says.
function recordProgress() {
  window.progressShown = [];
  const add = EventSource.prototype.addEventListener;
  EventSource.prototype.addEventListener = function (type, listener, ...rest) {
    if (type !== 'progress') return add.call(this, type, listener, ...rest);
    return add.call(this, type, (event) => {
      listener(event);
      window.progressShown.push({ best: JSON.parse(event.data).best_energy_J,
                                  text: document.getElementById('progress-text').textContent });
    }, ...rest);
  };
}

// A page whose requests are all counted: none may leave 127.0.0.1's server.
async function openPage(browser, base, viewport) {
  const context = await browser.newContext({ viewport, acceptDownloads: true });
  const page = await context.newPage();
  page.setDefaultTimeout(STEP_TIMEOUT_MS);
  const problems = { errors: [], elsewhere: [] };
  page.on('pageerror', (e) => problems.errors.push(e.message));
  page.on('console', (m) => {
    if (m.type() === 'error') problems.errors.push(`${m.text()} (${m.location().url})`);
  });
  // Every confirm is answered yes, but for one the test says no to (dismissNextDialog).
  page.dialogs = [];
  page.on('dialog', (dialog) => {
    page.dialogs.push(dialog.message());
    const no = page.dismissNextDialog;
    page.dismissNextDialog = false;
    return no ? dialog.dismiss() : dialog.accept();
  });
  await context.route('**/*', (route) => {
    const url = route.request().url();
    if ([`${base}/`, 'data:', `blob:${base}/`].some((own) => url.startsWith(own))) {
      return route.continue();
    }
    problems.elsewhere.push(url);
    return route.abort();
  });
  await page.addInitScript(recordProgress);
  // As a browser on plain HTTP to another host has it (not a secure context): the page must
  // not need crypto.randomUUID.
  await page.addInitScript(() => { delete Crypto.prototype.randomUUID; });
  await page.goto(`${base}/`);
  await page.waitForSelector('body[data-ready=true]', { timeout: STEP_TIMEOUT_MS });
  return { context, page, problems };
}

function noProblems(problems, label) {
  // A refused request of the jobs API (a 4xx the test provokes and the page shows: a job gone,
  // no plan yet, a bad scenario) is logged by Chrome as a console error: only script errors and
  // others count; a page asset missing (/ui/...) is one.
  const refused = /^Failed to load resource: the server responded with a status of (404|409|422)\b.*\(http:\/\/127\.0\.0\.1:\d+\/v1\/jobs\b[^)]*\)$/;
  const errors = problems.errors.filter((e) => !refused.test(e));
  check(errors.length === 0, `${label}: no console or script error`, errors.join(' | '));
  check(problems.elsewhere.length === 0, `${label}: no request leaves 127.0.0.1`,
        problems.elsewhere.join(' '));
}

async function desktop(browser, base, label) {
  const { context, page, problems } = await openPage(browser, base, DESKTOP);
  check((await page.$$('#example option')).length > 20, `${label}: the examples are offered`);
  await validationErrors(page, label);
  const ids = await missionPlans(page, base, label, DESKTOP);
  await riskBounded(page, base, label);
  await accessible(page, label);
  const failedPlan = await nothingToFly(page, base, label);
  await doubleClick(page, base, label);
  await examplesAsk(page, label);
  await namesAndReopen(page, base, ids, label);
  await goneJobs(page, base, label);
  await compare(page, base, ids, label);
  await replans(page, base, ids, label);
  const cancelled = await progressQueueCancel(page, base, label);
  await page.click('#refresh');
  const rows = await page.$$eval('#jobs tbody tr', (trs) => trs.map((tr) => tr.dataset.id));
  check([failedPlan, cancelled, ids.fleet].every((id) => rows.includes(id)),
        `${label}: the list shows the jobs`);
  noProblems(problems, label);
  await context.close();
}

// The phone: every mission's plan again (from the result cache), laid out to its width; then
// a tablet's width.
async function phone(browser, base, label) {
  const { context, page, problems } = await openPage(browser, base, PHONE);
  await fitsWidth(page, `${label}: the empty page`);
  await missionPlans(page, base, label, PHONE);
  await page.setViewportSize(TABLET);
  await fitsWidth(page, `${label}: tablet`);
  noProblems(problems, label);
  await context.close();
}

async function run(browser, store, label) {
  const server = await startServer(store);
  try {
    await desktop(browser, server.base, `${label}, desktop`);
    await phone(browser, server.base, `${label}, phone`);
    if (store === 'memory') await docs(browser, server.base);
  } finally {
    server.child.kill('SIGTERM');
  }
}

async function docs(browser, base) {
  const page = await browser.newPage({ viewport: DESKTOP });
  page.setDefaultTimeout(STEP_TIMEOUT_MS);
  const elsewhere = [];
  page.on('request', (r) => {
    // Redoc's search runs in a worker made from a blob of the page's own origin.
    const own = [`${base}/`, 'data:', `blob:${base}/`];
    if (!own.some((prefix) => r.url().startsWith(prefix))) elsewhere.push(r.url());
  });
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(`${base}/docs`, { waitUntil: 'networkidle' });
  // What Redoc rendered (innerText: not the spec inside the page's script), read once it holds
  // the last operation and the samples: Redoc clears the page while it renders.
  const text = await page.waitForFunction(() => {
    const shown = document.getElementById('redoc').innerText;
    return shown.includes('This document, as the server was built with it') &&
      shown.includes('Request samples') && shown;
  }, null, { timeout: STEP_TIMEOUT_MS }).then((h) => h.jsonValue(), () => '');
  check(text.includes('Submit a scenario for planning') && text.includes('List jobs, newest first')
        && text.includes('Server-Sent Events of a job'), '/docs: the operations are rendered');
  const sample = text.slice(text.indexOf('Request samples'));
  check(/"type": "transit"/.test(sample.slice(0, 400)), '/docs: the request example is rendered',
        sample.slice(0, 400));
  check(elsewhere.length === 0, '/docs: no request leaves the server', elsewhere.join(' '));
  await screenshot(page, 'docs.png');
  check(errors.length === 0, '/docs: no script error', errors.join(' '));
  await page.close();
}

async function main() {
  const started = Date.now();
  const browser = await chromium.launch({ executablePath: CHROMIUM, args: ['--no-sandbox'] });
  let redis = null;
  try {
    await run(browser, 'memory', 'memory store');
    redis = await startRedis();
    await run(browser, redis.url, 'redis store');
  } catch (e) {
    check(false, 'the browser test ran to its end', e.stack);
  } finally {
    await browser.close();
    if (redis) {
      redis.child.kill('SIGTERM');
      fs.rmSync(redis.dir, { recursive: true, force: true });
    }
  }
  const took = ((Date.now() - started) / 1000).toFixed(1);
  console.log(`dispatcher_page: ${checks.passed} passed, ${checks.failed} failed (${took} s)`);
  process.exit(checks.failed ? 1 : 0);
}

main();
