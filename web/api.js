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
  const jobPath = (id) => `/v1/jobs/${encodeURIComponent(id)}`;
  // A read of a job's part: null for a 404 (the job gone since it was read), so that the page
  // shows nothing of it rather than an error.
  const getUnlessGone = (path) => get(path).catch((e) => {
    if (e instanceof ProblemError && e.status === 404) return null;
    throw e;
  });

  return {
    ProblemError,

    // The page's own files: the examples' names and the result formats' registry.
    examples: () => get('/ui/examples.json'),
    example: (name) => get(`/ui/examples/${encodeURIComponent(name)}`),
    formats: () => get('/ui/formats.json'),

    // POST /v1/jobs?name=: the Job (202). One Idempotency-Key per submission: a retry of the
    // same request is answered with the same job.
    submit: (scenarioText, { name, idempotencyKey }) => {
      const query = name ? `?${new URLSearchParams({ name })}` : '';
      const headers = { ...JSON_HEADERS, 'Idempotency-Key': idempotencyKey };
      return fetch(`/v1/jobs${query}`, { method: 'POST', headers, body: scenarioText })
        .then(answer);
    },
    // GET /v1/jobs?limit=&cursor=: {jobs, next_cursor}.
    list: (limit, cursor) => {
      const query = new URLSearchParams({ limit: String(limit) });
      if (cursor) query.set('cursor', cursor);
      return get(`/v1/jobs?${query}`);
    },
    job: (id) => get(jobPath(id)),
    // GET /v1/jobs/{id}/scenario: the canonical scenario as the job ran it (null: gone).
    scenario: (id) => getUnlessGone(`${jobPath(id)}/scenario`),
    // GET /v1/jobs/{id}/replans: {replans: [{index, received_at, request, plan}]}, plan a
    // ReplanAnswer (null: gone).
    replans: (id) => getUnlessGone(`${jobPath(id)}/replans`)
      .then((r) => (r ? r.replans.map(Api.replanView) : null)),
    cancel: (id) =>
      fetch(`${jobPath(id)}/cancel`, { method: 'POST' }).then(answer),
    remove: (id) =>
      fetch(jobPath(id), { method: 'DELETE' }).then((r) => {
        if (!r.ok) return answer(r);
      }),
    // GET /v1/jobs/{id}/result?format=: the plan (JSON) or the text of another format.
    // ?uav=ID: one aircraft's tour of a fleet plan.
    resultUrl: (id, format, uav = null) => `${jobPath(id)}/result?format=${format}` +
      (uav === null ? '' : `&uav=${encodeURIComponent(uav)}`),
    plan: (id) => get(`${jobPath(id)}/result?format=json`),
    svg: (id) => fetch(`${jobPath(id)}/result?format=svg`).then(answer),

    // GET /v1/jobs/{id}/events: calls onJob(job) for `state` and `done` (data: Job), and
    // onProgress(progress) for `progress` (data: Progress). Returns the EventSource; the caller
    // closes it. EventSource reconnects by itself with Last-Event-ID after a network error;
    // onClosed() when it gives up (an answer that is not a stream: the job is gone).
    events: (id, { onJob, onProgress, onDone, onClosed }) => {
      const source = new EventSource(`${jobPath(id)}/events`);
      source.addEventListener('error', () => {
        if (source.readyState === EventSource.CLOSED) onClosed();
      });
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
      name: job.name ?? null, // given on submission (?name=), else absent or null
      parent: job.parent ?? null, // the fleet job whose tour this job solves
      state: job.state, // queued, running, succeeded, failed, cancelled
      terminal: ['succeeded', 'failed', 'cancelled'].includes(job.state),
      createdAt: job.created_at,
      progress: job.progress ? Api.progressView(job.progress) : null,
      error: job.error ? `${job.error.code}: ${job.error.message}` : null,
      cached: job.cached,
      hasResult: job.result_available,
      planStatus: job.plan_status,
      energyJ: job.energy_J,
      queuePosition: job.queue_position, // queued jobs ahead of it (0: it is next); null unless queued
    }),
    progressView: (p) => ({
      phase: p.phase,
      iteration: p.iteration,
      bestEnergyJ: p.best_energy_J,
      elapsedS: p.elapsed_s,
      children: p.children ?? null, // a fleet job's {done, total}
    }),

    // --- reads of a Plan ------------------------------------------------------------------
    planView: (plan) => {
      const lap = plan.lap ?? null; // cyclical plans only: one lap's figures
      return {
        status: plan.status,
        message: plan.message,
        energyJ: plan.energy_J ?? null, // the whole mission
        lowerBoundJ: plan.lower_bound_J ?? null,
        gap: plan.gap_to_lower_bound, // (energy - bound) / bound
        durationS: plan.duration_s ?? null, // the whole mission (a fleet's: the makespan)
        laps: plan.laps ?? null, // cyclical plans only
        lapEnergyJ: lap ? lap.energy_J : null,
        lapDurationS: lap ? lap.duration_s : null, // the period
        pattern: plan.pattern ?? null, // circle, eight, loops (cyclical plans)
        slotS: plan.slot_s ?? null, // absent for a tour (each leg has a slot of its own)
        missionType: plan.mission ? plan.mission.type : null,
        legs: Array.isArray(plan.legs) ? plan.legs.length : null, // tours only
        hasOrigin: Boolean(plan.origin),
        windVelocity: plan.wind ? plan.wind.velocity : null, // [east, north], m/s: blowing to
        // [] for a failed or cancelled solve's plan: its figures are null, its formats 422.
        // A fleet's own trajectory is empty: its aircraft's tours fly.
        hasFlight: (Array.isArray(plan.trajectory) && plan.trajectory.length > 0) ||
          (Array.isArray(plan.fleet) && plan.fleet.some((part) => part.plan)),
        buoys: (plan.buoys || []).map((b, k) => ({
          id: b.id,
          requiredBits: b.data_bits, // the whole mission's
          collectedBits: (plan.collected_bits || [])[k] ?? null, // the whole mission's
          lapCollectedBits: lap ? lap.collected_bits[k] ?? null : null,
        })),
        violations: plan.violations || {}, // {name: worst value, worst_scaled, feasible}
        feasible: plan.violations ? plan.violations.feasible : null,
        warnings: plan.warnings || [],
        risk: plan.risk ? Api.riskView(plan.risk) : null, // with wind.uncertainty only
        fleet: Array.isArray(plan.fleet) ? Api.fleetView(plan) : null,
      };
    },
    // A fleet plan's aircraft (schema FleetPart), in the mission's order of uavs (the order of
    // the server's colours), its makespan and the baseline's gain.
    fleetView: (plan) => ({
      objective: plan.objective,
      makespanS: plan.makespan_s,
      baselineEnergyJ: plan.baseline ? plan.baseline.energy_J : null,
      baselineMakespanS: plan.baseline ? plan.baseline.makespan_s : null,
      energyGain: plan.baseline ? plan.baseline.energy_gain : null,
      makespanGain: plan.baseline ? plan.baseline.makespan_gain : null,
      aircraft: plan.fleet.map((part) => ({
        uav: part.uav,
        buoys: part.buoys,
        batteryJ: part.battery_J,
        energyJ: part.energy_J,
        durationS: part.duration_s,
        withinBattery: part.within_battery,
        batteryUsed: part.battery_used ?? null, // energy / battery; absent with nothing to do
        message: part.message ?? null,
        hasPlan: Boolean(part.plan),
      })),
    }),
    // One replan of a job (the server's record): when, the wind it measured, and its plan of
    // the rest of the mission.
    replanView: (r) => ({
      index: r.index,
      receivedAt: r.received_at,
      fromTimeS: r.plan.replan.from_time_s,
      windVelocity: r.plan.replan.wind, // [east, north], m/s
      lapsLeft: r.plan.replan.laps_left,
      deadlineReached: r.plan.replan.deadline_reached,
      plan: Api.planView(r.plan),
      document: r.plan, // the rest of the mission as a plan document, for the map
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
      durationS: r.duration_s, // the same spread of the mission's duration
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
