// The dispatcher page: a scenario in, a job followed by its event stream, the plan out, jobs
// compared. Every call and field read goes through Api (api.js).
'use strict';

const $ = (id) => document.getElementById(id);
const PAGE_SIZE = 50;

const state = {
  jobId: null, // the job shown
  events: null, // its EventSource while it runs
  planShown: null, // the job whose plan is shown
  submittedId: null, // the last job this page submitted: its live state sits beside Submit
  submitting: false, // a submission in flight: Submit is off until it is answered
  loadedText: '', // the scenario as the page last put it in the editor (edits differ from it)
  timeLimits: new Map(), // job id -> the time limit its scenario set, for the progress bar
  formats: [],
  cursors: [null], // cursors[i] opens page i of the job list; the last is the next page's
  page: 0,
  listing: 0, // the latest job-list request: an answer to an older one is dropped
  opening: 0, // the latest job opened: what an older opening fetched is dropped
  compareListeners: [], // called with the compared plans (the map draws their tracks)
  drawn: [], // the plans on the main map: [{key, label, plan}] (PlanTracks.compare)
  compareMap: null, // the MapView of the compared plans, made at the first comparison
};

// --- numbers for people --------------------------------------------------------------------

function fixed(x, decimals) {
  return typeof x === 'number' && Number.isFinite(x) ? x.toFixed(decimals) : 'n/a';
}
// x / divisor, or null for a figure that does not exist (null / 1e3 is 0 in JavaScript: a
// plan with nothing to fly would show 0.00 kJ).
const per = (x, divisor) => (typeof x === 'number' ? x / divisor : null);
const kJ = (joules) => `${fixed(per(joules, 1e3), 2)} kJ`;
const Mbit = (bits) => `${fixed(per(bits, 1e6), 1)} Mbit`;
const percent = (ratio, decimals = 1) => `${fixed(per(ratio, 0.01), decimals)} %`;
const seconds = (s, decimals = 1) => `${fixed(s, decimals)} s`;

// "3.6 m/s from 124°" (the direction it comes from, as the server's SVG says it).
function windWords(velocity) {
  if (!velocity) return 'n/a';
  const [east, north] = velocity;
  const speed = Math.hypot(east, north);
  if (!(speed > 0)) return 'calm';
  const from = ((Math.atan2(-east, -north) * 180) / Math.PI + 360) % 360;
  return `${speed.toFixed(1)} m/s from ${String(Math.round(from) % 360).padStart(3, '0')}°`;
}

const { html: element, svg: svgElement } = Dom;

// A two-column table of [name, value, bad] rows, each name a row header.
function table(target, caption, rows) {
  target.replaceChildren(element('caption', {}, caption));
  for (const [name, value, bad] of rows)
    target.append(element('tr', {}, element('th', { scope: 'row' }, name),
                          element('td', bad ? { class: 'bad' } : {}, value)));
}

// A table of column headers and rows of cells (strings or elements).
function gridTable(caption, headers, rows, attrs = {}) {
  const head = element('tr', {}, ...headers.map((h) => element('th', { scope: 'col' }, h)));
  const body = rows.map((cells) => element('tr', {}, ...cells.map((c) => element('td', {}, c))));
  return element('table', { class: 'numbers grid', ...attrs }, element('caption', {}, caption),
                 element('thead', {}, head), element('tbody', {}, ...body));
}

// A message for the person (a job gone, a request refused): not an uncaught error.
function notify(words) {
  $('notice').textContent = words;
  $('notice').hidden = !words;
}

// What went wrong, shown on the page rather than thrown at the console.
const noticed = (e) =>
  notify(e instanceof Api.ProblemError ? e.message : `the page failed: ${e.message}`);

// Runs an event handler, its errors noticed.
const guarded = (handler) => async (...args) => {
  try {
    await handler(...args);
  } catch (e) {
    noticed(e);
  }
};

const isGone = (e) => e instanceof Api.ProblemError && e.status === 404;

// --- the scenario --------------------------------------------------------------------------

function setScenario(text) {
  $('scenario').value = text;
  state.loadedText = text;
  $('fields').hidden = true;
  // The map editor follows the JSON by its input events.
  $('scenario').dispatchEvent(new Event('input', { bubbles: true }));
}

