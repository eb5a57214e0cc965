// A fleet dashboard's whole flow against buoyplan, typed from openapi.yaml alone
// (openapi-typescript 7 + openapi-fetch), compiled strict with no cast and no non-null
// assertion (check_types.sh enforces both): submit, events, long-poll, result, trajectory,
// schedule, laps, legs, GeoJSON, list, cancel. It is compiled, not run: the integration tests
// drive the same operations over HTTP.
import createClient from "openapi-fetch";
import type { components, paths } from "./generated/api";

type Schemas = components["schemas"];
type Scenario = Schemas["Scenario"];
type Job = Schemas["Job"];
type Plan = Schemas["Plan"];
type JobEvent = Schemas["JobEvent"];
type EventName = JobEvent["event"];
type EventData<E extends EventName> = Extract<JobEvent, { event: E }>["data"];

const api = createClient<paths>({ baseUrl: "http://127.0.0.1:8080" });

// POST /v1/jobs: the job, and how long to wait before polling it (Retry-After).
export async function submit(scenario: Scenario): Promise<{ job: Job; pollAfterS: number }> {
  const { data, error, response } = await api.POST("/v1/jobs", { body: scenario });
  if (data === undefined) throw new Error(`${error.code}: ${error.detail}`);
  return { job: data, pollAfterS: Number(response.headers.get("Retry-After") ?? "1") };
}

// GET /v1/jobs/{id}/events: each payload decoded with the type its event name gives it.
export function follow(
  id: string,
  on: { [E in EventName]?: (data: EventData<E>) => void },
): EventSource {
  const source = new EventSource(`http://127.0.0.1:8080/v1/jobs/${id}/events`);
  const listen = <E extends EventName>(name: E, handler?: (data: EventData<E>) => void) => {
    if (handler === undefined) return;
    source.addEventListener(name, (event: MessageEvent<string>) => {
      const data: EventData<E> = JSON.parse(event.data);
      handler(data);
      if (name === "done") source.close();
    });
  };
  listen("state", on.state);
  listen("progress", on.progress);
  listen("done", on.done);
  listen("heartbeat", on.heartbeat);
  return source;
}

export function progressLine(id: string): EventSource {
  return follow(id, {
    state: (job) => console.log(`${job.id} ${job.state}`),
    progress: (p) =>
      console.log(`${p.phase} #${p.iteration} ${p.elapsed_s.toFixed(1)} s` +
                  (p.best_energy_J === null ? "" : `, best ${p.best_energy_J.toFixed(0)} J`)),
    done: (job) => console.log(`${job.id} ${job.state}, ${job.energy_J ?? "no"} J`),
  });
}

// GET /v1/jobs/{id}?wait=30 until the job ends.
export async function waitDone(id: string): Promise<Job> {
  for (;;) {
    const { data, error } = await api.GET("/v1/jobs/{id}", {
      params: { path: { id }, query: { wait: 30 } },
    });
    if (data === undefined) throw new Error(error.detail);
    if (data.state !== "queued" && data.state !== "running") return data;
  }
}

// GET /v1/jobs/{id}/result: a Plan, with no media-type argument.
export async function result(id: string): Promise<Plan> {
  const { data, error } = await api.GET("/v1/jobs/{id}/result", { params: { path: { id } } });
  if (data === undefined) throw new Error(error.detail);
  return data;
}

// The figures a dashboard shows; a found plan's are numbers, an unfound one's may be absent.
export function headline(plan: Plan): string {
  if (plan.status === "optimal" || plan.status === "feasible")
    return `${(plan.energy_J / 1000).toFixed(1)} kJ in ${plan.duration_s.toFixed(0)} s, ` +
           `${((plan.gap_to_lower_bound ?? 0) * 100).toFixed(1)} % above the bound`;
  return `${plan.status}: ${plan.message}` +
         (plan.energy_J === null ? "" : ` (best ${plan.energy_J.toFixed(0)} J)`);
}

