// The dispatcher page (/) and the API reference (/docs) in a real browser: Debian's chromium
// driven by playwright-core, against the real `buoyplan serve` on 127.0.0.1, once with the
// memory store and once with a real redis-server started here.
// Steps: the page loads; a scenario with three bad fields shows each error beside its field;
// the risk example's plan, and a risk-bounded one's, show each risk figure of the plan document;
// an example is picked and submitted, its plan appears (tables, inline SVG; no risk: it has no
// uncertainty) and one format is downloaded and compared with GET /result; a plan with nothing
// to fly shows no figures; a long job's progress moves and it is cancelled;
// the job list opens a job. /docs renders the operations and the example with no request to
// any address but the server's.
// Environment: BUOYPLAN (the binary), SOURCE_DIR; CHROMIUM (default /usr/bin/chromium).
'use strict';

const { spawn } = require('node:child_process');
const fs = require('node:fs');
const net = require('node:net');
const os = require('node:os');
const path = require('node:path');
const { chromium } = require('playwright-core');

const SOURCE_DIR = process.env.SOURCE_DIR || path.resolve(__dirname, '..', '..');
const BUOYPLAN = process.env.BUOYPLAN || path.join(SOURCE_DIR, 'build', 'buoyplan');
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
const HOST = '127.0.0.1';
const STEP_TIMEOUT_MS = 60000; // a bound on each wait, not a measure of speed

let passed = 0;
let failed = 0;
function check(condition, what, detail = '') {
  if (condition) {
    passed += 1;
    console.log(`ok   ${what}`);
  } else {
    failed += 1;
    console.log(`FAIL ${what}${detail ? `\n     ${String(detail).slice(0, 1500)}` : ''}`);
  }
  return condition;
}

function freePort() {
  return new Promise((resolve, reject) => {
    const server = net.createServer();
    server.listen(0, HOST, () => {
      const { port } = server.address();
      server.close(() => resolve(port));
    });
    server.on('error', reject);
  });
}

// Starts a process and resolves once a line of its output matches `ready` (with the match).
function start(command, args, ready, what) {
  return new Promise((resolve, reject) => {
    const child = spawn(command, args, { stdio: ['ignore', 'pipe', 'pipe'] });
    let output = '';
    const timer = setTimeout(() => reject(new Error(`${what} did not start:\n${output}`)), 20000);
    const read = (chunk) => {
      output += chunk;
      const match = output.match(ready);
      if (match) {
        clearTimeout(timer);
        resolve({ child, match });
      }
    };
    child.stdout.on('data', read);
    child.stderr.on('data', read);
    child.on('exit', (code) => reject(new Error(`${what} exited ${code}:\n${output}`)));
  });
}

async function startRedis() {
  const port = await freePort();
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'buoyplan-page-redis-'));
  const { child } = await start('redis-server', ['--bind', HOST, '--port', String(port), '--dir',
    dir, '--save', '', '--appendonly', 'no'], /Ready to accept connections/, 'redis-server');
  return { child, url: `redis://${HOST}:${port}`, dir };
}

async function startServer(store) {
  const { child, match } = await start(BUOYPLAN, ['serve', '--host', HOST, '--port', '0',
    '--workers', '1', '--store', store], /listening .*port=(\d+)/, 'buoyplan serve');
  return { child, base: `http://${HOST}:${match[1]}` };
}

const BAD_SCENARIO = {
  buoys: [{ id: 'b1', position: [0, 0], data_bits: -5 }],
  wind: { speed: -3, from_deg: 0 },
  mission: { type: 'transit', start: [-600, 0] },
};

// Each error listed under the row of its field: /mission/end is missing, so under /mission.
async function validationErrors(page) {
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
          `validation: the error at ${pointer} is shown beside ${field}`, JSON.stringify(shown));
  }
  check(!(await page.isVisible('#job-panel')), 'validation: no job was created');
}

