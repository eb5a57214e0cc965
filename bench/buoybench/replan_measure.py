"""What the `replan` section measures (issue 25): the replan's latency through HTTP. The real
server (`buoyplan serve`, loopback, in-memory store) flies a job of the 8-shape; one client
asks it, one call after another, for the rest of the mission from seeded mid-lap states of the
plan's own track with winds drawn around the planned one, times each round trip, and then has
every answer judged by the one evaluator (`POST /v1/evaluate`) from the state onward."""

import http.client
import json
import math
import random
import signal
import subprocess
import tempfile
import time

from . import verdicts
from .files import log
from .machine import machine_info

SERVER_START_TIMEOUT_S = 20
JOB_TIMEOUT_S = 300
REQUEST_TIMEOUT_S = 60


# ---- the states and winds (pure) ------------------------------------------------------------

def channel_rate(params, uav, buoy):
    """solver/model.h's rate, bit/s: B log2(1 + gamma0 / (H^2 + d^2)), free-space LoS."""
    d2 = (uav[0] - buoy[0]) ** 2 + (uav[1] - buoy[1]) ** 2
    gamma0 = 10.0 ** (params["snr_ref_db"] / 10.0)
    return params["bandwidth_hz"] * math.log2(1.0 + gamma0 / (params["altitude_m"] ** 2 + d2))


def bits_before(plan, point):
    """Each buoy's bits in the lap's slots before POINT: slot n sends tau[n][k] seconds at the
    rate of point n (the evaluator's sum, solver/evaluate.cpp)."""
    points, params = plan["trajectory"], plan["params"]
    return [sum(plan["schedule"][n][k] * channel_rate(
                params, (points[n]["x"], points[n]["y"]), buoy["position"])
                for n in range(point))
            for k, buoy in enumerate(plan["buoys"])]


def lap_state(plan, lap, point):
    """The aircraft at point POINT of lap LAP of the plan's own track: its position, its
    ground velocity (the planned airspeed + the planned wind), its time since the mission
    began and what it has collected by then: the entry leg's, LAP - 1 whole laps' and the
    lap's slots before the point."""
    p = plan["trajectory"][point]
    wind = plan["wind"]["velocity"]
    entry = plan.get("entry") or {}
    entry_bits = entry.get("collected_bits") or [0.0] * len(plan["buoys"])
    lap_figures = plan["lap"]
    before = bits_before(plan, point)
    return {"position": [p["x"], p["y"]],
            "velocity": [p["vx"] + wind[0], p["vy"] + wind[1]],
            "time_s": entry.get("duration_s", 0.0) + (lap - 1) * lap_figures["duration_s"]
            + p["t"],
            "lap": lap,
            "collected_bits": [entry_bits[k] + (lap - 1) * lap_figures["collected_bits"][k]
                               + before[k] for k in range(len(plan["buoys"]))]}


def draw_calls(plan, calls, seed, wind_std_mps):
    """CALLS replan bodies, seeded: a lap drawn uniformly in 2 .. M - 1, a slot's first point
    of it uniformly, the wind the planned one + N(0, wind_std_mps) per axis; deadline default."""
    rng = random.Random(seed)
    wind = plan["wind"]["velocity"]
    bodies = []
    for _ in range(calls):
        lap = rng.randint(2, plan["laps"] - 1)
        point = rng.randrange(len(plan["schedule"]))
        measured = [wind[0] + rng.gauss(0.0, wind_std_mps), wind[1] + rng.gauss(0.0, wind_std_mps)]
        bodies.append({"state": lap_state(plan, lap, point), "wind": {"velocity": measured},
                       "_point": point})
    return bodies


# ---- judging an answer (pure) ---------------------------------------------------------------

def rest_scenario(answer):
    """The scenario the answer is the plan of, from its echo: the buoys with what they still
    owe, the measured wind, the mission with its start at the aircraft, the parameters."""
    return {key: answer[key] for key in ("buoys", "wind", "mission", "params")}


def judge(answer, evaluation, collected_before, data_bits):
    """The answer against the evaluator's verdict on it: energies within the relative
    tolerance, the same feasibility, and (a flown answer) the data in."""
    flown = answer.get("status") in ("optimal", "feasible")
    energy_agrees = verdicts.replan_energy_agrees(evaluation.get("energy_J"),
                                                  answer.get("energy_J"))
    feasibility_agrees = (evaluation.get("feasible") ==
                          (answer.get("violations") or {}).get("feasible"))
    data_in = (verdicts.replan_data_in(collected_before, answer.get("collected_bits"), data_bits)
               if flown else None)
    return dict(energy_agrees=energy_agrees, feasibility_agrees=feasibility_agrees,
                data_in=data_in,
                passed=energy_agrees and feasibility_agrees and data_in is not False)


# ---- the server and its client ----------------------------------------------------------

class Client:
    """One keep-alive connection to the server (http.client)."""

    def __init__(self, port):
        self.port = port
        self.connection = None

    def request(self, method, path, body=None):
        """(status, parsed JSON body or None); one new connection if the old one was closed."""
        for attempt in (0, 1):
            if self.connection is None:
                self.connection = http.client.HTTPConnection("127.0.0.1", self.port,
                                                             timeout=REQUEST_TIMEOUT_S)
            try:
                self.connection.request(method, path,
                                        body=None if body is None else json.dumps(body),
                                        headers={"Content-Type": "application/json"})
                response = self.connection.getresponse()
                data = response.read()
                break
            except (http.client.HTTPException, ConnectionError):
                self.connection.close()
                self.connection = None
                if attempt:
                    raise
        try:
            return response.status, json.loads(data) if data else None
        except ValueError:
            return response.status, None

    def close(self):
        if self.connection is not None:
            self.connection.close()


