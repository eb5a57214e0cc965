// The map and the scenario editor of the dispatcher page (web/map.js, web/editor.js) in a real
// browser: Debian's chromium driven by playwright-core, against the real `buoyplan serve` on
// 127.0.0.1, at a desktop and a phone viewport. Every request to another address is aborted
// and counted (none may happen), and no console error may occur.
// Steps: a fresh map draws the default origin's coastlines and its first buoy starts a
// scenario there; a scenario at sea off Kiel draws the coast, a point inland lies on land and a
// point at sea does not; dragging a buoy moves it in the JSON, typing in the JSON moves it on
// the map; the buoy table, the compass and the wind fields, the mission type, laps and pattern,
// an aircraft, the airframe preset write their members and leave every member the editor does
// not show (an unknown field too) as it was; text that does not parse is never overwritten; a
// real plan is drawn in its colour; PlanTracks reads real cyclical, replan and fleet plans.
// BUOYPLAN_SCREENSHOTS=1 (`make screenshots`) writes docs/screenshots/map-editor.png (the coast
// off Kiel), map-plan.png (a plan on the map), map-fleet.png (a fleet's aircraft in their
// colours), of the desktop viewport; ctest leaves the tree as it was.
// Environment: BUOYPLAN (the binary), SOURCE_DIR; CHROMIUM (default /usr/bin/chromium).
'use strict';

const fs = require('node:fs');
const path = require('node:path');
const { chromium } = require('playwright-core');
const { SOURCE_DIR, CHROMIUM, checks, check, startServer: serve } =
  require('./browser_harness');

const STEP_TIMEOUT_MS = 60000; // a bound on each wait, not a measure of speed
const VIEWPORTS = [['desktop', { width: 1400, height: 1000 }],
                   ['phone', { width: 390, height: 844 }]];

// Two workers: a fleet's tours are child jobs of its job.
const startServer = () => serve(['--workers', '2']);

// Off Kiel, at sea (examples/README.md), a transit launched from the shore 17 km south.
const ORIGIN = { lat: 54.5, lon: 10.4 };
const KIEL = {
  origin: ORIGIN,
  buoys: [{ id: 'b1', position: [0, 0], data_bits: 2e8 },
          { id: 'b2', position: [3000, 2000], data_bits: 1e8 }],
  wind: { velocity: [0, 5], uncertainty: { std_mps: 1, gust_std_mps: 0.5, gust_time_s: 4 } },
  mission: { type: 'transit', start: [-2000, -17000], end: [3000, 3000] },
  params: { mass_kg: 12 },
  solver: { time_limit_s: 30 },
  x_dispatcher_note: { written_by: 'a person', tags: ['keep', 'me'] },
};
const INLAND = { lat: 54.36, lon: 10.40 }; // the Probstei, 5 km inland of the 1:50m coast
const AT_SEA = { lat: 54.46, lon: 10.3 }; // the Bay of Kiel, 5 km off the coast

// East and north of ORIGIN on a sphere: independent of map_geo.js's ellipsoid, and within
// ~100 m of it here (the land point is kilometres from any coast).
function approxLocal({ lat, lon }) {
  const R = 6371e3;
  const rad = Math.PI / 180;
  return [R * Math.cos(ORIGIN.lat * rad) * (lon - ORIGIN.lon) * rad, R * (lat - ORIGIN.lat) * rad];
}

const scenario = async (page) => page.$eval('#scenario', (t) => t.value);
const parsed = async (page) => JSON.parse(await scenario(page));

// The page position of local metres [x, y], through the drawn frame's own transform.
function toPage(page, xy) {
  return page.$eval('svg.map .map-world', (g, [x, y]) => {
    const p = g.ownerSVGElement.createSVGPoint();
    p.x = x;
    p.y = y;
    const s = p.matrixTransform(g.getScreenCTM());
    return [s.x, s.y];
  }, xy);
}

function toLocal(page, [sx, sy]) {
  return page.$eval('svg.map .map-world', (g, [px, py]) => {
    const p = g.ownerSVGElement.createSVGPoint();
    p.x = px;
    p.y = py;
    const s = p.matrixTransform(g.getScreenCTM().inverse());
    return [s.x, s.y];
  }, [sx, sy]);
}