// A scenario of no job (an example, a file): the map shows no plan over it.
function newScenario(text) {
  state.drawn = [];
  setScenario(text);
}

// True when the editor may be replaced: nothing typed since the page filled it, or the
// person says so.
function mayReplaceEdits(what) {
  const text = $('scenario').value;
  if (text.trim() === '' || text === state.loadedText) return true;
  return window.confirm(`Replace your edits of the scenario with ${what}?`);
}

async function loadExamples() {
  const names = await Api.examples();
  for (const name of names) $('example').append(element('option', { value: name }, name));
}

async function pickExample() {
  const name = $('example').value;
  if (!name) return;
  if (!mayReplaceEdits(`the example ${name}`)) {
    $('example').value = '';
    return;
  }
  newScenario(JSON.stringify(await Api.example(name), null, 2));
}

function readFile(file) {
  if (file && mayReplaceEdits(`the file ${file.name}`)) file.text().then(newScenario, noticed);
}

function wireDrop() {
  const area = $('scenario');
  area.addEventListener('dragover', (e) => {
    e.preventDefault();
    area.classList.add('drop');
  });
  area.addEventListener('dragleave', () => area.classList.remove('drop'));
  area.addEventListener('drop', (e) => {
    e.preventDefault();
    area.classList.remove('drop');
    readFile(e.dataTransfer.files[0]);
  });
}

// RFC 6901: "/buoys/0/position".
const pointerOf = (parent, key) =>
  `${parent}/${String(key).replace(/~/g, '~0').replace(/\//g, '~1')}`;

// The scenario as an outline, one row per member, each row tagged with its JSON pointer.
function outline(value, pointer, key, depth, rows) {
  const indent = '  '.repeat(depth);
  const name = key === null ? '' : `${key}: `;
  const composite = value !== null && typeof value === 'object';
  const shown = composite ? (Array.isArray(value) ? '[' : '{') : JSON.stringify(value);
  rows.push(element('div', { class: 'field', 'data-pointer': pointer }, indent + name + shown));
  if (!composite) return;
  for (const [k, v] of Object.entries(value))
    outline(v, pointerOf(pointer, k), Array.isArray(value) ? Number(k) : k, depth + 1, rows);
}

// Each error under the row of the field it names, or of the nearest member that exists (a
// missing field is named by a pointer the scenario lacks).
function showFieldErrors(scenario, errors) {
  const rows = [];
  outline(scenario, '', null, 0, rows);
  const tree = $('field-tree');
  tree.replaceChildren(...rows);
  for (const { pointer, message } of errors) {
    let at = pointer;
    let row = null;
    while (!row) {
      row = rows.find((r) => r.dataset.pointer === at) || null;
      if (!row) at = at.slice(0, Math.max(0, at.lastIndexOf('/')));
      if (at === '' && !row) row = rows[0];
    }
    row.classList.add('bad');
    const words = at === pointer ? message : `${pointer || '(body)'}: ${message}`;
    row.after(element('div', { class: 'field-error', 'data-pointer': pointer }, words));
  }
  $('fields').hidden = false;
}

// One job per click: Submit is off while the request is in flight, and the request carries a
// key of its own, so that the server answers a retry of it with the same job.
async function submit() {
  if (state.submitting) return;
  state.submitting = true;
  $('submit').disabled = true;
  try {
    await submitScenario($('scenario').value, $('job-name').value.trim());
  } finally {
    state.submitting = false;
    $('submit').disabled = false;
  }
}

// A fresh key per submission: 32 hex digits. Not crypto.randomUUID, which browsers give only
// to secure contexts (https, localhost): the page is served over plain HTTP to other hosts too.
function submissionKey() {
  const bytes = crypto.getRandomValues(new Uint8Array(16));
  return Array.from(bytes, (b) => b.toString(16).padStart(2, '0')).join('');
}

