// Every path the dispatcher page calls and every field it reads of the service's answers, in
// one place: when openapi.yaml changes a name, this file is the one to adapt. Same origin: the
// page is served by the API it calls, so no CORS is needed.
'use strict';

const Api = (() => {
  const JSON_HEADERS = { 'Content-Type': 'application/json', Accept: 'application/json' };

  // The body of an answer: JSON (a problem+json too), else text. Throws a ProblemError for 4xx
  // and 5xx, carrying the problem document.
  async function answer(response) {
    const type = response.headers.get('Content-Type') || '';
    const body = type.includes('json') ? await response.json() : await response.text();
    if (!response.ok) throw new ProblemError(response.status, body);
    return body;
  }

  class ProblemError extends Error {
    constructor(status, problem) {
      const detail = problem && typeof problem === 'object' ? problem.detail : String(problem);
      super(`${status}: ${detail}`);
      this.status = status;
      this.problem = problem && typeof problem === 'object' ? problem : null;
    }
    // [{pointer, message}]: every field a 422 names (Problem.errors[].pointer or .parameter).
    fieldErrors() {
      const errors = (this.problem && this.problem.errors) || [];
      return errors.map((e) => ({ pointer: e.pointer ?? e.parameter ?? '', message: e.message }));
    }
  }

  const get = (path) => fetch(path, { headers: { Accept: 'application/json' } }).then(answer);

  return {
    ProblemError,

    // The page's own files: the examples' names and the result formats' registry.
    examples: () => get('/ui/examples.json'),
    example: (name) => get(`/ui/examples/${encodeURIComponent(name)}`),
    formats: () => get('/ui/formats.json'),

    // POST /v1/jobs: the Job (202).
    submit: (scenarioText) =>
      fetch('/v1/jobs', { method: 'POST', headers: JSON_HEADERS, body: scenarioText }).then(answer),
    // GET /v1/jobs?limit=&cursor=: {jobs, next_cursor}.
    list: (limit, cursor) => {
      const query = new URLSearchParams({ limit: String(limit) });
      if (cursor) query.set('cursor', cursor);
      return get(`/v1/jobs?${query}`);
    },
    job: (id) => get(`/v1/jobs/${encodeURIComponent(id)}`),
    cancel: (id) =>
      fetch(`/v1/jobs/${encodeURIComponent(id)}/cancel`, { method: 'POST' }).then(answer),
    remove: (id) =>
      fetch(`/v1/jobs/${encodeURIComponent(id)}`, { method: 'DELETE' }).then((r) => {
        if (!r.ok) return answer(r);
      }),
    // GET /v1/jobs/{id}/result?format=: the plan (JSON) or the text of another format.
    resultUrl: (id, format) => `/v1/jobs/${encodeURIComponent(id)}/result?format=${format}`,
    plan: (id) => get(`/v1/jobs/${encodeURIComponent(id)}/result?format=json`),
    svg: (id) =>
      fetch(`/v1/jobs/${encodeURIComponent(id)}/result?format=svg`).then(answer),

    // GET /v1/jobs/{id}/events: calls onJob(job) for `state` and `done` (data: Job), and
    // onProgress(progress) for `progress` (data: Progress). Returns the EventSource; the caller
    // closes it. EventSource reconnects by itself with Last-Event-ID.
    events: (id, { onJob, onProgress, onDone }) => {
      const source = new EventSource(`/v1/jobs/${encodeURIComponent(id)}/events`);
      source.addEventListener('state', (e) => onJob(JSON.parse(e.data)));
      source.addEventListener('progress', (e) => onProgress(JSON.parse(e.data)));
      source.addEventListener('done', (e) => {
        source.close();
        onDone(JSON.parse(e.data));
      });
      return source;
    },

    // --- reads of a Job -------------------------------------------------------------------
    jobView: (job) => ({
      id: job.id,
      state: job.state, // queued, running, succeeded, failed, cancelled
      terminal: ['succeeded', 'failed', 'cancelled'].includes(job.state),
      createdAt: job.created_at,
      progress: job.progress ? Api.progressView(job.progress) : null,
      error: job.error ? `${job.error.code}: ${job.error.message}` : null,
      cached: job.cached,
      hasResult: job.result_available,
      planStatus: job.plan_status,
      energyJ: job.energy_J,
      queuePosition: job.queue_position,
    }),
    progressView: (p) => ({
      phase: p.phase,
      iteration: p.iteration,
      bestEnergyJ: p.best_energy_J,
      elapsedS: p.elapsed_s,
    }),

    // --- reads of a Plan ------------------------------------------------------------------
    planView: (plan) => ({
      status: plan.status,
      message: plan.message,
      energyJ: plan.energy_J, // the whole mission
      lowerBoundJ: plan.lower_bound_J,
      gap: plan.gap_to_lower_bound, // (energy - bound) / bound
      durationS: plan.duration_s, // a cyclical plan's: one lap
      laps: plan.laps ?? null, // cyclical plans only
      periodS: plan.lap ? plan.lap.period_s : null, // one lap, cyclical plans only
      pattern: plan.pattern ?? null, // circle, eight, loops (cyclical plans)
      slotS: plan.slot_s ?? null, // absent for a tour: each leg has a slot of its own
      missionType: plan.mission ? plan.mission.type : null,
      legs: Array.isArray(plan.legs) ? plan.legs.length : null, // tours only
      hasOrigin: Boolean(plan.origin),
      // [] for a failed or cancelled solve's plan: its figures are null, its formats 422.
      hasFlight: Array.isArray(plan.trajectory) && plan.trajectory.length > 0,
      buoys: (plan.buoys || []).map((b, k) => ({
        id: b.id,
        requiredBits: b.data_bits,
        collectedBits: (plan.collected_bits || [])[k], // a cyclical plan's: one lap's
      })),
      violations: plan.violations || {}, // {name: worst value, worst_scaled, feasible}
      feasible: plan.violations ? plan.violations.feasible : null,
      warnings: plan.warnings || [],
      risk: plan.risk ? Api.riskView(plan.risk) : null, // with wind.uncertainty only
    }),
    // A plan's risk as flown (schema Risk): probabilities {value, low, high}; spreads as sent.
    riskView: (r) => ({
      samples: r.samples,
      seed: r.seed,
      outOfSample: r.out_of_sample, // fresh draws: a seed the solver did not plan with
      any: Api.probabilityView(r.probability.any),
      dataShortfall: Api.probabilityView(r.probability.data_shortfall),
      envelope: Api.probabilityView(r.probability.envelope),
      battery: r.probability.battery ? Api.probabilityView(r.probability.battery) : null,
      energyJ: r.energy_J, // {mean, p50, p95, max}, null figures for no flight
      worstBuoyFraction: r.worst_buoy_fraction, // {p5, min}
    }),
    probabilityView: (p) => ({ value: p.value, low: p.ci95[0], high: p.ci95[1] }),
    // The scenario's own time limit, for the progress bar (null: the server's).
    timeLimitS: (scenario) =>
      (scenario && scenario.solver && scenario.solver.time_limit_s) || null,
    formatView: (f) => ({
      name: f.name,
      extension: f.extension,
      needsOrigin: f.needs_origin,
    }),
  };
})();