// The map scrolled into the viewport (filling the textarea scrolls the page to it): mouse
// positions are the viewport's. Its box, clipped to the viewport (the page may be wider).
async function showMap(page) {
  return page.$eval('svg.map', (s) => {
    s.scrollIntoView({ block: 'center', inline: 'nearest' });
    const r = s.getBoundingClientRect();
    const x = Math.max(0, r.x);
    return { x, y: r.y, width: Math.min(r.right, window.innerWidth) - x, height: r.height };
  });
}

// The classes of everything drawn at a page position, topmost first (a label may lie over
// the land).
const drawnAt = (page, [x, y]) =>
  page.evaluate(([px, py]) => document.elementsFromPoint(px, py)
    .map((e) => e.getAttribute('class') || e.tagName), [x, y]);

async function setJson(page, value) {
  await page.fill('#scenario', typeof value === 'string' ? value : JSON.stringify(value, null, 2));
}

async function freshMap(page, label) {
  await page.waitForFunction(() => Number(document.querySelector('svg.map').dataset.landRings) > 0);
  check(/No scenario yet/.test(await page.textContent('.editor-status')),
        `${label}: a fresh map says how to start a scenario`);
  await page.check('input[name=map-tool][value=buoy]');
  const box = await showMap(page);
  const click = [box.x + box.width * 0.6, box.y + box.height * 0.4];
  const expected = await toLocal(page, click);
  await page.mouse.click(...click);
  const s = await parsed(page);
  const at = s.buoys && s.buoys[0] && s.buoys[0].position;
  check(s.origin.lat === ORIGIN.lat && s.origin.lon === ORIGIN.lon && s.buoys.length === 1 &&
        Math.hypot(at[0] - expected[0], at[1] - expected[1]) < 1 && s.mission.type === 'cyclical',
        `${label}: the first buoy placed on a fresh map starts a scenario with an origin`,
        JSON.stringify({ s, expected }));
  await page.check('input[name=map-tool][value=pan]');
}

async function coastlines(page, label, screenshot) {
  await setJson(page, KIEL);
  const d = await page.$eval('svg.map path.map-coast', (p) => p.getAttribute('d'));
  check(d.length > 1000, `${label}: the coastline path is drawn (${d.length} characters)`);
  const box = await showMap(page);
  const inland = await toPage(page, approxLocal(INLAND));
  const sea = await toPage(page, approxLocal(AT_SEA));
  const inside = ([x, y]) =>
    x > box.x && x < box.x + box.width && y > box.y && y < box.y + box.height;
  check(inside(inland), `${label}: the land point 54.36N 10.40E is in view`,
        JSON.stringify({ inland, box }));
  const onLand = await drawnAt(page, inland);
  check(onLand.includes('map-coast'), `${label}: 54.36N 10.40E (inland) is drawn on land`,
        onLand.join(' '));
  const atSea = await drawnAt(page, sea);
  check(inside(sea) && atSea.includes('map-sea') && !atSea.includes('map-coast'),
        `${label}: 54.46N 10.30E (the bay) is drawn at sea`, atSea.join(' '));
  if (screenshot) await shoot(page, 'map-editor.png');
  const scale = await page.$eval('svg.map .map-scale', (g) => Number(g.dataset.metres));
  check(scale > 0, `${label}: a scale bar of ${scale} m is drawn`);
  const grid = await page.$eval('svg.map .map-grid', (g) => Number(g.dataset.lines));
  const labels = await page.$$eval('svg.map .map-grid-labels text',
                                   (t) => t.map((e) => e.textContent));
  check(grid >= 2 && labels.some((t) => /° N$/.test(t)) && labels.some((t) => /° E$/.test(t)),
        `${label}: a lon/lat graticule with labels`, labels.join(' '));
}