async function submitScenario(text, name) {
  $('fields').hidden = true;
  $('job-name-error').textContent = '';
  $('submit-message').textContent = 'submitting…';
  notify('');
  let scenario = null;
  try {
    scenario = JSON.parse(text);
  } catch (e) {
    // The server's answer says it too (malformed-json); this says where.
  }
  try {
    const job = Api.jobView(await Api.submit(text, { name, idempotencyKey: submissionKey() }));
    state.timeLimits.set(job.id, Api.timeLimitS(scenario));
    state.submittedId = job.id;
    state.loadedText = text; // what ran is no longer an unsaved edit
    showJob(job);
    refreshJobs(true).catch(noticed);
  } catch (e) {
    if (!(e instanceof Api.ProblemError)) throw e;
    $('submit-message').textContent = e.message;
    const errors = e.fieldErrors();
    const name = errors.filter((f) => f.pointer === 'name');
    $('job-name-error').textContent = name.map((f) => f.message).join(' ');
    const fields = errors.filter((f) => f.pointer !== 'name');
    if (scenario !== null && fields.length > 0) showFieldErrors(scenario, fields);
  }
}

// --- the job -------------------------------------------------------------------------------

// queue_position counts the queued jobs ahead (a running one is not among them): 0 is next.
function stateWords(job) {
  if (job.state === 'queued' && typeof job.queuePosition === 'number')
    return job.queuePosition === 0 ? 'queued, next' : `queued, ${job.queuePosition} ahead`;
  if (job.cached && job.terminal) return `${job.state} (from the result cache)`;
  return job.state;
}

function showProgress(job) {
  const bar = $('progress-bar');
  const limit = state.timeLimits.get(job.id);
  const p = job.progress;
  if (job.terminal) bar.value = 1;
  else if (p && limit) bar.value = Math.min(1, p.elapsedS / limit);
  else bar.removeAttribute('value'); // indeterminate: the server's time limit is not known
  let words = stateWords(job);
  if (p && !job.terminal) {
    words = `${p.phase} · iteration ${p.iteration} · ${seconds(p.elapsedS)}`;
    if (limit) words += ` of ${limit} s`;
    if (p.children) words += ` · tours ${p.children.done}/${p.children.total}`;
    if (p.bestEnergyJ !== null) words += ` · best ${kJ(p.bestEnergyJ)}`;
  }
  $('progress-text').textContent = words;
}

function showJob(job) {
  if (state.jobId !== job.id) {
    stopFollowing();
    state.jobId = job.id;
    state.planShown = null;
    $('plan-panel').hidden = true;
    state.drawn = []; // not the last job's tracks beside this job
    redrawPlans();
  }
  $('job-panel').hidden = false;
  $('job-id').textContent = job.id;
  $('job-name-shown').textContent = job.name || '';
  $('job-state').textContent = job.state;
  $('job-state').className = `state ${job.state}`;
  $('job-error').hidden = !job.error;
  $('job-error').textContent = job.error || '';
  $('cancel').hidden = job.terminal;
  $('delete').hidden = !job.terminal;
  if (job.id === state.submittedId) $('submit-message').textContent = stateWords(job);
  showProgress(job);
  if (job.terminal) {
    if (job.hasResult && state.planShown !== job.id) showPlan(job.id).catch(planGone(job.id));
  } else if (!state.events) {
    follow(job.id);
  }
  markCurrentRow();
}

function follow(id) {
  let latest = null; // the last job the stream sent, for each progress event to update
  state.events = Api.events(id, {
    onJob: (job) => {
      latest = Api.jobView(job);
      if (state.jobId === id) showJob(latest);
    },
    onProgress: (p) => {
      if (state.jobId !== id) return;
      const text = $('progress-text').dataset;
      const job = latest || { id, state: 'running', terminal: false, queuePosition: null };
      showProgress({ ...job, state: 'running', terminal: false, progress: Api.progressView(p) });
      text.updates = String(Number(text.updates || 0) + 1);
    },
    onDone: (job) => {
      state.events = null;
      if (state.jobId === id) showJob(Api.jobView(job));
      refreshJobs(false).catch(noticed);
    },
    // The stream closed for good (the job deleted meanwhile): what is the job now?
    onClosed: () => {
      state.events = null;
      if (state.jobId === id) openJob(id).catch(noticed);
    },
  });
}

