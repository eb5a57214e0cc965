openapi: 3.1.0
info:
  title: buoyplan planning service
  version: 0.1.0
  summary: Energy-optimal UAV flight plans for collecting data from marine buoys in wind.
  description: |
    Submit a scenario (buoys, wind, mission, parameters) as an asynchronous job, follow it
    (poll, long-poll with `?wait=`, or Server-Sent Events), and fetch the plan as JSON,
    GeoJSON, CSV, SVG, or as a mission to fly: a QGroundControl `.plan`, a MAVLink
    `QGC WPL 110` waypoint file, or KML for Google Earth. `POST /v1/evaluate` judges any trajectory and schedule against a
    scenario with the same evaluator the solver uses.

    Units are SI (metres, seconds, m/s, joules, bits); positions are `[x, y]` metres in a
    local east-north frame, or `{"lat", "lon"}` (WGS84 degrees) when the scenario gives an
    `origin`.

    Every error is an RFC 9457 `application/problem+json` document whose `type` is one of a
    fixed list (see `Problem`); validation errors list every bad field as a JSON pointer.
    Limits (body size, buoys, slots, laps, time limit, queue depth, event streams) are the
    server's configuration: see `buoyplan serve --help`.
  license:
    name: Proprietary
    identifier: LicenseRef-buoyplan
  contact:
    name: buoyplan maintainers
servers:
  - url: http://127.0.0.1:8080
    description: "`make run` on this machine"
# Open unless the server runs with --api-keys: then every /v1 operation needs a key.
security:
  - {}
  - bearerAuth: []
tags:
  - name: jobs
    description: Asynchronous planning jobs.
  - name: evaluation
    description: The evaluator, synchronously.
  - name: operations
    description: Health, readiness, metrics and this document.