async function dragAndType(page, label) {
  const marker = 'svg.map .map-marker.buoy[data-index="0"]';
  await showMap(page);
  const from = await toPage(page, [0, 0]);
  const to = [from[0] + 60, from[1] - 40];
  const expected = await toLocal(page, to);
  await page.mouse.move(...from);
  await page.mouse.down();
  await page.mouse.move(from[0] + 20, from[1] - 10);
  await page.mouse.move(...to);
  await page.mouse.up();
  const moved = (await parsed(page)).buoys[0].position;
  check(Math.hypot(moved[0] - expected[0], moved[1] - expected[1]) < 1 &&
        Math.hypot(...moved) > 10, `${label}: dragging b1 writes its new position to the JSON`,
        JSON.stringify({ moved, expected }));
  const s = await parsed(page);
  s.buoys[0].position = [1500, -700];
  await setJson(page, s);
  await showMap(page);
  const drawn = await page.$eval(marker, (g) => g.getBoundingClientRect().toJSON());
  const want = await toPage(page, [1500, -700]);
  const centre = [drawn.x + drawn.width / 2, drawn.y + drawn.height / 2];
  check(Math.abs(centre[0] - want[0]) < 12 && Math.abs(centre[1] - want[1]) < 12,
        `${label}: typing b1's position in the JSON moves it on the map`,
        JSON.stringify({ centre, want }));
  const cell = await page.inputValue(
    '.editor-buoys tbody tr:first-child input[aria-label="b1 x (m)"]');
  check(cell === '1500', `${label}: the buoy table shows the typed x`, cell);
  await page.fill('.editor-buoys input[aria-label="b1 data (Mbit)"]', '250');
  await page.fill('.editor-buoys input[aria-label="b2 y (m)"]', '2100');
  const after = await parsed(page);
  check(after.buoys[0].data_bits === 2.5e8 && after.buoys[1].position[1] === 2100 &&
        after.buoys[1].position[0] === 3000, `${label}: the buoy table writes data volume and y`,
        JSON.stringify(after.buoys));
}

async function windAndMission(page, label) {
  await page.$eval('svg.compass', (s) => s.scrollIntoView({ block: 'center', inline: 'center' }));
  const dial = await page.$eval('svg.compass', (s) => s.getBoundingClientRect().toJSON());
  await page.mouse.click(dial.x + dial.width * 0.95, dial.y + dial.height / 2); // the east rim
  let s = await parsed(page);
  check(s.wind.from_deg === 90 && s.wind.speed === 5 && !('velocity' in s.wind),
        `${label}: the compass writes the direction the wind comes from (east: 90)`,
        JSON.stringify(s.wind));
  await page.fill('.editor-group.wind input[type=number] >> nth=1', '7.5');
  await page.fill('.editor-group.wind input[type=number] >> nth=2', '1.5');
  s = await parsed(page);
  check(s.wind.speed === 7.5 && s.wind.uncertainty.std_mps === 1.5 &&
        s.wind.uncertainty.gust_std_mps === 0.5 && s.wind.uncertainty.gust_time_s === 4,
        `${label}: speed and uncertainty written, the gusts kept`, JSON.stringify(s.wind));

  await page.selectOption('#mission-type', 'cyclical');
  await page.fill('.only-cyclical input', '4');
  await page.selectOption('.only-cyclical select', 'eight');
  s = await parsed(page);
  const cyclical = { type: 'cyclical', start: [-2000, -17000], laps: 4, pattern: 'eight' };
  check(JSON.stringify(s.mission) === JSON.stringify(cyclical),
        `${label}: switching to cyclical writes the mission, laps and pattern`,
        JSON.stringify(s.mission));
  await page.selectOption('#mission-type', 'fleet');
  await page.check('input[name=map-tool][value=aircraft]');
  const box = await showMap(page);
  await page.mouse.click(box.x + box.width * 0.3, box.y + box.height * 0.3);
  s = await parsed(page);
  check(s.mission.type === 'fleet' && s.mission.uavs.length === 2 &&
        s.mission.uavs.every((u) => u.battery_J > 0 && Array.isArray(u.start)) &&
        !('laps' in s.mission) && !('pattern' in s.mission),
        `${label}: a fleet mission with an aircraft placed on the map`, JSON.stringify(s.mission));
  await page.fill('.only-fleet input[aria-label="aircraft 2 battery (kJ)"]', '55');
  check((await parsed(page)).mission.uavs[1].battery_J === 55000,
        `${label}: an aircraft's battery is written`);
  await page.check('input[name=map-tool][value=pan]');
  await page.selectOption('#mission-type', 'transit');

  await page.selectOption('#airframe-preset', 'small_fixed_wing');
  s = await parsed(page);
  check(JSON.stringify(s.params) ===
        JSON.stringify({ mass_kg: 12, v_stall: 12, v_max: 30, a_max: 4 }),
        `${label}: the small fixed wing preset writes its envelope`, JSON.stringify(s.params));
  await page.selectOption('#airframe-preset', 'paper');
  s = await parsed(page);
  check(JSON.stringify(s.params) === JSON.stringify({ mass_kg: 12 }),
        `${label}: the paper's envelope is the defaults`, JSON.stringify(s.params));
  check(JSON.stringify(s.x_dispatcher_note) === JSON.stringify(KIEL.x_dispatcher_note) &&
        JSON.stringify(s.solver) === JSON.stringify(KIEL.solver),
        `${label}: an unknown field and the solver options survive every edit`, JSON.stringify(s));
}

