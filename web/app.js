// The dispatcher page: a scenario in, a job followed by its event stream, the plan out. Every
// call and field read goes through Api (api.js).
'use strict';

const $ = (id) => document.getElementById(id);
const PAGE_SIZE = 10;

const state = {
  jobId: null, // the job shown
  events: null, // its EventSource while it runs
  planShown: null, // the job whose plan is shown
  timeLimits: new Map(), // job id -> the time limit its scenario set, for the progress bar
  formats: [],
  cursors: [null], // cursors[i] opens page i of the job list; the last is the next page's
  page: 0,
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

function element(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
}

function table(target, caption, rows) {
  target.replaceChildren(element('caption', {}, caption));
  for (const [name, value, bad] of rows)
    target.append(element('tr', {}, element('th', {}, name),
                          element('td', bad ? { class: 'bad' } : {}, value)));
}

// --- the scenario --------------------------------------------------------------------------

function setScenario(text) {
  $('scenario').value = text;
  $('fields').hidden = true;
  $('submit-message').textContent = '';
}

async function loadExamples() {
  const names = await Api.examples();
  for (const name of names) $('example').append(element('option', { value: name }, name));
}

async function pickExample() {
  const name = $('example').value;
  if (!name) return;
  setScenario(JSON.stringify(await Api.example(name), null, 2));
}

function readFile(file) {
  if (file) file.text().then(setScenario);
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

async function submit() {
  const text = $('scenario').value;
  $('fields').hidden = true;
  $('submit-message').textContent = 'submitting…';
  let scenario = null;
  try {
    scenario = JSON.parse(text);
  } catch (e) {
    // The server's answer says it too (malformed-json); this says where.
  }
  try {
    const job = Api.jobView(await Api.submit(text));
    state.timeLimits.set(job.id, Api.timeLimitS(scenario));
    $('submit-message').textContent = job.cached ? 'answered from the result cache' : 'queued';
    showJob(job);
    refreshJobs(true);
  } catch (e) {
    if (!(e instanceof Api.ProblemError)) throw e;
    $('submit-message').textContent = e.message;
    const errors = e.fieldErrors();
    if (scenario !== null && errors.length > 0) showFieldErrors(scenario, errors);
  }
}

// --- the job -------------------------------------------------------------------------------

function showProgress(job) {
  const bar = $('progress-bar');
  const limit = state.timeLimits.get(job.id);
  const p = job.progress;
  if (job.terminal) bar.value = 1;
  else if (p && limit) bar.value = Math.min(1, p.elapsedS / limit);
  else bar.removeAttribute('value'); // indeterminate: the server's time limit is not known
  let words = job.state;
  if (job.queuePosition !== null && job.queuePosition !== undefined)
    words += `, ${job.queuePosition} ahead`;
  if (p) {
    words = `${p.phase} · iteration ${p.iteration} · ${fixed(p.elapsedS, 1)} s`;
    if (limit) words += ` of ${limit} s`;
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
  }
  $('job-panel').hidden = false;
  $('job-id').textContent = job.id;
  $('job-state').textContent = job.state;
  $('job-state').className = `state ${job.state}`;
  $('job-error').hidden = !job.error;
  $('job-error').textContent = job.error || '';
  $('cancel').hidden = job.terminal;
  $('delete').hidden = !job.terminal;
  showProgress(job);
  if (job.terminal) {
    if (job.hasResult && state.planShown !== job.id) showPlan(job.id);
  } else if (!state.events) {
    follow(job.id);
  }
  markCurrentRow();
}

function follow(id) {
  state.events = Api.events(id, {
    onJob: (job) => state.jobId === id && showJob(Api.jobView(job)),
    onProgress: (p) => {
      if (state.jobId !== id) return;
      const text = $('progress-text').dataset;
      showProgress({ id, state: 'running', terminal: false, progress: Api.progressView(p) });
      text.updates = String(Number(text.updates || 0) + 1);
    },
    onDone: (job) => {
      state.events = null;
      if (state.jobId === id) showJob(Api.jobView(job));
      refreshJobs(false);
    },
  });
}

function stopFollowing() {
  if (state.events) state.events.close();
  state.events = null;
}

async function cancelJob() {
  try {
    showJob(Api.jobView(await Api.cancel(state.jobId)));
  } catch (e) {
    $('job-error').hidden = false;
    $('job-error').textContent = e.message;
  }
}

async function deleteJob() {
  await Api.remove(state.jobId);
  stopFollowing();
  state.jobId = null;
  $('job-panel').hidden = true;
  $('plan-panel').hidden = true;
  refreshJobs(false);
}

async function openJob(id) {
  showJob(Api.jobView(await Api.job(id)));
}

// --- the plan ------------------------------------------------------------------------------

function summaryRows(plan) {
  const rows = [['energy (mission)', kJ(plan.energyJ)], ['lower bound', kJ(plan.lowerBoundJ)],
                ['gap to the bound', percent(plan.gap)]];
  if (plan.laps !== null) {
    rows.push(['laps', String(plan.laps)], ['period (one lap)', `${fixed(plan.periodS, 1)} s`],
              ['mission time', `${fixed(plan.periodS * plan.laps, 1)} s`]);
    if (plan.pattern) rows.push(['pattern', plan.pattern]);
  } else {
    rows.push(['flight time', `${fixed(plan.durationS, 1)} s`]);
  }
  if (plan.legs !== null) rows.push(['legs', String(plan.legs)]);
  rows.push(['slot', plan.slotS === null ? 'one per leg' : `${fixed(plan.slotS, 2)} s`]);
  return rows;
}

function buoyRows(plan) {
  const perLap = plan.laps !== null ? ' per lap' : '';
  return plan.buoys.map((b) => {
    const collected = plan.laps !== null ? b.collectedBits * plan.laps : b.collectedBits;
    const short = collected < b.requiredBits * (1 - 1e-6);
    return [b.id, `${Mbit(collected)} of ${Mbit(b.requiredBits)}` +
            (perLap ? ` (${Mbit(b.collectedBits)}${perLap})` : ''), short];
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

// Only a plan of a scenario with wind.uncertainty has a risk; no empty table for the others.
function showRisk(risk) {
  const target = $('plan-risk');
  target.hidden = risk === null;
  if (risk) table(target, riskCaption(risk), riskRows(risk));
  else target.replaceChildren();
}

function showDownloads(id, plan) {
  const list = $('downloads');
  list.replaceChildren();
  for (const f of state.formats) {
    // Every format but the plan document (the first) is 422 for a plan with nothing to fly.
    const why = !plan.hasFlight && f !== state.formats[0] ? 'the plan has nothing to fly'
      : f.needsOrigin && !plan.hasOrigin ? 'needs an origin in the scenario' : null;
    if (why) {
      list.append(element('li', {}, element('span', { class: 'off', title: why }, f.name)));
      continue;
    }
    list.append(element('li', {}, element('a', { href: Api.resultUrl(id, f.name),
      download: `${id}.${f.extension}`, 'data-format': f.name }, f.name)));
  }
}

async function showPlan(id) {
  state.planShown = id;
  const plan = Api.planView(await Api.plan(id));
  if (state.jobId !== id) return;
  $('plan-status').textContent = plan.status;
  $('plan-status').className = `state ${plan.status}`;
  $('plan-message').textContent = plan.message + plan.warnings.map((w) => ` ⚠ ${w}`).join('');
  table($('plan-summary'), 'Plan', summaryRows(plan));
  table($('plan-buoys'), 'Bits per buoy', buoyRows(plan));
  table($('plan-violations'), 'Worst violations', violationRows(plan));
  showRisk(plan.risk);
  showDownloads(id, plan);
  $('plan-svg').replaceChildren(); // not the previous plan's drawing beside this plan's figures
  $('plan-panel').hidden = false;
  if (!plan.hasFlight) {
    $('plan-svg').textContent = 'No trajectory: the plan has nothing to fly.';
    return;
  }
  // The service's own SVG (no scripts in it), inline so that it scales with the page.
  const svg = await Api.svg(id);
  if (state.jobId === id) $('plan-svg').innerHTML = svg.slice(svg.indexOf('<svg'));
}

// --- the job list --------------------------------------------------------------------------

function markCurrentRow() {
  for (const tr of document.querySelectorAll('#jobs tbody tr'))
    tr.classList.toggle('current', tr.dataset.id === state.jobId);
}

async function refreshJobs(toFirstPage) {
  if (toFirstPage) {
    state.cursors = [null];
    state.page = 0;
  }
  const page = await Api.list(PAGE_SIZE, state.cursors[state.page]);
  state.cursors.length = state.page + 1;
  if (page.next_cursor) state.cursors.push(page.next_cursor);
  const body = document.querySelector('#jobs tbody');
  body.replaceChildren();
  for (const raw of page.jobs) {
    const job = Api.jobView(raw);
    const open = element('button', { type: 'button' }, 'open');
    open.addEventListener('click', () => openJob(job.id));
    const tr = element('tr', { 'data-id': job.id }, element('td', {}, element('code', {}, job.id)),
                       element('td', {}, element('span', { class: `state ${job.state}` },
                                                 job.state)),
                       element('td', {}, job.createdAt), element('td', {}, job.planStatus || ''),
                       element('td', {}, job.energyJ === null ? '' : kJ(job.energyJ)),
                       element('td', {}, open));
    body.append(tr);
  }
  $('page-number').textContent = `page ${state.page + 1}`;
  $('newer').disabled = state.page === 0;
  $('older').disabled = state.cursors.length <= state.page + 1;
  markCurrentRow();
}

function turnPage(delta) {
  state.page += delta;
  refreshJobs(false);
}

// --- start ---------------------------------------------------------------------------------

async function start() {
  state.editor = Editor.mount({ panel: $('map-panel'), textarea: $('scenario') });
  $('example').addEventListener('change', pickExample);
  $('file').addEventListener('change', (e) => readFile(e.target.files[0]));
  wireDrop();
  $('submit').addEventListener('click', submit);
  $('cancel').addEventListener('click', cancelJob);
  $('delete').addEventListener('click', deleteJob);
  $('refresh').addEventListener('click', () => refreshJobs(false));
  $('newer').addEventListener('click', () => turnPage(-1));
  $('older').addEventListener('click', () => turnPage(+1));
  state.formats = (await Api.formats()).map(Api.formatView);
  await Promise.all([loadExamples(), refreshJobs(true)]);
  document.body.dataset.ready = 'true';
}

start();