function stopFollowing() {
  if (state.events) state.events.close();
  state.events = null;
}

// The job is gone (deleted elsewhere, or expired): say so, forget it, refresh the list.
// No job shown: its stream closed, its panels hidden, its tracks off the map.
function closeJob() {
  stopFollowing();
  state.jobId = null;
  $('job-panel').hidden = true;
  $('plan-panel').hidden = true;
  state.drawn = [];
  redrawPlans();
}

function forgetGoneJob(id) {
  notify(`Job ${id} is gone: deleted, or expired from the store.`);
  if (state.jobId === id) closeJob();
  return refreshJobs(false);
}

// A plan that could not be had: its job gone, or a failure noticed (and the plan fetched again
// when the job is shown again).
const planGone = (id) => (e) => {
  if (state.planShown === id) state.planShown = null;
  if (isGone(e)) return forgetGoneJob(id);
  noticed(e);
  return null;
};

async function cancelJob() {
  const id = state.jobId;
  try {
    showJob(Api.jobView(await Api.cancel(id)));
  } catch (e) {
    if (isGone(e)) return forgetGoneJob(id);
    $('job-error').hidden = false;
    $('job-error').textContent = e.message;
  }
  return null;
}

async function deleteJob() {
  const id = state.jobId;
  try {
    await Api.remove(id);
  } catch (e) {
    if (!isGone(e)) throw e;
  }
  closeJob();
  await refreshJobs(false);
}

// The job, and its scenario in the editor (with its name) to edit and submit again.
async function openJob(id) {
  notify('');
  const opening = ++state.opening;
  let job;
  try {
    job = Api.jobView(await Api.job(id));
  } catch (e) {
    if (isGone(e)) return forgetGoneJob(id);
    throw e;
  }
  if (state.opening !== opening) return null; // another job was opened meanwhile
  showJob(job);
  const scenario = await Api.scenario(id);
  if (state.opening !== opening) return null;
  if (scenario && mayReplaceEdits(`the scenario of job ${id}`)) {
    setScenario(JSON.stringify(scenario, null, 2));
    $('job-name').value = job.name || '';
  }
  return null;
}

// --- the plan ------------------------------------------------------------------------------

function summaryRows(plan) {
  const rows = [['energy (mission)', kJ(plan.energyJ)], ['lower bound', kJ(plan.lowerBoundJ)],
                ['gap to the bound', percent(plan.gap)],
                ['mission time', seconds(plan.durationS)]];
  if (plan.laps !== null) {
    rows.push(['laps', String(plan.laps)], ['energy (one lap)', kJ(plan.lapEnergyJ)],
              ['period (one lap)', seconds(plan.lapDurationS)]);
    if (plan.pattern) rows.push(['pattern', plan.pattern]);
  }
  if (plan.legs !== null) rows.push(['legs', String(plan.legs)]);
  if (plan.fleet) rows.push(...fleetSummaryRows(plan.fleet));
  else if (plan.hasFlight)
    rows.push(['slot', plan.slotS === null ? 'one per leg' : seconds(plan.slotS, 2)]);
  rows.push(['wind', windWords(plan.windVelocity)]);
  return rows;
}

function fleetSummaryRows(fleet) {
  return [['aircraft', String(fleet.aircraft.length)], ['objective', fleet.objective],
          ['makespan', seconds(fleet.makespanS)],
          ['baseline energy', kJ(fleet.baselineEnergyJ)],
          ['energy saved vs baseline', percent(fleet.energyGain)],
          ['baseline makespan', seconds(fleet.baselineMakespanS)],
          ['makespan saved vs baseline', percent(fleet.makespanGain)]];
}

// Bits are the whole mission's; a cyclical plan's lap collects its share of them.
function buoyRows(plan) {
  return plan.buoys.map((b) => {
    const short = !(b.collectedBits >= b.requiredBits * (1 - 1e-6));
    const lap = plan.laps !== null ? ` (${Mbit(b.lapCollectedBits)} per lap)` : '';
    return [b.id, `${Mbit(b.collectedBits)} of ${Mbit(b.requiredBits)}${lap}`, short];
  });
}