async function invalidJson(page, label) {
  const broken = (await scenario(page)).replace('"buoys"', '"buoys" oops');
  await setJson(page, broken);
  check(/does not parse/.test(await page.textContent('.editor-status')) &&
        await page.$eval('.editor-controls', (f) => f.disabled),
        `${label}: JSON that does not parse is shown in the editor`);
  await page.check('input[name=map-tool][value=buoy]');
  const box = await showMap(page);
  await page.mouse.click(box.x + box.width * 0.5, box.y + box.height * 0.7);
  check((await scenario(page)) === broken,
        `${label}: a map click leaves text that does not parse as it is`);
  await page.check('input[name=map-tool][value=pan]');
  await setJson(page, KIEL);
}

async function shoot(page, name) {
  if (process.env.BUOYPLAN_SCREENSHOTS !== '1') return;
  fs.mkdirSync(path.join(SOURCE_DIR, 'docs', 'screenshots'), { recursive: true });
  await page.locator('#map-panel').screenshot({
    path: path.join(SOURCE_DIR, 'docs', 'screenshots', name) });
}

async function noOrigin(page, label) {
  await setJson(page, { buoys: [{ id: 'b1', position: [0, 0], data_bits: 1e8 }],
                        mission: { type: 'cyclical' } });
  const note = await page.textContent('.map-note');
  const lines = await page.$eval('svg.map .map-grid', (g) => Number(g.dataset.lines));
  const coast = await page.$('svg.map path.map-coast');
  check(/No origin: a metre grid/.test(note) && lines >= 2 && coast === null,
        `${label}: no origin: a metre grid, no coastline, and a note saying why`, note);
}

// The three-buoy example with b2 given as {lat, lon}: the editor's x, y of it (map_geo.js) are
// the server's (api/geo.cpp, GeographicLib), which the plan's buoys echo in metres.
const B2_GEO = { lat: 54.4989, lon: 10.4093 };

const readExample = (name) =>
  JSON.parse(fs.readFileSync(path.join(SOURCE_DIR, 'examples', name), 'utf8'));
const post = async (url, body) => (await fetch(url, { method: 'POST', body: JSON.stringify(body),
  headers: { 'Content-Type': 'application/json' } })).json();

// The plan of a scenario, solved by the server: {id, plan}.
async function solved(base, scenarioJson) {
  const job = await post(`${base}/v1/jobs`, scenarioJson);
  let state = job.state;
  for (let i = 0; i < 1500 && !['succeeded', 'failed', 'cancelled'].includes(state); ++i) {
    await new Promise((r) => setTimeout(r, 200));
    state = (await (await fetch(`${base}/v1/jobs/${job.id}`)).json()).state;
  }
  const result = await fetch(`${base}/v1/jobs/${job.id}/result?format=json`);
  return { id: job.id, plan: await result.json() };
}

const sameLengths = (tracks, trajectories) => JSON.stringify(tracks.map((t) => t.length)) ===
  JSON.stringify(trajectories.map((t) => t.length));