// The trajectory as a polyline and its airspeeds, m/s (ground velocity minus wind).
export function track(plan: Plan): { points: [number, number][]; airspeeds: number[] } {
  const [wx, wy] = plan.wind.velocity;
  const points: [number, number][] = plan.trajectory.map((p) => [p.x, p.y]);
  const airspeeds = plan.trajectory.map((p) => Math.hypot(p.vx - wx, p.vy - wy));
  return { points, airspeeds };
}

// Seconds given to each buoy over the trajectory (its schedule rows, one column per buoy).
export function secondsPerBuoy(plan: Plan): Map<string, number> {
  const seconds = new Map<string, number>();
  for (const row of plan.schedule)
    row.forEach((tau, k) => {
      const buoy = plan.buoys[k];
      if (buoy !== undefined) seconds.set(buoy.id, (seconds.get(buoy.id) ?? 0) + tau);
    });
  return seconds;
}

// A cyclical plan: the mission's totals beside one lap's. A plan with nothing to fly (no
// trajectory: a failed solve's) has no lap figures: they are null.
export function laps(plan: Plan): string | undefined {
  if (plan.laps === undefined || plan.lap === undefined) return undefined;
  const lap = plan.lap;
  const shape = plan.pattern === "eight" && plan.orientation_deg !== undefined
      ? `eight at ${plan.orientation_deg.toFixed(0)}°` : plan.pattern ?? "lap";
  if (lap.duration_s === null || lap.energy_J === null) return `${plan.laps} × ${shape}: no lap`;
  return `${plan.laps} × ${shape}: ${lap.duration_s.toFixed(1)} s and ` +
         `${lap.energy_J.toFixed(0)} J per lap, ${lap.collected_bits.join("/")} bits per lap`;
}

// A tour: where every leg lies in the one flight, and its own figures.
export function legs(plan: Plan): string[] {
  return (plan.legs ?? []).map((leg, i) => {
    const last = plan.trajectory[leg.last_point];
    const end = last === undefined ? "" : ` to (${last.x.toFixed(0)}, ${last.y.toFixed(0)})`;
    return `${i} ${leg.kind} ×${leg.laps}: ${leg.total_energy_J.toFixed(0)} J, ` +
           `${leg.last_point - leg.first_point} slots of ${leg.slot_s} s${end}`;
  });
}

// GET /v1/jobs/{id}/result.geojson: each leg's own energy.
export async function mapLegs(id: string): Promise<string[]> {
  const { data, error } = await api.GET("/v1/jobs/{id}/result.geojson", {
    params: { path: { id } },
  });
  if (data === undefined) throw new Error(error.detail);
  const out: string[] = [];
  for (const f of data.features)
    if (f.geometry.type === "LineString" && "leg" in f.properties)
      out.push(`${f.properties.kind}: ${f.properties.energy_J ?? "?"} J, ` +
               `${f.geometry.coordinates.length} points`);
  return out;
}

// GET /v1/jobs, page by page.
export async function listAll(state?: Job["state"]): Promise<Job[]> {
  const jobs: Job[] = [];
  let cursor: string | undefined;
  do {
    const query: { limit: number; state?: Job["state"]; cursor?: string } = { limit: 100 };
    if (state !== undefined) query.state = state;
    if (cursor !== undefined) query.cursor = cursor;
    const { data, error } = await api.GET("/v1/jobs", { params: { query } });
    if (data === undefined) throw new Error(error.detail);
    jobs.push(...data.jobs);
    cursor = data.next_cursor ?? undefined;
  } while (cursor !== undefined);
  return jobs;
}

// POST /v1/jobs/{id}/cancel: the job, cancelled or being stopped.
export async function cancel(id: string): Promise<Job> {
  const { data, error } = await api.POST("/v1/jobs/{id}/cancel", { params: { path: { id } } });
  if (data === undefined) throw new Error(error.detail);
  return data;
}