async function submitExample(page, base, label) {
  await page.selectOption('#example', 'chain_calm_600M.json');
  await page.waitForFunction(() => document.getElementById('scenario').value.includes('"buoys"'));
  // The risk plans were shown before: wait for this job's plan, not theirs. Its drawing is held
  // back until the page shows its figures, which must not sit beside the last plan's drawing.
  const isSvg = (url) => url.searchParams.get('format') === 'svg';
  let release;
  const held = new Promise((resolve) => { release = resolve; });
  await page.route(isSvg, async (route) => {
    await held;
    await route.continue();
  });
  const id = await submitForPlan(page);
  check((await page.$('#plan-svg svg')) === null,
        `${label}: the previous plan's drawing is gone before this plan's arrives`);
  release();
  await page.waitForSelector('#plan-panel:not([hidden]) #plan-svg svg',
                             { timeout: STEP_TIMEOUT_MS });
  await page.unroute(isSvg);
  check(/^j/.test(id), `${label}: the job ${id} is shown`);
  check((await page.textContent('#job-state')) === 'succeeded', `${label}: the job succeeded`);
  const summary = await page.textContent('#plan-summary');
  check(/energy \(mission\)\s*[0-9.]+ kJ/.test(summary) && /gap to the bound/.test(summary),
        `${label}: energy and the lower-bound gap are shown`, summary);
  check(/b1\s*[0-9.]+ Mbit of 600\.0 Mbit/.test(await page.textContent('#plan-buoys')),
        `${label}: bits per buoy are shown`);
  check(/feasible/.test(await page.textContent('#plan-violations')),
        `${label}: violations are shown`);
  check(!(await page.isVisible('#plan-risk')) &&
        (await page.$$('#plan-risk tr')).length === 0,
        `${label}: a plan without wind.uncertainty shows no risk`);
  const formats = await page.$$eval('#downloads a', (links) => links.map((a) => a.dataset.format));
  const registry = await (await fetch(`${base}/ui/formats.json`)).json();
  check(registry.every((f) => formats.includes(f.name)),
        `${label}: a download for every format of the registry`, formats.join(' '));

  const [download] = await Promise.all([page.waitForEvent('download'),
                                        page.click('#downloads a[data-format=csv]')]);
  const file = fs.readFileSync(await download.path(), 'utf8');
  const direct = await (await fetch(`${base}/v1/jobs/${id}/result?format=csv`)).text();
  check(download.suggestedFilename() === `${id}.csv` && file === direct && file.includes(','),
        `${label}: the csv download is GET /result?format=csv`, download.suggestedFilename());
  return id;
}

// Issue 24: a plan of a scenario with wind.uncertainty shows its risk. Each figure is the plan
// document's, at the page's rounding, written out here again (not borrowed from app.js).
const pct = (x, decimals = 1) => `${(x * 100).toFixed(decimals)} %`;
const withInterval = (p) =>
  `${pct(p.value)} (95 %: ${(p.ci95[0] * 100).toFixed(1)}–${pct(p.ci95[1])})`;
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

async function riskTable(page) {
  return page.$eval('#plan-risk', (table) => ({
    caption: table.caption ? table.caption.textContent : null,
    ...Object.fromEntries([...table.rows].map((tr) => [tr.cells[0].textContent,
                                                       tr.cells[1].textContent])),
  }));
}

// Submits the textarea's scenario and waits for the new job's plan.
async function submitForPlan(page) {
  const before = await page.textContent('#job-id');
  await page.click('#submit');
  await page.waitForFunction((old) => document.getElementById('job-id').textContent !== old
    && ['succeeded', 'failed'].includes(document.getElementById('job-state').textContent)
    && !document.getElementById('plan-panel').hidden, before, { timeout: STEP_TIMEOUT_MS });
  return page.textContent('#job-id');
}

async function checkRiskShown(page, base, what) {
  const id = await submitForPlan(page);
  const plan = await (await fetch(`${base}/v1/jobs/${id}/result?format=json`)).json();
  const shown = await riskTable(page);
  const expected = plan.risk ? riskShown(plan.risk) : null;
  check(expected !== null && await page.isVisible('#plan-risk') &&
        JSON.stringify(shown) === JSON.stringify(expected),
        `${what}: every risk figure shown is the plan's`,
        `${JSON.stringify(shown)}\n     expected ${JSON.stringify(expected)}`);
  return plan;
}

// The risk example as offered (1 000 draws, no battery); then a risk-bounded plan of it with a
// battery, whose risk comes from fresh draws. The second's fresh seed is above 2^53, so the page
// (a JSON reader of doubles) and this test both hold it rounded.
async function riskPlans(page, base, label) {
  await page.selectOption('#example', 'cyclical_6G_wind10_M15_eight_risk.json');
  await page.waitForFunction(
    () => document.getElementById('scenario').value.includes('uncertainty'));
  const nominal = await checkRiskShown(page, base, `${label}: the risk example`);
  check(nominal.risk && !nominal.risk.out_of_sample && nominal.risk.probability.battery === null,
        `${label}: the risk example's plan is in-sample, without a battery`);
  const scenario = JSON.parse(await page.inputValue('#scenario'));
  scenario.params = { ...(scenario.params || {}), battery_J: 90000 };
  scenario.solver = { risk: { samples: 200, max_probability: 0.05 } };
  await page.fill('#scenario', JSON.stringify(scenario, null, 2));
  const bounded = await checkRiskShown(page, base, `${label}: a risk-bounded plan`);
  check(bounded.risk && bounded.risk.out_of_sample && bounded.risk.probability.battery !== null,
        `${label}: the risk-bounded plan's risk is out of sample, with a battery`);
}