// PlanTracks on real plans: a cyclical plan with its entry leg, its replan's rest, a fleet's
// aircraft each in a colour of its own; then all of them on the map at once.
async function plansOfEveryKind(page, base, label, screenshot) {
  const cyclical = readExample('cyclical_6G_calm_M6_eight.json');
  cyclical.mission.start = [-800, -300];
  const lap = await solved(base, cyclical);
  const point = lap.plan.trajectory[40];
  const replan = await post(`${base}/v1/jobs/${lap.id}/replan`, {
    state: { position: [point.x, point.y], velocity: [point.vx, point.vy], lap: 2,
             time_s: lap.plan.entry.duration_s + lap.plan.lap.duration_s + point.t,
             collected_bits: [lap.plan.collected_bits[0] / 4] },
    wind: { velocity: [1, 0] } });
  const fleet = await solved(base, readExample('fleet_two_aircraft.json'));
  const entries = await page.evaluate(([c, r, f]) => ({
    cyclical: PlanTracks.of(c), replan: PlanTracks.of(r), fleet: PlanTracks.of(f, { key: 'fleet' }),
  }), [lap.plan, replan, fleet.plan]);
  check(entries.cyclical.length === 1 &&
        sameLengths(entries.cyclical[0].tracks, [lap.plan.entry.trajectory, lap.plan.trajectory]),
        `${label}: a cyclical plan's tracks are its entry leg and its lap`,
        JSON.stringify(entries.cyclical.map((e) => e.tracks.map((t) => t.length))));
  check(entries.replan.length === 1 && /rest of the mission/.test(entries.replan[0].label) &&
        sameLengths(entries.replan[0].tracks, [replan.entry.trajectory, replan.trajectory]),
        `${label}: a replan's tracks are the rest of the lap and the laps left`,
        entries.replan[0] && entries.replan[0].label);
  const parts = fleet.plan.fleet.filter((part) => part.plan);
  check(parts.length === 2 && entries.fleet.length === 2 &&
        new Set(entries.fleet.map((e) => e.colour)).size === 2 &&
        entries.fleet.every((e, i) => sameLengths(e.tracks, [parts[i].plan.trajectory]) &&
          JSON.stringify(e.buoys.map((b) => b.id).sort()) ===
            JSON.stringify([...parts[i].buoys].sort())),
        `${label}: each fleet aircraft is a track of its own colour over its own buoys`,
        JSON.stringify(entries.fleet.map((e) => [e.key, e.colour, e.buoys.map((b) => b.id)])));
  // A plan about one origin on a map about another, 0.01 degree of longitude west of it: its
  // points move by what that degree is at 54.5 N (N cos(lat) dlon, N the prime vertical radius).
  const moved = await page.evaluate(() => PlanTracks.of({
    origin: { lat: 54.5, lon: 10.4 }, trajectory: [{ x: 0, y: 0 }, { x: 1000, y: 0 }],
    buoys: [{ id: 'b', position: [0, 0] }],
  }, { into: MapGeo.frame({ lat: 54.5, lon: 10.41 }) })[0]);
  const a = 6378137;
  const e2 = 0.00669437999014;
  const lat = (54.5 * Math.PI) / 180;
  const primeVertical = a / Math.sqrt(1 - e2 * Math.sin(lat) ** 2);
  const degree = primeVertical * Math.cos(lat) * (0.01 * Math.PI / 180);
  check(Math.abs(moved.tracks[0][0][0] + degree) < 1 && Math.abs(moved.tracks[0][0][1]) < 1 &&
        Math.abs(moved.tracks[0][1][0] - (1000 - degree)) < 1 &&
        Math.abs(moved.buoys[0].position[0] + degree) < 1,
        `${label}: a plan about another origin is drawn where it flies (through lat, lon)`,
        JSON.stringify(moved) + ` ${degree}`);
  await setJson(page, readExample('fleet_two_aircraft.json'));
  const drawn = await page.evaluate((f) => {
    state.editor.map.setPlans(PlanTracks.compare([{ key: 'fleet', label: 'fleet', plan: f }]));
    state.editor.map.fit();
    return [...document.querySelectorAll('svg.map .map-plan')]
      .map((g) => g.querySelector('path').getAttribute('stroke'));
  }, fleet.plan);
  check(JSON.stringify(drawn) === JSON.stringify(entries.fleet.map((e) => e.colour)),
        `${label}: the fleet's aircraft are drawn in their colours`, JSON.stringify(drawn));
  if (screenshot) await shoot(page, 'map-fleet.png');
}