function violationRows(plan) {
  const rows = [];
  for (const [name, value] of Object.entries(plan.violations)) {
    if (name === 'feasible') continue;
    rows.push([name, typeof value === 'number' ? value.toExponential(2) : String(value),
               name === 'worst_scaled' && !plan.feasible]);
  }
  rows.push(['feasible', String(plan.feasible), !plan.feasible]);
  return rows;
}

// A plan with nothing to fly has no violations to speak of: no table of zeros.
function showViolations(plan) {
  const target = $('plan-violations');
  target.hidden = !plan.hasFlight;
  if (plan.hasFlight) table(target, 'Worst violations', violationRows(plan));
  else target.replaceChildren();
}

// "41.2 % (95 %: 38.2–44.3 %)".
const probability = (p) =>
  `${percent(p.value)} (95 %: ${fixed(per(p.low, 0.01), 1)}–${percent(p.high)})`;

function riskCaption(risk) {
  const fresh = risk.outOfSample ? ', fresh draws' : '';
  return `risk (${risk.samples} draws, seed ${risk.seed}${fresh})`;
}

// A buoy is short beyond 1e-4 of its data: two decimals of a percent show it.
function riskRows(risk) {
  const { energyJ: energy, worstBuoyFraction: worst } = risk;
  return [['P(any failure)', probability(risk.any)],
          ['P(data shortfall)', probability(risk.dataShortfall)],
          ['P(envelope breach)', probability(risk.envelope)],
          ['P(battery flat)', risk.battery ? probability(risk.battery) : 'no battery given'],
          ['energy mean / p95', `${fixed(per(energy.mean, 1e3), 2)} / ${kJ(energy.p95)}`],
          ['worst buoy\'s share p5 / min', `${percent(worst.p5, 2)} / ${percent(worst.min, 2)}`]];
}

const SPREAD_MARKS = ['p50', 'mean', 'p95', 'max'];

// A spread over the draws (schema Spread) as a small strip: a tick at each of p50, mean, p95
// and max on an axis from just below the least of them to the max.
function spreadPlot(spread, { title, scale, unit, decimals }) {
  const width = 260;
  const height = 46;
  const margin = 10;
  const values = SPREAD_MARKS.map((k) => spread[k]).filter((v) => typeof v === 'number');
  const svg = svgElement('svg', { viewBox: `0 0 ${width} ${height}`, class: 'spread',
                                  role: 'img', 'aria-label': title });
  svg.append(svgElement('title', {}, title));
  if (values.length === 0) return svg;
  const low = Math.min(...values);
  const high = Math.max(...values);
  const span = high - low || Math.abs(high) || 1;
  const x = (v) => margin + ((v - (low - 0.05 * span)) / (1.1 * span)) * (width - 2 * margin);
  svg.append(svgElement('line', { x1: margin, x2: width - margin, y1: 20, y2: 20,
                                  class: 'axis' }));
  for (const [k, index] of SPREAD_MARKS.map((m, i) => [m, i])) {
    const v = spread[k];
    if (typeof v !== 'number') continue;
    const words = `${k} ${fixed(v / scale, decimals)} ${unit}`;
    const mark = svgElement('line', { x1: x(v), x2: x(v), y1: 10, y2: 30, class: `mark ${k}`,
                                      'data-stat': k });
    mark.append(svgElement('title', {}, words));
    svg.append(mark, svgElement('text', { x: x(v), y: index % 2 ? 44 : 8, class: 'mark-label',
                                          'text-anchor': 'middle' }, k));
  }
  return svg;
}

// Only a plan of a scenario with wind.uncertainty has a risk; no empty table for the others.
function showRisk(risk) {
  const target = $('plan-risk');
  const plots = $('risk-plots');
  target.hidden = risk === null;
  plots.hidden = risk === null;
  if (!risk) {
    target.replaceChildren();
    plots.replaceChildren();
    return;
  }
  table(target, riskCaption(risk), riskRows(risk));
  plots.replaceChildren(
    element('figure', {}, spreadPlot(risk.energyJ, { title: 'energy as flown over the draws',
                                                     scale: 1e3, unit: 'kJ', decimals: 2 }),
            element('figcaption', {}, 'energy as flown, kJ')),
    element('figure', {}, spreadPlot(risk.durationS, { title: 'mission time as flown over the draws',
                                                       scale: 1, unit: 's', decimals: 1 }),
            element('figcaption', {}, 'mission time as flown, s')));
}