paths:
  /v1/jobs:
    post:
      tags: [jobs]
      operationId: submitJob
      summary: Submit a scenario for planning
      description: |
        Validates the scenario fully (every bad field is reported) and against this server's
        limits, then queues it. The answer is `202` with `Location: /v1/jobs/{id}` and the
        job. An identical scenario may be answered from a bounded result cache: the new job
        is then born `succeeded` with `cached: true`. With an `Idempotency-Key`, a retry of
        the same body returns the same job (`Idempotent-Replayed: true`); the same key with a
        different body is refused with `422`.
      parameters:
        - $ref: '#/components/parameters/IdempotencyKey'
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/Scenario'
            examples:
              transit:
                summary: One buoy, calm air, 1.2 km flight
                value:
                  buoys:
                    - id: b1
                      position: [0, 0]
                      data_bits: 200000000
                  mission:
                    type: transit
                    start: [-600, 0]
                    end: [600, 0]
      responses:
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '202':
          description: Accepted; the job is queued (or already succeeded from the cache).
          headers:
            Location:
              description: The job, `/v1/jobs/{id}`.
              required: true
              schema:
                type: string
            Idempotent-Replayed:
              description: '`true` when this answers a retry of an Idempotency-Key.'
              schema:
                type: string
                enum: ['true']
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Job'
        '400':
          $ref: '#/components/responses/BadRequest'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '422':
          $ref: '#/components/responses/Unprocessable'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/Unavailable'
    get:
      tags: [jobs]
      operationId: listJobs
      summary: List jobs, newest first
      parameters:
        - name: limit
          in: query
          description: Jobs per page.
          schema:
            type: integer
            minimum: 1
            maximum: 100
            default: 20
        - name: cursor
          in: query
          description: The `next_cursor` of the previous page.
          schema:
            type: string
        - name: state
          in: query
          description: Only jobs in this state.
          schema:
            $ref: '#/components/schemas/JobState'
      responses:
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '200':
          description: One page of jobs.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobList'
        '400':
          $ref: '#/components/responses/BadRequest'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/Unavailable'

  /v1/jobs/{id}:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [jobs]
      operationId: getJob
      summary: A job's state and progress
      description: |
        With `?wait=S`, long-polls: answers as soon as the job reaches a terminal state, or
        after S seconds (at most the server's `--max-wait`), whichever comes first. When the
        server already holds its maximum of long-polls, it answers at once.
      parameters:
        - name: wait
          in: query
          description: Seconds to wait for a terminal state.
          schema:
            type: number
            minimum: 0
      responses:
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '200':
          description: The job.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Job'
        '400':
          $ref: '#/components/responses/BadRequest'
        '404':
          $ref: '#/components/responses/NotFound'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/Unavailable'
    delete:
      tags: [jobs]
      operationId: deleteJob
      summary: Forget a finished job
      responses:
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '204':
          description: Forgotten.
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          $ref: '#/components/responses/Conflict'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/Unavailable'

  /v1/jobs/{id}/result:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [jobs]
      operationId: getJobResult
      summary: The plan, as JSON, GeoJSON, CSV, SVG, a QGC .plan, a WPL mission or KML
      description: |
        The plan document of a finished job (a failed or cancelled job has one when the
        solver got as far: its `status` says why). The format is chosen by `?format=`, else
        by `Accept` (`application/json`, `application/geo+json`, `text/csv`,
        `image/svg+xml`, `application/vnd.qgroundcontrol.plan+json`, `text/plain`,
        `application/vnd.google-earth.kml+xml`); JSON by default. `409` while the job is
        unfinished. GeoJSON, `qgc-plan`, `mavlink-wpl` and `kml` need geographic input:
        without an `origin` in the scenario the answer is `422` naming `/origin`; CSV gains
        `lat` and `lon` columns with one.

        `qgc-plan` and `mavlink-wpl` are waypoint missions for a fixed wing: waypoints at
        the plan's altitude chosen so that the straight segments between them stay within
        `tolerance_m` of the planned track, an airspeed command (MAV_CMD_DO_CHANGE_SPEED)
        wherever the planned airspeed departs from the commanded one by more than
        `speed_step_mps`, laps as one lap and MAV_CMD_DO_JUMP repeated laps - 1 times. The
        `X-Waypoint-*` headers report the tolerance, the largest deviation measured and the
        number of waypoints (docs/service.md, "Formats").
      parameters:
        - name: format
          in: query
          schema:
            type: string
            enum: [json, geojson, csv, svg, qgc-plan, mavlink-wpl, kml]
        - name: tolerance_m
          in: query
          description: Waypoint formats; the largest distance of the planned track from the
            waypoints' segments, metres (default 5).
          schema:
            type: number
            exclusiveMinimum: 0
            maximum: 10000
        - name: speed_step_mps
          in: query
          description: Waypoint formats; the largest gap between the commanded and the
            planned airspeed, m/s (default 1).
          schema:
            type: number
            exclusiveMinimum: 0
            maximum: 100
      responses:
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '200':
          description: The plan.
          headers:
            Vary:
              schema:
                type: string
            X-Waypoint-Tolerance-M:
              description: Waypoint formats; the tolerance asked for, metres.
              schema:
                type: number
            X-Waypoint-Max-Deviation-M:
              description: Waypoint formats; the largest distance measured between the
                planned track and the waypoints' segments, metres.
              schema:
                type: number
            X-Waypoint-Count:
              description: Waypoint formats; the NAV_WAYPOINT items in the mission.
              schema:
                type: integer
            X-Waypoint-Min-Spacing-M:
              description: Waypoint formats; the shortest segment but a leg's last, metres
                (never below the chord that a turn at a_max needs within the tolerance).
              schema:
                type: number
            X-Waypoint-Max-Speed-Departure-Mps:
              description: Waypoint formats; the largest gap measured between a planned and
                the commanded airspeed, m/s. Above the speed step only on speed ramps.
              schema:
                type: number
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Plan'
            application/geo+json:
              schema:
                $ref: '#/components/schemas/GeoJsonFeatureCollection'
            text/csv:
              schema:
                type: string
                description: A header row, then one row per slot n = 0..N.
            image/svg+xml:
              schema:
                type: string
                description: The trajectory coloured by airspeed, buoys, wind, schedule.
            application/vnd.qgroundcontrol.plan+json:
              schema:
                type: object
                description: A QGroundControl plan file (fileType Plan, version 1); its
                  top-level `buoyplan` object holds the comments.
                required: [fileType, version, groundStation, mission]
                properties:
                  fileType:
                    const: Plan
                  version:
                    const: 1
                  groundStation:
                    type: string
                  mission:
                    type: object
                  geoFence:
                    type: object
                  rallyPoints:
                    type: object
                  buoyplan:
                    type: object
                    description: The comments; no autopilot reads them.
            text/plain:
              schema:
                type: string
                description: A `QGC WPL 110` mission, tab-separated, home row first.
            application/vnd.google-earth.kml+xml:
              schema:
                type: string
                description: A KML 2.2 document; the path, the buoys, the plan's warnings.
        '400':
          $ref: '#/components/responses/BadRequest'
        '404':
          $ref: '#/components/responses/NotFound'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '409':
          $ref: '#/components/responses/Conflict'
        '422':
          $ref: '#/components/responses/Unprocessable'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/Unavailable'

  /v1/jobs/{id}/events:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [jobs]
      operationId: streamJobEvents
      summary: Server-Sent Events of a job
      description: |
        `text/event-stream`. Events: `state` (data: the Job; on connect and on every change
        of state), `progress` (data: Progress; while running), `done` (data: the final Job;
        the stream then ends) and `heartbeat` (data: `{}`; on a quiet stream). Each event has
        an `id` (the job's version); `Last-Event-ID` resumes after that event, on any replica
        of a shared store without a gap or a repeat. A stream also ends after the server's
        `--sse-max-duration`, or when the server stops; an EventSource then reconnects by
        itself (`retry:` is sent). Open streams are capped: beyond the cap, `503`.
      responses:
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '200':
          description: The event stream.
          content:
            text/event-stream:
              schema:
                type: string
        '404':
          $ref: '#/components/responses/NotFound'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/Unavailable'

  /v1/jobs/{id}/cancel:
    parameters:
      - $ref: '#/components/parameters/JobId'
    post:
      tags: [jobs]
      operationId: cancelJob
      summary: Cancel a job
      description: |
        A queued job ends `cancelled` at once (`200`). A running job's solver is signalled
        and stops within about a second, keeping its best plan so far (`202`; the job then
        ends `cancelled`). Cancelling a cancelled job is harmless (`200`); cancelling a job
        that succeeded or failed is `409`. No body is needed.
      responses:
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '200':
          description: The job, cancelled.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Job'
        '202':
          description: The job, still running; it is being stopped.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Job'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          $ref: '#/components/responses/Conflict'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/Unavailable'

  /v1/evaluate:
    post:
      tags: [evaluation]
      operationId: evaluatePlan
      summary: Evaluate a trajectory and schedule against a scenario
      description: |
        Synchronous. The body holds a scenario and a plan (at least `slot_s`, `trajectory`
        and `schedule`; a whole plan document from `GET /result`, edited by hand, will do:
        its other members are ignored). The answer is the evaluator's verdict: the exact
        energy, the bits collected per buoy, every constraint's worst violation.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/EvaluateRequest'
      responses:
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '200':
          description: The evaluation.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Evaluation'
        '400':
          $ref: '#/components/responses/BadRequest'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '422':
          $ref: '#/components/responses/Unprocessable'
        '500':
          $ref: '#/components/responses/Internal'

  /healthz:
    get:
      tags: [operations]
      operationId: getHealth
      summary: Liveness
      security: []
      responses:
        '200':
          description: The process serves HTTP.
          content:
            application/json:
              schema:
                type: object
                required: [status]
                properties:
                  status:
                    type: string
                    const: ok
        '500':
          $ref: '#/components/responses/Internal'

  /readyz:
    get:
      security: []
      tags: [operations]
      operationId: getReadiness
      summary: Readiness
      description: Ready when workers are available, the queue has room and the server is not shutting down.
      responses:
        '200':
          description: Ready.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Readiness'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          description: Not ready; `reasons` says why.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Readiness'

  /metrics:
    get:
      security: []
      tags: [operations]
      operationId: getMetrics
      summary: Prometheus metrics
      description: |
        Text format 0.0.4: `buoyplan_jobs{state}`, `buoyplan_queue_depth`,
        `buoyplan_workers_busy`, `buoyplan_solve_duration_seconds` (histogram),
        `buoyplan_http_requests_total{route,code}` and more.
      responses:
        '200':
          description: The metrics.
          content:
            text/plain:
              schema:
                type: string
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/Unavailable'

  /openapi.yaml:
    get:
      security: []
      tags: [operations]
      operationId: getOpenApi
      summary: This document, as the server was built with it
      responses:
        '200':
          description: OpenAPI 3.1 YAML.
          content:
            application/yaml:
              schema:
                type: string
        '500':
          $ref: '#/components/responses/Internal'

components:
  securitySchemes:
    bearerAuth:
      type: http
      scheme: bearer
      description: |
        With `buoyplan serve --api-keys FILE`, every `/v1` request sends `Authorization:
        Bearer KEY`. A key's role is `submit` (create jobs; read, cancel and delete its own),
        `read` (read any job) or `admin` (everything). Another client's job is `404`.
        `/healthz`, `/readyz`, `/metrics` and `/openapi.yaml` stay open.
  parameters:
    JobId:
      name: id
      in: path
      required: true
      description: The job's id, as `POST /v1/jobs` returned it.
      schema:
        type: string
        minLength: 1
    IdempotencyKey:
      name: Idempotency-Key
      in: header
      required: false
      description: |
        1 to 255 visible ASCII characters (optionally in double quotes). A retry with the
        same key and body returns the job the first request created.
      schema:
        type: string
        minLength: 1
        maxLength: 257

  headers:
    RetryAfter:
      description: Seconds after which a retry may succeed.
      required: true
      schema:
        type: integer
        minimum: 1

  responses:
    Unauthorized:
      description: '`unauthorized`: no API key, or one the server does not know.'
      headers:
        WWW-Authenticate:
          description: '`Bearer realm="buoyplan"` (with `error="invalid_token"` for a bad key).'
          schema:
            type: string
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    Forbidden:
      description: "`forbidden`: the key's role does not allow this operation."
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    BadRequest:
      description: |
        `malformed-json`: the body is not JSON; `invalid-parameter`: a query parameter or
        header (`errors[].parameter` names it) is bad.
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    NotFound:
      description: '`not-found`: no such job (or it expired).'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    NotAcceptable:
      description: '`not-acceptable`: no format of the result matches `Accept`.'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    Conflict:
      description: |
        `job-not-finished` (result of a queued or running job), `no-result` (the job ended
        without a plan), `job-finished` (cancel of a job that ended), `job-active` (delete
        of a queued or running job).
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    LengthRequired:
      description: '`length-required`: a body needs `Content-Length`; `Transfer-Encoding` is refused.'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    PayloadTooLarge:
      description: '`payload-too-large`: the body exceeds the server''s `--max-body-bytes`.'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    UnsupportedMediaType:
      description: '`unsupported-media-type`: the body is not `application/json`, or it is compressed.'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    Unprocessable:
      description: |
        `validation-failed`: `errors` lists every bad field, each with its JSON pointer
        (`/buoys/2/position`) and a message; `idempotency-key-reused`;
        `format-needs-input` (a map or mission format without `/origin`).
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    Unavailable:
      description: >-
        `queue-full`, `shutting-down`, `too-many-streams` or `store-unavailable` (the shared
        job store cannot be reached); retry after `Retry-After` seconds.
      headers:
        Retry-After:
          $ref: '#/components/headers/RetryAfter'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    Internal:
      description: '`internal`: a bug; `request_id` identifies it in the server log.'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'

  schemas:
    # ----------------------------------------------------------------- errors
    Problem:
      type: object
      description: RFC 9457 problem details. `type` is `urn:buoyplan:problem:` + `code`.
      required: [type, title, status, detail, code]
      properties:
        type:
          type: string
          enum:
            - urn:buoyplan:problem:malformed-json
            - urn:buoyplan:problem:bad-request
            - urn:buoyplan:problem:unauthorized
            - urn:buoyplan:problem:forbidden
            - urn:buoyplan:problem:invalid-parameter
            - urn:buoyplan:problem:not-found
            - urn:buoyplan:problem:method-not-allowed
            - urn:buoyplan:problem:not-acceptable
            - urn:buoyplan:problem:job-not-finished
            - urn:buoyplan:problem:no-result
            - urn:buoyplan:problem:job-finished
            - urn:buoyplan:problem:job-active
            - urn:buoyplan:problem:length-required
            - urn:buoyplan:problem:payload-too-large
            - urn:buoyplan:problem:uri-too-long
            - urn:buoyplan:problem:unsupported-media-type
            - urn:buoyplan:problem:validation-failed
            - urn:buoyplan:problem:idempotency-key-reused
            - urn:buoyplan:problem:format-needs-input
            - urn:buoyplan:problem:headers-too-large
            - urn:buoyplan:problem:queue-full
            - urn:buoyplan:problem:shutting-down
            - urn:buoyplan:problem:too-many-streams
            - urn:buoyplan:problem:store-unavailable
            - urn:buoyplan:problem:insufficient-storage
            - urn:buoyplan:problem:internal
            - urn:buoyplan:problem:not-implemented
            - urn:buoyplan:problem:too-many-connections
        code:
          type: string
          description: The last part of `type`.
          enum:
            - malformed-json
            - bad-request
            - unauthorized
            - forbidden
            - invalid-parameter
            - not-found
            - method-not-allowed
            - not-acceptable
            - job-not-finished
            - no-result
            - job-finished
            - job-active
            - length-required
            - payload-too-large
            - uri-too-long
            - unsupported-media-type
            - validation-failed
            - idempotency-key-reused
            - format-needs-input
            - headers-too-large
            - queue-full
            - shutting-down
            - too-many-streams
            - store-unavailable
            - insufficient-storage
            - internal
            - not-implemented
            - too-many-connections
        title:
          type: string
        status:
          type: integer
          minimum: 400
          maximum: 599
        detail:
          type: string
        instance:
          type: string
          description: The request path.
        request_id:
          type: string
          description: Also in the `X-Request-Id` header and the server log.
        errors:
          type: array
          description: Every bad field (validation) or parameter.
          items:
            $ref: '#/components/schemas/FieldError'
    FieldError:
      type: object
      required: [message]
      properties:
        pointer:
          type: string
          description: RFC 6901 JSON pointer into the body; "" is the whole body.
          examples: [/buoys/2/position]
        parameter:
          type: string
          description: A query parameter or header, instead of a pointer.
        message:
          type: string

    # ----------------------------------------------------------------- jobs
    JobState:
      type: string
      enum: [queued, running, succeeded, failed, cancelled]
    Job:
      type: object
      required: [id, state, created_at, started_at, finished_at, progress, error,
                 cancel_requested, cached, attempts, result_available, plan_status, energy_J,
                 queue_position, links]
      properties:
        id:
          type: string
        state:
          $ref: '#/components/schemas/JobState'
        created_at:
          type: string
          format: date-time
        started_at:
          type: [string, 'null']
          format: date-time
        finished_at:
          type: [string, 'null']
          format: date-time
        progress:
          oneOf:
            - $ref: '#/components/schemas/Progress'
            - type: 'null'
        error:
          description: Why the job failed or was cancelled.
          oneOf:
            - $ref: '#/components/schemas/JobError'
            - type: 'null'
        cancel_requested:
          type: boolean
        cached:
          type: boolean
          description: Answered from the result of an earlier identical scenario.
        attempts:
          type: integer
          minimum: 0
          description: Times a worker took the job; more than 1 when a worker was lost.
        result_available:
          type: boolean
          description: GET /result has a plan.
        plan_status:
          description: The plan's `status`, once there is a plan.
          oneOf:
            - $ref: '#/components/schemas/PlanStatus'
            - type: 'null'
        energy_J:
          type: [number, 'null']
          description: The plan's energy, once there is a plan.
        queue_position:
          type: [integer, 'null']
          minimum: 0
          description: Jobs ahead of this one (queued jobs only).
        links:
          type: object
          required: [self, result, events, cancel]
          properties:
            self:
              type: string
            result:
              type: string
            events:
              type: string
            cancel:
              type: string
    JobError:
      type: object
      required: [code, message]
      properties:
        code:
          type: string
          enum: [infeasible, time_limit, worker_crashed, worker_lost, result_too_large,
                 memory_limit, invalid_input, internal, cancelled, shutdown]
          description: |
            `infeasible`: no plan meets every constraint (the plan says why);
            `time_limit`: the server's per-job limit; `worker_crashed`: the solver process
            died (the reason names the signal); `worker_lost`: the workers that took the job
            went silent `max_attempts` times (a shared store); `result_too_large`: the plan
            is over the server's per-job size; `memory_limit`: the solver process ran out of
            the server's `--job-memory-limit` (RLIMIT_AS); `cancelled`: by request;
            `shutdown`: by the server stopping.
        message:
          type: string
    Progress:
      type: object
      required: [phase, iteration, best_energy_J, elapsed_s]
      properties:
        phase:
          type: string
          description: benchmark, nlp, sca, duration_search, pattern, ...
        iteration:
          type: integer
        best_energy_J:
          type: [number, 'null']
          description: The best exact energy of a feasible iterate so far.
        elapsed_s:
          type: number
    JobList:
      type: object
      required: [jobs, next_cursor]
      properties:
        jobs:
          type: array
          items:
            $ref: '#/components/schemas/Job'
        next_cursor:
          type: [string, 'null']
          description: Pass as `cursor` for the next (older) page; null on the last page.
    Readiness:
      type: object
      required: [status, reasons, workers, busy_workers, queue_depth, queue_capacity]
      properties:
        status:
          type: string
          enum: [ready, not_ready]
        reasons:
          type: array
          items:
            type: string
        workers:
          type: integer
        busy_workers:
          type: integer
        queue_depth:
          type: [integer, 'null']
          description: null when the store cannot be reached.
        queue_capacity:
          type: integer

    # ----------------------------------------------------------------- scenario
    Vec2:
      type: array
      description: '[x, y] metres east and north, or [vx, vy] m/s.'
      items:
        type: number
      minItems: 2
      maxItems: 2
    LatLon:
      type: object
      description: WGS84 degrees.
      required: [lat, lon]
      additionalProperties: false
      properties:
        lat:
          type: number
          minimum: -90
          maximum: 90
        lon:
          type: number
          minimum: -180
          maximum: 180
    Position:
      description: '[x, y] metres in the local frame, or {lat, lon} when the scenario has an origin.'
      oneOf:
        - $ref: '#/components/schemas/Vec2'
        - $ref: '#/components/schemas/LatLon'
    Buoy:
      type: object
      required: [position, data_bits]
      additionalProperties: false
      properties:
        id:
          type: string
          minLength: 1
          description: Unique; default b1, b2, ...
        position:
          $ref: '#/components/schemas/Position'
        data_bits:
          type: number
          minimum: 0
          description: Q_k, bits to collect.
    Wind:
      type: object
      description: Either the air's velocity, or speed and the compass direction it blows from.
      additionalProperties: false
      properties:
        velocity:
          $ref: '#/components/schemas/Vec2'
        speed:
          type: number
          minimum: 0
        from_deg:
          type: number
          description: 0 = from the north, clockwise.
      oneOf:
        - required: [velocity]
        - required: [speed, from_deg]
    TransitMission:
      type: object
      description: One flight from start to end (problem (P) of the paper).
      required: [type, start, end]
      additionalProperties: false
      properties:
        type:
          type: string
          const: transit
        start:
          $ref: '#/components/schemas/Position'
        end:
          $ref: '#/components/schemas/Position'
        duration_s:
          type: number
          exclusiveMinimum: 0
          description: Fixed flight time; searched when absent.
        start_velocity:
          $ref: '#/components/schemas/Vec2'
        end_velocity:
          $ref: '#/components/schemas/Vec2'
    CyclicalMission:
      type: object
      description: Loiter over the buoys in closed laps (Algorithms 1 and 2 of the paper).
      required: [type]
      additionalProperties: false
      properties:
        type:
          type: string
          const: cyclical
        laps:
          type: integer
          minimum: 1
          description: Fixed number of laps; swept when absent. At most the server's --max-laps.
        pattern:
          type: string
          enum: [circle, eight, loops, auto]
          default: auto
        center:
          $ref: '#/components/schemas/Position'
        start:
          $ref: '#/components/schemas/Position'
    TourMission:
      type: object
      description: Far-apart buoys visited in a good order from start to end.
      required: [type, start, end]
      additionalProperties: false
      properties:
        type:
          type: string
          const: tour
        start:
          $ref: '#/components/schemas/Position'
        end:
          $ref: '#/components/schemas/Position'
        loiter_bits:
          type: number
          exclusiveMinimum: 0
        cluster_radius_m:
          type: number
          minimum: 0
    Mission:
      oneOf:
        - $ref: '#/components/schemas/TransitMission'
        - $ref: '#/components/schemas/CyclicalMission'
        - $ref: '#/components/schemas/TourMission'
    Parameters:
      type: object
      description: The paper's parameters; each has a default.
      additionalProperties: false
      properties:
        altitude_m:
          type: number
          exclusiveMinimum: 0
        bandwidth_hz:
          type: number
          exclusiveMinimum: 0
        snr_ref_db:
          type: number
        v_max:
          type: number
          exclusiveMinimum: 0
        v_stall:
          type: number
          exclusiveMinimum: 0
        a_max:
          type: number
          exclusiveMinimum: 0
        A:
          type: number
          exclusiveMinimum: 0
        C:
          type: number
          exclusiveMinimum: 0
        g:
          type: number
          exclusiveMinimum: 0
        mass_kg:
          type: number
          exclusiveMinimum: 0
        slot_s:
          type: number
          exclusiveMinimum: 0
    SolverOptions:
      type: object
      additionalProperties: false
      properties:
        method:
          type: string
          enum: [nlp, sca]
          default: nlp
        max_iterations:
          type: integer
          minimum: 1
        time_limit_s:
          type: number
          exclusiveMinimum: 0
          description: At most the server's --job-time-limit.
        sca_tolerance:
          type: number
          exclusiveMinimum: 0
        duration_search_evaluations:
          type: integer
          minimum: 1
        max_slots:
          type: integer
          minimum: 2
          default: 20000
          description: >-
            The longest time grid any phase of the solve builds (initial pattern laps
            included). At most the server's --max-slots, which the server makes explicit.
    Scenario:
      type: object
      required: [buoys, mission]
      additionalProperties: false
      properties:
        buoys:
          type: array
          minItems: 1
          description: At most the server's --max-buoys.
          items:
            $ref: '#/components/schemas/Buoy'
        wind:
          $ref: '#/components/schemas/Wind'
        mission:
          $ref: '#/components/schemas/Mission'
        params:
          $ref: '#/components/schemas/Parameters'
        solver:
          $ref: '#/components/schemas/SolverOptions'
        origin:
          $ref: '#/components/schemas/LatLon'

    # ----------------------------------------------------------------- plan
    NumberOrNull:
      type: [number, 'null']
      description: null when not finite.
    PlanStatus:
      type: string
      enum: [optimal, feasible, infeasible, time_limit, cancelled, failed]
      description: |
        `infeasible` only with `infeasibility`, the bound that proves no plan exists;
        `failed`: the solver found no feasible plan, but nothing proves there is none.
    TrajectoryPoint:
      type: object
      required: [t, x, y, vx, vy]
      properties:
        t:
          $ref: '#/components/schemas/NumberOrNull'
        x:
          $ref: '#/components/schemas/NumberOrNull'
        y:
          $ref: '#/components/schemas/NumberOrNull'
        vx:
          $ref: '#/components/schemas/NumberOrNull'
        vy:
          $ref: '#/components/schemas/NumberOrNull'
        ax:
          $ref: '#/components/schemas/NumberOrNull'
        ay:
          $ref: '#/components/schemas/NumberOrNull'
    Schedule:
      type: array
      description: One row per slot n = 0..N, one entry (seconds) per buoy.
      items:
        type: array
        items:
          $ref: '#/components/schemas/NumberOrNull'
    Violations:
      type: object
      required: [worst_scaled, feasible]
      properties:
        position_dynamics_m:
          $ref: '#/components/schemas/NumberOrNull'
        velocity_dynamics_mps:
          $ref: '#/components/schemas/NumberOrNull'
        min_airspeed_mps:
          $ref: '#/components/schemas/NumberOrNull'
        max_airspeed_mps:
          $ref: '#/components/schemas/NumberOrNull'
        max_acceleration_mps2:
          $ref: '#/components/schemas/NumberOrNull'
        tdma_s:
          $ref: '#/components/schemas/NumberOrNull'
        negative_tau_s:
          $ref: '#/components/schemas/NumberOrNull'
        throughput_bits:
          $ref: '#/components/schemas/NumberOrNull'
        throughput_relative:
          $ref: '#/components/schemas/NumberOrNull'
        boundary_m:
          $ref: '#/components/schemas/NumberOrNull'
        boundary_mps:
          $ref: '#/components/schemas/NumberOrNull'
        worst_scaled:
          $ref: '#/components/schemas/NumberOrNull'
        feasible:
          type: boolean
    Evaluation:
      type: object
      description: The one evaluator's verdict on a trajectory and schedule.
      required: [energy_J, collected_bits, violations, lower_bound_J, duration_s, feasible]
      properties:
        energy_J:
          $ref: '#/components/schemas/NumberOrNull'
        collected_bits:
          type: array
          description: Per buoy, in the scenario's order.
          items:
            $ref: '#/components/schemas/NumberOrNull'
        violations:
          $ref: '#/components/schemas/Violations'
        lower_bound_J:
          $ref: '#/components/schemas/NumberOrNull'
        duration_s:
          $ref: '#/components/schemas/NumberOrNull'
        feasible:
          type: boolean
    PlanInput:
      type: object
      description: What the evaluator reads of a plan; other members are ignored.
      required: [slot_s, trajectory, schedule]
      properties:
        slot_s:
          type: number
          exclusiveMinimum: 0
        laps:
          type: integer
          minimum: 1
          description: A cyclical plan's trajectory is one lap of `laps`.
        trajectory:
          type: array
          minItems: 2
          items:
            type: object
            required: [t, x, y, vx, vy]
            additionalProperties: false
            properties:
              t:
                type: number
              x:
                type: number
              y:
                type: number
              vx:
                type: number
              vy:
                type: number
              ax:
                type: number
              ay:
                type: number
        schedule:
          type: array
          items:
            type: array
            items:
              type: number
    EvaluateRequest:
      type: object
      required: [scenario, plan]
      additionalProperties: false
      properties:
        scenario:
          $ref: '#/components/schemas/Scenario'
        plan:
          $ref: '#/components/schemas/PlanInput'
    Plan:
      type: object
      description: |
        The plan document (the solver core's contract, api/plan_json.cpp). Every number comes
        from the one evaluator; a number that is not finite is null. Cyclical plans add
        `laps`, `lap`, `pattern`, `loops`, `initial`, `sweep` and `entry`; tours add `legs`.
      required: [status, message, energy_J, collected_bits, violations, lower_bound_J,
                 duration_s, slot_s, trajectory, schedule, buoys, benchmark, solver, params,
                 wind, mission, version]
      properties:
        status:
          $ref: '#/components/schemas/PlanStatus'
        message:
          type: string
          description: Why, for anything but optimal.
        energy_J:
          $ref: '#/components/schemas/NumberOrNull'
        collected_bits:
          type: array
          items:
            $ref: '#/components/schemas/NumberOrNull'
        violations:
          $ref: '#/components/schemas/Violations'
        lower_bound_J:
          $ref: '#/components/schemas/NumberOrNull'
        duration_s:
          $ref: '#/components/schemas/NumberOrNull'
        gap_to_lower_bound:
          $ref: '#/components/schemas/NumberOrNull'
        infeasibility:
          type: object
          description: |
            Only with status `infeasible`: the bound every flight of the mission obeys and
            the mission exceeds (`needed` > `limit`). `data_volume`: the buoys' bits against
            the duration times the rate directly above a buoy; `reach`: |end - start -
            wind * duration| against v_max * duration, in metres. Both widened by the
            evaluator's tolerances.
          required: [bound, unit, needed, limit]
          properties:
            bound:
              type: string
              enum: [data_volume, reach]
            unit:
              type: string
              enum: [bit, m]
            needed:
              $ref: '#/components/schemas/NumberOrNull'
            limit:
              $ref: '#/components/schemas/NumberOrNull'
        slot_s:
          $ref: '#/components/schemas/NumberOrNull'
        trajectory:
          type: array
          description: Points n = 0..N+1 at t = n * slot_s.
          items:
            $ref: '#/components/schemas/TrajectoryPoint'
        schedule:
          $ref: '#/components/schemas/Schedule'
        power_W:
          type: array
          description: The power of every slot, W.
          items:
            $ref: '#/components/schemas/NumberOrNull'
        buoys:
          type: array
          items:
            type: object
            required: [id, position, data_bits]
            properties:
              id:
                type: string
              position:
                type: array
                items:
                  $ref: '#/components/schemas/NumberOrNull'
              data_bits:
                $ref: '#/components/schemas/NumberOrNull'
        benchmark:
          type: object
          description: The paper's baseline, a straight line at the best constant airspeed.
          required: [feasible, energy_J, message]
          properties:
            feasible:
              type: boolean
            energy_J:
              $ref: '#/components/schemas/NumberOrNull'
            airspeed:
              $ref: '#/components/schemas/NumberOrNull'
            ground_speed:
              $ref: '#/components/schemas/NumberOrNull'
            duration_s:
              $ref: '#/components/schemas/NumberOrNull'
            capacity_bits:
              $ref: '#/components/schemas/NumberOrNull'
            message:
              type: string
        solver:
          type: object
          description: The run, with the raw Ipopt detail.
          required: [method, termination, message, iterations]
          properties:
            method:
              type: string
              enum: [nlp, sca]
            termination:
              type: string
              enum: [converged, iteration_limit, time_limit, cancelled, infeasible, failure]
            message:
              type: string
            raw_status:
              type: string
            iterations:
              type: integer
            inner_iterations:
              type: integer
            ipopt_solves:
              type: integer
            wall_s:
              $ref: '#/components/schemas/NumberOrNull'
            energy_history:
              type: array
              items:
                $ref: '#/components/schemas/NumberOrNull'
            records:
              type: array
              items:
                type: object
        params:
          type: object
          description: The effective parameters, defaults applied (same names as the input).
          additionalProperties:
            $ref: '#/components/schemas/NumberOrNull'
        wind:
          type: object
          required: [velocity]
          properties:
            velocity:
              type: array
              items:
                $ref: '#/components/schemas/NumberOrNull'
        mission:
          type: object
          description: The mission as solved, positions in metres.
          required: [type]
          properties:
            type:
              type: string
              enum: [transit, cyclical, tour]
        origin:
          $ref: '#/components/schemas/LatLon'
        laps:
          type: integer
        legs:
          type: array
          items:
            type: object
        version:
          type: string
        warnings:
          type: array
          description: Parameters a real airframe cannot fly (stall below 8 m/s, limit above
            50 m/s); the plan is made with them all the same.
          items:
            type: string
    GeoJsonFeatureCollection:
      type: object
      description: RFC 7946, WGS84 lon/lat; a LineString per leg or lap, a Point per buoy.
      required: [type, features]
      properties:
        type:
          type: string
          const: FeatureCollection
        features:
          type: array
          items:
            type: object
            required: [type, geometry, properties]
            properties:
              type:
                type: string
                const: Feature
              geometry:
                type: object
                required: [type, coordinates]
                properties:
                  type:
                    type: string
                    enum: [Point, LineString]
                  coordinates:
                    type: array
              properties:
                type: [object, 'null']