async function planOnMap(page, base, label, screenshot) {
  const scenarioOf = readExample('three_buoys_far_calm.json');
  scenarioOf.buoys[1].position = B2_GEO;
  const example = JSON.stringify(scenarioOf, null, 2);
  const { plan } = await solved(base, scenarioOf);
  await setJson(page, example);
  const server = plan.buoys[1].position;
  const editor = [await page.inputValue('.editor-buoys input[aria-label="b2 x (m)"]'),
                  await page.inputValue('.editor-buoys input[aria-label="b2 y (m)"]')].map(Number);
  check(Math.abs(editor[0] - server[0]) <= 0.051 && Math.abs(editor[1] - server[1]) <= 0.051,
        `${label}: a buoy given as {lat, lon} is where the server puts it (to the table's 0.1 m)`,
        JSON.stringify({ editor, server }));
  const drawn = await page.evaluate((p) => {
    const map = state.editor.map;
    map.setPlans(PlanTracks.of(p, { key: 'a', label: 'three buoys, calm' }));
    map.fit();
    return [...document.querySelectorAll('svg.map .map-plan path.map-track')].map((e) => ({
      colour: e.getAttribute('stroke'),
      segments: (e.getAttribute('d').match(/L/g) || []).length }));
  }, plan);
  check(drawn.length === 1 && drawn[0].colour === '#4e79a7' &&
        drawn[0].segments === plan.trajectory.length - 1,
        `${label}: the plan's track is drawn in its colour, one segment per slot`,
        JSON.stringify(drawn));
  const legend = await page.textContent('.map-legend');
  check(legend.includes('three buoys, calm'), `${label}: the legend names the plan`);
  if (screenshot) await shoot(page, 'map-plan.png');
}

async function run(browser, base, label, viewport) {
  const context = await browser.newContext({ viewport });
  const page = await context.newPage();
  page.setDefaultTimeout(STEP_TIMEOUT_MS);
  const offMachine = [];
  const leaves = (url) => url.host !== new URL(base).host && url.protocol !== 'data:';
  await page.route(leaves, (route) => {
    offMachine.push(route.request().url());
    route.abort();
  });
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
  await page.goto(`${base}/`);
  await page.waitForSelector('body[data-ready=true]', { timeout: STEP_TIMEOUT_MS });
  const width = await page.evaluate(() => document.documentElement.scrollWidth);
  await freshMap(page, label);
  await coastlines(page, label, label === 'desktop');
  await dragAndType(page, label);
  await windAndMission(page, label);
  await invalidJson(page, label);
  await noOrigin(page, label);
  await planOnMap(page, base, label, label === 'desktop');
  if (label === 'desktop') await plansOfEveryKind(page, base, label, true);
  const mapWidth = await page.$eval('svg.map', (s) => s.getBoundingClientRect().width);
  check(mapWidth <= viewport.width,
        `${label}: the map fits the viewport (${mapWidth} of ${viewport.width} px; ` +
        `page ${width} px)`);
  const panel = await page.$eval('#map-panel', (p) => [p.scrollWidth, p.clientWidth]);
  check(panel[0] <= panel[1], `${label}: nothing in the map panel is wider than the panel`,
        JSON.stringify(panel));
  check(offMachine.length === 0, `${label}: no request left the machine`, offMachine.join(' '));
  check(errors.length === 0, `${label}: no console error`, errors.join(' '));
  await context.close();
}

async function main() {
  const server = await startServer();
  const browser = await chromium.launch({ executablePath: CHROMIUM, args: ['--no-sandbox'] });
  try {
    for (const [label, viewport] of VIEWPORTS) await run(browser, server.base, label, viewport);
  } catch (e) {
    check(false, 'the map test ran to its end', e.stack);
  } finally {
    await browser.close();
    server.child.kill('SIGTERM');
  }
  console.log(`map_page: ${checks.passed} passed, ${checks.failed} failed`);
  process.exit(checks.failed ? 1 : 0);
}

main();