// Issue 21: a failed plan with no trajectory (the small fixed wing in 10 m/s wind) showed
// 0.00 kJ. Its figures are n/a, only its plan document is offered, and no drawing is fetched.
async function nothingToFly(page, label) {
  const scenario = JSON.parse(fs.readFileSync(
    path.join(SOURCE_DIR, 'examples', 'small_fixed_wing_6G_wind5_M15.json'), 'utf8'));
  scenario.wind.speed = 10;
  await page.fill('#scenario', JSON.stringify(scenario, null, 2));
  await page.click('#submit');
  await page.waitForFunction(() => document.getElementById('job-state').textContent === 'failed'
    && !document.getElementById('plan-panel').hidden
    && /nothing to fly/.test(document.getElementById('plan-svg').textContent),
  null, { timeout: STEP_TIMEOUT_MS });
  const summary = await page.textContent('#plan-summary');
  check(/energy \(mission\)\s*n\/a/.test(summary) && !/0\.00 kJ/.test(summary),
        `${label}: a plan with nothing to fly shows no energy, not 0.00 kJ`, summary);
  const links = await page.$$eval('#downloads a', (a) => a.map((l) => l.dataset.format));
  const off = await page.$$eval('#downloads span.off', (s) => s.map((e) => e.title));
  check(links.join(' ') === 'json' && off.length > 0
        && off.every((title) => title === 'the plan has nothing to fly'),
        `${label}: only its plan document is offered`, `${links} / ${off}`);
  return page.textContent('#job-id');
}

// A cyclical sweep by sca in wind runs for half a minute or more (the calm nlp sweep takes
// about a second, too short to cancel): progress must move twice, then cancel ends it.
async function progressAndCancel(page, label) {
  const scenario = JSON.parse(fs.readFileSync(
    path.join(SOURCE_DIR, 'examples', 'cyclical_6G_wind10_auto.json'), 'utf8'));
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
  const seen = await page.evaluate(() => window.seen.filter((s) => /iteration/.test(s.text)));
  const values = seen.map((s) => s.value);
  check(values.every((v, i) => i === 0 || v >= values[i - 1]) &&
        values[values.length - 1] > values[0],
        `${label}: the progress bar moves (${values.map((v) => v.toFixed(3)).join(' ')})`);
  check(/s of 300 s/.test(seen[seen.length - 1].text),
        `${label}: phase and elapsed time are shown`, seen[seen.length - 1].text);
  await page.click('#cancel');
  await page.waitForFunction(() => document.getElementById('job-state').textContent ===
    'cancelled', null, { timeout: STEP_TIMEOUT_MS });
  check(true, `${label}: cancel ends the job cancelled`);
  return page.textContent('#job-id');
}

async function jobList(page, ids, label) {
  await page.click('#refresh');
  await page.waitForFunction((n) => document.querySelectorAll('#jobs tbody tr').length >= n,
                             ids.length, { timeout: STEP_TIMEOUT_MS });
  const rows = await page.$$eval('#jobs tbody tr', (trs) => trs.map((tr) => tr.dataset.id));
  check(ids.every((id) => rows.includes(id)), `${label}: the list shows every job`);
  await page.click(`#jobs tr[data-id="${ids[0]}"] button`);
  await page.waitForFunction((id) => document.getElementById('job-id').textContent === id &&
    !document.getElementById('plan-panel').hidden, ids[0], { timeout: STEP_TIMEOUT_MS });
  check(true, `${label}: open shows the job and its plan again`);
}

async function docs(browser, base) {
  const page = await browser.newPage();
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
  check(errors.length === 0, '/docs: no script error', errors.join(' '));
  await page.close();
}

async function run(browser, store, label) {
  const server = await startServer(store);
  try {
    const page = await browser.newPage({ acceptDownloads: true });
    page.setDefaultTimeout(STEP_TIMEOUT_MS);
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(`${server.base}/`);
    await page.waitForSelector('body[data-ready=true]', { timeout: STEP_TIMEOUT_MS });
    check((await page.$$('#example option')).length > 20, `${label}: the examples are offered`);
    await validationErrors(page);
    await riskPlans(page, server.base, label);
    const succeeded = await submitExample(page, server.base, label);
    const failedPlan = await nothingToFly(page, label);
    const cancelled = await progressAndCancel(page, label);
    await jobList(page, [succeeded, failedPlan, cancelled], label);
    check(errors.length === 0, `${label}: no script error`, errors.join(' '));
    if (store === 'memory') await docs(browser, server.base);
    await page.close();
  } finally {
    server.child.kill('SIGTERM');
  }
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
  console.log(`dispatcher_page: ${passed} passed, ${failed} failed (${took} s)`);
  process.exit(failed ? 1 : 0);
}

main();
