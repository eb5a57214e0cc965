"""Every route against every role (issue 22 item 4): no key, a read key, a submit key and an
admin key, from one table of the status each gets. The table is checked against
openapi.yaml first: every operation of the spec has its row, and the roles that the row lets
through (any status but 401 and 403) are the roles the operation's `security` lists (an
operation with `security: []` is open, to no key too). So a role allowed one route too many
fails here twice: against the table, and the table against the spec. Every GET row is sent
as HEAD too (RFC 9110: the same status, no body). The real server with --api-keys, on
127.0.0.1; the submit key acts on jobs of its own (ownership: test_api_keys.py)."""

import os
import tempfile

import yaml

from harness import SPEC, Checks, Client, Server, example, wait_terminal
from test_api_keys import api_as, hash_key_lines
from test_api_keys import auth as key_auth

ROLES = ("none", "read", "submit", "admin")
KEY_OF_ROLE = {"read": "reader", "submit": "alice", "admin": "root"}
OPEN = {role: 200 for role in ROLES}
READ = {"none": 401, "read": 200, "submit": 200, "admin": 200}

# (method, the spec's path, what the request sends, status by role). `job` is a finished job
# of the submit key's, made anew for each request that changes it (cancel, delete).
TABLE = [
    ("POST", "/v1/jobs", "scenario", {"none": 401, "read": 403, "submit": 202, "admin": 202}),
    ("GET", "/v1/jobs", None, READ),
    ("GET", "/v1/jobs/{id}", None, READ),
    ("DELETE", "/v1/jobs/{id}", None, {"none": 401, "read": 403, "submit": 204, "admin": 204}),
    ("GET", "/v1/jobs/{id}/result", None, READ),
    ("GET", "/v1/jobs/{id}/result.geojson", None, READ),
    ("GET", "/v1/jobs/{id}/result.csv", None, READ),
    ("GET", "/v1/jobs/{id}/result.svg", None, READ),
    ("GET", "/v1/jobs/{id}/result.qgc-plan", None, READ),
    ("GET", "/v1/jobs/{id}/result.mavlink-wpl", None, READ),
    ("GET", "/v1/jobs/{id}/result.kml", None, READ),
    ("GET", "/v1/jobs/{id}/events", None, READ),
    ("GET", "/v1/jobs/{id}/scenario", None, READ),
    ("GET", "/v1/jobs/{id}/replans", None, READ),
    # The job has ended: job-finished, once the role is let through.
    ("POST", "/v1/jobs/{id}/cancel", None, {"none": 401, "read": 403, "submit": 409, "admin": 409}),
] + [
    # The fixture's jobs are transits: a replan let through is 422 at /mission/type.
    ("POST", "/v1/jobs/{id}/replan" + suffix, "replan",
     {"none": 401, "read": 403, "submit": 422, "admin": 422})
    for suffix in ("", ".geojson", ".csv", ".svg", ".qgc-plan", ".mavlink-wpl", ".kml")
] + [
    ("POST", "/v1/evaluate", "evaluation", {"none": 401, "read": 403, "submit": 200, "admin": 200}),
    ("GET", "/healthz", None, OPEN),
    ("GET", "/readyz", None, OPEN),
    ("GET", "/metrics", None, OPEN),
    ("GET", "/openapi.yaml", None, OPEN),
]
# Served, not in the spec (the dispatcher page and the reference): open to every role.
NOT_IN_SPEC = [("GET", "/", None, OPEN), ("GET", "/docs", None, OPEN),
               ("GET", "/ui/app.js", None, OPEN)]
CHANGES_THE_JOB = {"DELETE", "POST"}
REPLAN_BODY = {"state": {"position": [0, 0], "velocity": [20, 0], "time_s": 10, "lap": 1,
                         "collected_bits": [0]},
               "wind": {"velocity": [0, 0]}}


def spec_roles(spec, operation):
    """The roles an operation's security lets through with --api-keys on."""
    security = operation.get("security", spec.get("security"))
    if security == []:
        return set(ROLES)
    allowed = set()
    for requirement in security:
        if "bearerAuth" in requirement:
            allowed |= set(requirement["bearerAuth"] or ("read", "submit", "admin"))
    return allowed


def check_table_against_spec(checks):
    with open(SPEC) as f:
        spec = yaml.safe_load(f)
    in_spec = {}
    for path, item in spec["paths"].items():
        for method, operation in item.items():
            if method in ("get", "post", "put", "delete", "patch"):
                in_spec[(method.upper(), path)] = spec_roles(spec, operation)
    rows = {(method, path): statuses for method, path, _, statuses in TABLE}
    checks.check(set(rows) == set(in_spec), "the table has a row for every operation of the spec,"
                 " and no other", {"missing": sorted(set(in_spec) - set(rows)),
                                   "not in the spec": sorted(set(rows) - set(in_spec))})
    for route, statuses in sorted(rows.items()):
        let_through = {r for r, status in statuses.items() if status not in (401, 403)}
        checks.check(route not in in_spec or let_through == in_spec[route],
                     "%s %s: the table lets through %s, the spec's security %s"
                     % (route + (sorted(let_through), sorted(in_spec.get(route, ())))))


class Fixture:
    """Jobs of the submit key, finished: the cache answers a repeated scenario at once."""

    def __init__(self, client):
        self.client = client
        self.scenario = example("chain_calm_600M")  # with an origin: every format renders
        self.job = self.new_job()
        self.plan = client.get("/v1/jobs/%s/result" % self.job, headers=auth("submit")).json()

    def new_job(self):
        r = self.client.post("/v1/jobs", self.scenario, headers=auth("submit"))
        job = r.json()["id"]
        wait_terminal(api_as(self.client, KEY_OF_ROLE["submit"]), job)
        return job

    def request(self, method, path, sends):
        job = self.new_job() if method in CHANGES_THE_JOB and "{id}" in path else self.job
        body = {"scenario": self.scenario, "plan": self.plan} if sends == "evaluation" else (
            self.scenario if sends == "scenario" else (
                REPLAN_BODY if sends == "replan" else None))
        return path.replace("{id}", job), body


def auth(role):
    return {} if role == "none" else key_auth(KEY_OF_ROLE[role])


def main():
    checks = Checks("roles")
    check_table_against_spec(checks)
    keys_file = tempfile.mktemp(prefix="buoyplan-keys-")
    with open(keys_file, "w") as f:
        f.write("\n".join(hash_key_lines(checks)) + "\n")
    server = Server("--workers", "1", "--api-keys", keys_file)
    try:
        client = Client(server.port, checks, through_prism=False)
        fixture = Fixture(client)
        for method, path, sends, statuses in TABLE + NOT_IN_SPEC:
            for role in ROLES:
                target, body = fixture.request(method, path, sends)
                r = client.request(method, target, json_body=body, headers=auth(role))
                checks.check(r.status == statuses[role], "%s %s as %s -> %d"
                             % (method, path, role, statuses[role]), r)
                if method == "GET":
                    h = client.request("HEAD", target, headers=auth(role))
                    checks.check(h.status == statuses[role] and h.body == b"",
                                 "HEAD %s as %s -> %d" % (path, role, statuses[role]), h)
    finally:
        server.stop()
        os.unlink(keys_file)
    checks.exit()


if __name__ == "__main__":
    main()