class Server:
    """`buoyplan serve` on 127.0.0.1, a free port (--port 0, read back from its JSON log),
    the in-memory store, one solver process, the default --max-replans."""

    ARGS = ["--host", "127.0.0.1", "--port", "0", "--log-format", "json", "--store", "memory",
            "--workers", "1"]

    def __init__(self, exe):
        self.log = tempfile.NamedTemporaryFile("w+", prefix="buoyplan-bench-serve-",
                                               suffix=".log")
        self.proc = subprocess.Popen([str(exe), "serve"] + self.ARGS,
                                     stdout=subprocess.DEVNULL, stderr=self.log)
        self.port = self._wait_listening()

    def _wait_listening(self):
        deadline = time.monotonic() + SERVER_START_TIMEOUT_S
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                break
            self.log.seek(0)
            for line in self.log.read().splitlines():
                try:
                    event = json.loads(line)
                except ValueError:
                    continue
                if event.get("event") == "listening":
                    return event["port"]
            time.sleep(0.05)
        self.stop()
        raise RuntimeError("buoyplan serve did not start")

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.log.close()


def _job_plan(client, scenario):
    """Submits the scenario and waits for its plan; (job id, plan) or (id, None)."""
    status, job = client.request("POST", "/v1/jobs", scenario)
    if status not in (200, 201, 202):
        return None, None
    deadline = time.monotonic() + JOB_TIMEOUT_S
    while time.monotonic() < deadline:
        status, job = client.request("GET", "/v1/jobs/%s?wait=20" % job["id"])
        if status != 200 or job["state"] in ("failed", "cancelled"):
            return job and job.get("id"), None
        if job["state"] == "succeeded":
            status, plan = client.request("GET", "/v1/jobs/%s/result" % job["id"])
            return job["id"], plan if status == 200 else None
    return job["id"], None


def _timed_replans(client, job_id, bodies):
    """Each call after the one before, its round trip timed on the client."""
    answers = []
    for body in bodies:
        request = {k: v for k, v in body.items() if not k.startswith("_")}
        start = time.perf_counter()
        status, answer = client.request("POST", "/v1/jobs/%s/replan" % job_id, request)
        answers.append((status, answer, (time.perf_counter() - start) * 1e3))
    return answers


def _row(i, body, http_status, answer, latency_ms):
    state, wind = body["state"], body["wind"]["velocity"]
    replan = (answer or {}).get("replan") or {}
    return dict(call=i, lap=state["lap"], point=body["_point"], time_s=state["time_s"],
                wind_east=wind[0], wind_north=wind[1], http_status=http_status,
                latency_ms=latency_ms, server_elapsed_ms=replan.get("elapsed_ms"),
                status=(answer or {}).get("status"),
                deadline_reached=replan.get("deadline_reached"),
                laps_left=replan.get("laps_left"), time_scale=replan.get("time_scale"),
                energy_J=(answer or {}).get("energy_J"))


def _evaluate(client, row, body, answer, data_bits):
    """The evaluator's verdict on one answer, into ROW."""
    row.update(evaluate_status=None, evaluated_energy_J=None,
               energy_agrees=False, feasibility_agrees=False, data_in=None, passed=False)
    if row["http_status"] != 200 or not answer:
        return
    status, evaluation = client.request("POST", "/v1/evaluate",
                                        {"scenario": rest_scenario(answer), "plan": answer})
    row["evaluate_status"] = status
    if status != 200:
        return
    row["evaluated_energy_J"] = evaluation.get("energy_J")
    row.update(judge(answer, evaluation, body["state"]["collected_bits"], data_bits))


def measure_replans(exe, scenario, calls, seed, wind_std_mps):
    """The section's raw results: the job, the load around the calls, one row per call."""
    load_start = machine_info()["loadavg_1_5_15"]
    server = Server(exe)
    client = Client(server.port)
    try:
        job_id, plan = _job_plan(client, scenario)
        if plan is None or plan.get("status") not in ("optimal", "feasible"):
            return dict(error="the job of the scenario gave no plan to re-plan",
                        job_status=(plan or {}).get("status"))
        bodies = draw_calls(plan, calls, seed, wind_std_mps)
        log("replan: %d calls against job %s" % (calls, job_id))
        answers = _timed_replans(client, job_id, bodies)
        load_end = machine_info()["loadavg_1_5_15"]
        data_bits = [b["data_bits"] for b in plan["buoys"]]
        rows = []
        for i, (body, (http_status, answer, latency_ms)) in enumerate(zip(bodies, answers)):
            row = _row(i, body, http_status, answer, latency_ms)
            _evaluate(client, row, body, answer, data_bits)
            rows.append(row)
    finally:
        client.close()
        server.stop()
    return dict(calls=calls, seed=seed, wind_std_mps=wind_std_mps, server_args=Server.ARGS,
                planned_wind=plan["wind"]["velocity"], laps=plan["laps"],
                job=dict(status=plan["status"], energy_J=plan["energy_J"],
                         slots_per_lap=len(plan["schedule"])),
                loadavg_start=load_start, loadavg_end=load_end, rows=rows)