// Why a format cannot be had of this plan, or null: every format but the plan document (the
// first of the registry) is 422 for a plan with nothing to fly.
function unavailable(format, plan) {
  if (!plan.hasFlight && format !== state.formats[0]) return 'the plan has nothing to fly';
  if (format.needsOrigin && !plan.hasOrigin) return 'needs an origin in the scenario';
  return null;
}

function downloadItems(id, plan, uav = null) {
  return state.formats.map((f) => {
    const why = unavailable(f, plan);
    if (why) return element('li', {}, element('span', { class: 'off', title: why }, f.name));
    const file = uav === null ? `${id}.${f.extension}` : `${id}-${uav}.${f.extension}`;
    const label = uav === null ? `download the plan as ${f.name}`
      : `download aircraft ${uav}'s tour as ${f.name}`;
    return element('li', {}, element('a', { href: Api.resultUrl(id, f.name, uav),
      download: file, 'data-format': f.name, 'aria-label': label }, f.name));
  });
}

// Each aircraft in the colour the server's fleet SVG gives it, as the map does.
const aircraftColour = (i) => PlanTracks.COLOURS[i % PlanTracks.COLOURS.length];

function batteryBar(aircraft, colour) {
  const used = aircraft.batteryUsed;
  const bar = element('span', { class: 'battery', role: 'img',
    'aria-label': `battery ${percent(used)} used of ${kJ(aircraft.batteryJ)}` });
  const fill = element('span', { class: 'battery-used' });
  fill.style.width = `${Math.min(100, Math.max(0, (used ?? 0) * 100))}%`;
  fill.style.background = aircraft.withinBattery ? colour : '#c62828';
  bar.append(fill);
  return element('span', { class: 'battery-cell' }, bar,
                 ` ${percent(used)} of ${kJ(aircraft.batteryJ)}`);
}

function showFleet(id, plan) {
  const target = $('plan-fleet');
  target.hidden = plan.fleet === null;
  if (!plan.fleet) {
    target.replaceChildren();
    return;
  }
  const rows = plan.fleet.aircraft.map((a, i) => {
    const colour = aircraftColour(i);
    const swatch = element('span', { class: 'swatch', 'aria-hidden': 'true' });
    swatch.style.background = colour;
    const downloads = a.hasPlan
      ? element('ul', { class: 'downloads' }, ...downloadItems(id, plan, a.uav))
      : (a.message || 'nothing to do');
    return [element('span', { 'data-uav': a.uav, 'data-colour': colour }, swatch, a.uav),
            a.buoys.join(', ') || 'none', kJ(a.energyJ), seconds(a.durationS),
            batteryBar(a, colour), downloads];
  });
  target.replaceChildren(gridTable('Aircraft', ['aircraft', 'buoys', 'energy', 'time',
                                                'battery used', 'downloads'], rows,
                                   { id: 'fleet-table' }));
}

// A plan's replans (null: the server does not list them): each one's time, wind, energy and
// status, and the latest's figures.
async function showReplans(id) {
  const target = $('plan-replans');
  target.hidden = true;
  target.replaceChildren();
  const replans = await Api.replans(id);
  if (state.jobId !== id || !replans || replans.length === 0) return null;
  const rows = replans.map((r) => [String(r.index), seconds(r.fromTimeS), windWords(r.windVelocity),
                                   kJ(r.plan.energyJ), r.plan.status]);
  const latest = replans[replans.length - 1];
  const figures = element('table', { class: 'numbers', id: 'replan-latest' });
  table(figures, `Latest replan (${latest.index}): the rest of the mission`,
        summaryRows(latest.plan));
  target.append(gridTable('Replans', ['replan', 'from (mission time)', 'wind measured',
                                      'energy (rest)', 'status'], rows, { id: 'replan-list' }),
                figures);
  target.hidden = false;
  return latest;
}

// The plan's tracks on the map, and the latest replan's rest of the mission over them.
function drawOnMap(id, planDocument, latestReplan) {
  state.drawn = [{ key: id, label: null, plan: planDocument }];
  if (latestReplan) {
    state.drawn.push({ key: `${id}/replan`, label: `latest replan (${latestReplan.index})`,
                       plan: latestReplan.document });
  }
  redrawPlans();
}

// The shown plans in the map's frame, again after each edit of the scenario (its origin may
// have moved: each plan stays where it flies).
function redrawPlans() {
  const map = state.editor.map;
  map.setPlans(PlanTracks.compare(state.drawn, map.frame()));
}

// The compared plans' tracks on a map of their own, about the first one's origin (each plan
// is drawn through latitude and longitude, so plans of other origins fall where they fly).
function drawCompared(compared) {
  if (!state.compareMap) state.compareMap = MapView.create($('compare-map'));
  const map = state.compareMap;
  const origin = (compared.find((c) => c.plan.origin) || { plan: {} }).plan.origin || null;
  map.setScenario(null, { fallbackOrigin: origin });
  map.setPlans(PlanTracks.compare(compared.map((c) => ({ key: c.id, label: c.name || c.id,
                                                          plan: c.plan })), map.frame()));
  map.fit();
}

async function showPlan(id) {
  state.planShown = id;
  const planDocument = await Api.plan(id);
  const plan = Api.planView(planDocument);
  if (state.jobId !== id) return;
  $('plan-status').textContent = plan.status;
  $('plan-status').className = `state ${plan.status}`;
  $('plan-message').textContent = plan.message + plan.warnings.map((w) => ` ⚠ ${w}`).join('');
  table($('plan-summary'), 'Plan', summaryRows(plan));
  table($('plan-buoys'), 'Bits per buoy', buoyRows(plan));
  showViolations(plan);
  showRisk(plan.risk);
  showFleet(id, plan);
  $('downloads').replaceChildren(...downloadItems(id, plan));
  $('plan-svg').replaceChildren(); // not the previous plan's drawing beside this plan's figures
  $('plan-panel').hidden = false;
  const latestReplan = await showReplans(id);
  if (state.jobId !== id) return;
  drawOnMap(id, planDocument, latestReplan);
  if (!plan.hasFlight) {
    $('plan-svg').textContent = 'No trajectory: the plan has nothing to fly.';
    return;
  }
  // The service's own SVG (no scripts in it), inline so that it scales with the page.
  const svg = await Api.svg(id);
  if (state.jobId === id) $('plan-svg').innerHTML = svg.slice(svg.indexOf('<svg'));
}

// --- comparing plans -----------------------------------------------------------------------

function selectedForCompare() {
  return [...document.querySelectorAll('#jobs input.compare:checked')].map((c) => ({
    id: c.dataset.id, name: c.dataset.name || '',
  }));
}

function updateCompareButton() {
  $('compare').disabled = selectedForCompare().length < 2;
}

function compareRow(job, plan) {
  const risk = plan.risk ? probability(plan.risk.any) : 'n/a';
  return [job.name || job.id, plan.missionType || 'n/a', kJ(plan.energyJ),
          seconds(plan.durationS), plan.laps === null ? 'n/a' : String(plan.laps),
          plan.pattern || 'n/a', windWords(plan.windVelocity), risk];
}

// The selected jobs' plans side by side; each listener (the map) gets the plan documents.
async function comparePlans() {
  const jobs = selectedForCompare();
  const documents = await Promise.all(jobs.map((j) => Api.plan(j.id).catch((e) => {
    if (isGone(e) || e.status === 409) return null;
    throw e;
  })));
  const compared = jobs.map((job, k) => ({ ...job, plan: documents[k] }))
    .filter((c) => c.plan !== null);
  const rows = compared.map((c) => compareRow(c, Api.planView(c.plan)));
  $('compare-table').replaceChildren(gridTable('Plans compared', ['job', 'mission', 'energy',
    'time', 'laps', 'pattern', 'wind', 'P(any failure)'], rows, { id: 'compare-grid' }));
  $('compare-panel').hidden = false;
  if (compared.length < jobs.length) notify('Some selected jobs have no plan to compare.');
  for (const listener of state.compareListeners) listener(compared);
}

// The hook for the map: listener([{id, name, plan}]) with each compared plan document.
function whenPlansCompared(listener) {
  state.compareListeners.push(listener);
}

// --- the job list --------------------------------------------------------------------------

function markCurrentRow() {
  for (const tr of document.querySelectorAll('#jobs tbody tr'))
    tr.classList.toggle('current', tr.dataset.id === state.jobId);
}

function jobRow(job, checked) {
  const open = element('button', { type: 'button', 'aria-label': `open job ${job.id}` }, 'open');
  open.addEventListener('click', guarded(() => openJob(job.id)));
  const pick = element('input', { type: 'checkbox', class: 'compare', 'data-id': job.id,
                                  'data-name': job.name || '',
                                  'aria-label': `compare job ${job.name || job.id}` });
  pick.checked = checked;
  // Any ended job may have a plan (the Redis store's list says result_available false for
  // all): one without is left out of the comparison.
  pick.disabled = !job.terminal;
  pick.addEventListener('change', updateCompareButton);
  return element('tr', { 'data-id': job.id }, element('td', {}, pick),
                 element('td', {}, element('code', {}, job.id)),
                 element('td', { class: 'name' }, job.name || ''),
                 element('td', {}, element('span', { class: `state ${job.state}` }, job.state)),
                 element('td', { class: 'created' }, job.createdAt),
                 element('td', {}, job.planStatus || ''),
                 element('td', {}, job.energyJ === null ? '' : kJ(job.energyJ)),
                 element('td', {}, open));
}

async function refreshJobs(toFirstPage) {
  if (toFirstPage) {
    state.cursors = [null];
    state.page = 0;
  }
  const listing = ++state.listing;
  $('newer').disabled = $('older').disabled = true; // until this page is shown
  const page = await Api.list(PAGE_SIZE, state.cursors[state.page]);
  if (listing !== state.listing) return; // a newer listing was asked for meanwhile
  state.cursors.length = state.page + 1;
  if (page.next_cursor) state.cursors.push(page.next_cursor);
  const kept = new Set(selectedForCompare().map((j) => j.id));
  // A fleet job's tours are jobs of their own (Job.parent), listed beside it: they are its
  // plan's parts, not a dispatcher's jobs.
  const jobs = page.jobs.map(Api.jobView);
  const tours = jobs.filter((job) => job.parent !== null).length;
  document.querySelector('#jobs tbody').replaceChildren(...jobs
    .filter((job) => job.parent === null).map((job) => jobRow(job, kept.has(job.id))));
  $('fleet-tours').textContent = tours ? `${tours} tours of fleet jobs on this page not shown` : '';
  $('page-number').textContent = `page ${state.page + 1}`;
  $('newer').disabled = state.page === 0;
  $('older').disabled = state.cursors.length <= state.page + 1;
  updateCompareButton();
  markCurrentRow();
}

function turnPage(delta) {
  state.page += delta;
  return refreshJobs(false);
}

// --- start ---------------------------------------------------------------------------------

async function start() {
  state.editor = Editor.mount({ panel: $('map-panel'), textarea: $('scenario') });
  $('scenario').addEventListener('input', redrawPlans); // after the editor's: its frame is new
  whenPlansCompared(drawCompared);
  $('example').addEventListener('change', guarded(pickExample));
  $('file').addEventListener('change', (e) => readFile(e.target.files[0]));
  wireDrop();
  $('submit').addEventListener('click', guarded(submit));
  $('cancel').addEventListener('click', guarded(cancelJob));
  $('delete').addEventListener('click', guarded(deleteJob));
  $('refresh').addEventListener('click', guarded(() => refreshJobs(false)));
  $('newer').addEventListener('click', guarded(() => turnPage(-1)));
  $('older').addEventListener('click', guarded(() => turnPage(+1)));
  $('compare').addEventListener('click', guarded(comparePlans));
  state.formats = (await Api.formats()).map(Api.formatView);
  await Promise.all([loadExamples(), refreshJobs(true)]);
  document.body.dataset.ready = 'true';
}

start();
