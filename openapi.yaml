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

    Every response carries `X-Request-Id` (the client's, byte for byte, when it sent a token
    of at most 64 characters; else a new one), also in the server's log line. Header values
    are opaque: `X-Request-Id` and `Idempotency-Key` are compared byte for byte (`k%41` is
    not `kA`).

    Every `GET` operation also answers `HEAD` (the same status and headers, no body).
    `Range` (one byte range) is answered by the results (`/result`, `/result.{format}`),
    this document and the files of the page (`/`, `/docs`, `/ui/...`): `206` with
    `Content-Range`, or `416` with `Content-Range: bytes */LENGTH`; several ranges get the
    whole body. Every other operation ignores `Range` (`200`, the whole body).

    CORS: off by default (a same-origin page needs none). With `--cors-origin ORIGIN`
    (repeatable, or `*`), a request from a listed `Origin` gets
    `Access-Control-Allow-Origin` (the origin, with `Vary: Origin`; or `*`) and
    `Access-Control-Expose-Headers: Location, Retry-After, X-Request-Id,
    Idempotent-Replayed, ETag, X-Waypoint-*, Content-Range, Accept-Ranges`; a preflight
    `OPTIONS` is answered `204` with `Access-Control-Allow-Methods` (the route's),
    `Access-Control-Allow-Headers: Content-Type, Accept, Idempotency-Key, Last-Event-ID,
    X-Request-Id, Range, If-Range` and
    `Access-Control-Max-Age: 600`. An `Origin` not listed gets no CORS header.
  license:
    name: Proprietary
    identifier: LicenseRef-buoyplan
  contact:
    name: buoyplan maintainers
servers:
  - url: http://127.0.0.1:8080
    description: "`make run` on this machine"
# Open unless the server runs with --api-keys ({}): then every /v1 operation needs a key, of
# one of the roles its own `security` lists (OpenAPI 3.1: role names for a non-OAuth scheme);
# an operation with `security: []` stays open. tests/integration/test_roles.py holds the
# server to these lists.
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
      security:
        - {}
        - bearerAuth: [submit, admin]
      summary: Submit a scenario for planning
      description: |
        Validates the scenario fully (every bad field is reported) and against this server's
        limits, then queues it. The answer is `202` with `Location: /v1/jobs/{id}` and the
        job. An identical scenario may be answered from a bounded result cache: the new job
        is then born `succeeded` with `cached: true`. With an `Idempotency-Key`, a retry of
        the same body returns the same job (`Idempotent-Replayed: true`); the same key with a
        different body, or another `name`, is refused with `422`.
      parameters:
        - $ref: '#/components/parameters/IdempotencyKey'
        - name: name
          in: query
          description: |
            The job's name, shown as `name` in every Job document (lists included). A query
            parameter, not a field of the scenario: identical scenarios of any names are
            still answered from the result cache. 1 to `--max-job-name-bytes` (default 100)
            bytes of UTF-8 without control characters; anything else is `400`
            `invalid-parameter` naming `name`.
          schema:
            type: string
            minLength: 1
          example: North buoys, morning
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
              start_time:
                summary: At sea off Kiel, starting at 09:30 UTC (clock times in every format)
                value:
                  origin: {lat: 54.5, lon: 10.4}
                  start_time: '2026-12-21T09:30:00Z'
                  buoys:
                    - id: b1
                      position: [0, 0]
                      data_bits: 600000000
                  wind: {velocity: [5, 0]}
                  mission:
                    type: transit
                    start: [-600, 0]
                    end: [600, 0]
              risk:
                summary: The wind known to 2 m/s with 1 m/s gusts, on a 500 kJ battery
                value:
                  buoys:
                    - id: b1
                      position: [0, 0]
                      data_bits: 200000000
                  wind:
                    velocity: [5, 0]
                    uncertainty: {std_mps: 2, gust_std_mps: 1, gust_time_s: 5}
                  params: {battery_J: 500000}
                  solver:
                    risk: {samples: 1000, seed: 1}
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
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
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
            Retry-After:
              $ref: '#/components/headers/PollAfter'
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
      security:
        - {}
        - bearerAuth: [read, submit, admin]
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
        - name: parent
          in: query
          description: Only the child jobs of this fleet job (its tours; see `Job.parent`).
            Without it, children are listed beside every other job.
          schema:
            type: string
            minLength: 1
      responses:
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '200':
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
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
      security:
        - {}
        - bearerAuth: [read, submit, admin]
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
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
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
      security:
        - {}
        - bearerAuth: [submit, admin]
      summary: Forget a finished job
      responses:
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '204':
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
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
      security:
        - {}
        - bearerAuth: [read, submit, admin]
      summary: The plan document (JSON)
      description: |
        The plan document of a finished job (a failed or cancelled job has one when the
        solver got as far: its `status` says why); `409` while the job is unfinished. This
        operation answers JSON only, so that a typed client reads a `Plan`; every other
        format has an operation of its own, `/result.{format}` (`geojson`, `csv`, `svg`,
        `qgc-plan`, `mavlink-wpl`, `kml`). Asking this one for another format, by
        `?format=` or by `Accept` (`application/geo+json`, `text/csv`, `image/svg+xml`,
        `application/vnd.qgroundcontrol.plan+json`, `text/plain`,
        `application/vnd.google-earth.kml+xml`), is answered `303 See Other` with
        `Location: /v1/jobs/{id}/result.{format}` and the rest of the query (use `curl -L`).
        GeoJSON, `qgc-plan`, `mavlink-wpl` and `kml` need geographic input: without an
        `origin` in the scenario the answer is `422` naming `/origin`; CSV gains `lat` and
        `lon` columns with one.
        A plan with nothing to fly (`trajectory` is `[]`: a failed or cancelled solve's, whose
        energy, duration and lower bound are null) is this operation's `200`, and every
        other format's `422` `nothing-to-fly` naming `/trajectory`.

        `qgc-plan` and `mavlink-wpl` are waypoint missions for a fixed wing: waypoints at
        the plan's altitude chosen so that the straight segments between them stay within
        `tolerance_m` of the planned track, an airspeed command (MAV_CMD_DO_CHANGE_SPEED)
        wherever the planned airspeed departs from the commanded one by more than
        `speed_step_mps`, laps as one lap and MAV_CMD_DO_JUMP repeated laps - 1 times. The
        `X-Waypoint-*` headers report the tolerance, the largest deviation measured and the
        number of waypoints (docs/service.md, "Formats").

        A finished job's result never changes: it has an `ETag` and
        `Cache-Control: max-age=31536000, immutable`, and `If-None-Match` answers `304`.
      parameters:
        - $ref: '#/components/parameters/Range'
        - $ref: '#/components/parameters/IfRange'
        - $ref: '#/components/parameters/Uav'
        - name: format
          in: query
          description: '`json`, or another format: then a `303` to `/result.{format}`.'
          schema:
            type: string
            enum: [json, geojson, csv, svg, qgc-plan, mavlink-wpl, kml]
        - $ref: '#/components/parameters/ToleranceM'
        - $ref: '#/components/parameters/SpeedStepMps'
      responses:
        '416':
          $ref: '#/components/responses/RangeNotSatisfiable'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '200':
          description: The plan.
          headers:
            Accept-Ranges:
              $ref: '#/components/headers/AcceptRanges'
            ETag:
              $ref: '#/components/headers/ETag'
            Cache-Control:
              $ref: '#/components/headers/CacheControl'
            Vary:
              description: '`Accept`.'
              schema:
                type: string
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Plan'
        '303':
          description: Another format was asked for; it is at `Location`.
          headers:
            Location:
              description: '`/v1/jobs/{id}/result.{format}`, with the query but `format`.'
              required: true
              schema:
                type: string
            Vary:
              description: '`Accept`.'
              schema:
                type: string
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
        '304':
          $ref: '#/components/responses/NotModified'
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

  /v1/jobs/{id}/result.geojson:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [jobs]
      operationId: getJobResultGeoJson
      security:
        - {}
        - bearerAuth: [read, submit, admin]
      summary: The plan as GeoJSON (RFC 7946)
      description: >-
        The plan of a finished job as GeoJSON (RFC 7946) (`?format=geojson` on `/result`
        redirects here). Needs geographic input: without an `origin` in the scenario the answer
        is `422` naming `/origin`.
      parameters:
        - $ref: '#/components/parameters/Range'
        - $ref: '#/components/parameters/IfRange'
        - $ref: '#/components/parameters/Uav'
      responses:
        '416':
          $ref: '#/components/responses/RangeNotSatisfiable'
        '200':
          description: The plan as GeoJSON (RFC 7946).
          headers:
            Accept-Ranges:
              $ref: '#/components/headers/AcceptRanges'
            ETag:
              $ref: '#/components/headers/ETag'
            Cache-Control:
              $ref: '#/components/headers/CacheControl'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            Content-Disposition:
              description: '`inline; filename="{id}.EXT"` (`{id}.{uav}.EXT` with `?uav=`), the registry''s extension.'
              schema:
                type: string
          content:
            application/geo+json:
              schema:
                $ref: '#/components/schemas/GeoJsonFeatureCollection'
        '304':
          $ref: '#/components/responses/NotModified'
        '400':
          $ref: '#/components/responses/BadRequest'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          $ref: '#/components/responses/Conflict'
        '422':
          $ref: '#/components/responses/Unprocessable'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/Unavailable'

  /v1/jobs/{id}/result.csv:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [jobs]
      operationId: getJobResultCsv
      security:
        - {}
        - bearerAuth: [read, submit, admin]
      summary: The plan as CSV
      description: >-
        The plan of a finished job as CSV (`?format=csv` on `/result` redirects here).
      parameters:
        - $ref: '#/components/parameters/Range'
        - $ref: '#/components/parameters/IfRange'
        - $ref: '#/components/parameters/Uav'
      responses:
        '416':
          $ref: '#/components/responses/RangeNotSatisfiable'
        '200':
          description: The plan as CSV.
          headers:
            Accept-Ranges:
              $ref: '#/components/headers/AcceptRanges'
            ETag:
              $ref: '#/components/headers/ETag'
            Cache-Control:
              $ref: '#/components/headers/CacheControl'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            Content-Disposition:
              description: '`inline; filename="{id}.EXT"` (`{id}.{uav}.EXT` with `?uav=`), the registry''s extension.'
              schema:
                type: string
          content:
            text/csv:
              schema:
                type: string
                description: A header row (units in the names), then one row per slot n = 0..N; `lat`, `lon` columns with an origin; a last `time_utc` column (RFC 3339, UTC; a leg flown several times, in its first flight) with a start time.
        '304':
          $ref: '#/components/responses/NotModified'
        '400':
          $ref: '#/components/responses/BadRequest'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          $ref: '#/components/responses/Conflict'
        '422':
          $ref: '#/components/responses/Unprocessable'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/Unavailable'

  /v1/jobs/{id}/result.svg:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [jobs]
      operationId: getJobResultSvg
      security:
        - {}
        - bearerAuth: [read, submit, admin]
      summary: The plan as an SVG picture
      description: >-
        The plan of a finished job as an SVG picture (`?format=svg` on `/result` redirects
        here).
      parameters:
        - $ref: '#/components/parameters/Range'
        - $ref: '#/components/parameters/IfRange'
        - $ref: '#/components/parameters/Uav'
      responses:
        '416':
          $ref: '#/components/responses/RangeNotSatisfiable'
        '200':
          description: The plan as an SVG picture.
          headers:
            Accept-Ranges:
              $ref: '#/components/headers/AcceptRanges'
            ETag:
              $ref: '#/components/headers/ETag'
            Cache-Control:
              $ref: '#/components/headers/CacheControl'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            Content-Disposition:
              description: '`inline; filename="{id}.EXT"` (`{id}.{uav}.EXT` with `?uav=`), the registry''s extension.'
              schema:
                type: string
          content:
            image/svg+xml:
              schema:
                type: string
                description: The trajectory coloured by airspeed, buoys, wind, schedule.
        '304':
          $ref: '#/components/responses/NotModified'
        '400':
          $ref: '#/components/responses/BadRequest'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          $ref: '#/components/responses/Conflict'
        '422':
          $ref: '#/components/responses/Unprocessable'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/Unavailable'

  /v1/jobs/{id}/result.qgc-plan:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [jobs]
      operationId: getJobResultQgcPlan
      security:
        - {}
        - bearerAuth: [read, submit, admin]
      summary: The plan as a QGroundControl .plan
      description: >-
        The plan of a finished job as a QGroundControl .plan (`?format=qgc-plan` on `/result`
        redirects here). Needs geographic input: without an `origin` in the scenario the answer
        is `422` naming `/origin`. See `/result` for how waypoints are chosen.
      parameters:
        - $ref: '#/components/parameters/Range'
        - $ref: '#/components/parameters/IfRange'
        - $ref: '#/components/parameters/Uav'
        - $ref: '#/components/parameters/ToleranceM'
        - $ref: '#/components/parameters/SpeedStepMps'
      responses:
        '416':
          $ref: '#/components/responses/RangeNotSatisfiable'
        '200':
          description: The plan as a QGroundControl .plan.
          headers:
            Accept-Ranges:
              $ref: '#/components/headers/AcceptRanges'
            ETag:
              $ref: '#/components/headers/ETag'
            Cache-Control:
              $ref: '#/components/headers/CacheControl'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            Content-Disposition:
              description: '`inline; filename="{id}.EXT"` (`{id}.{uav}.EXT` with `?uav=`), the registry''s extension.'
              schema:
                type: string
            X-Waypoint-Tolerance-M:
              $ref: '#/components/headers/WaypointToleranceM'
            X-Waypoint-Max-Deviation-M:
              $ref: '#/components/headers/WaypointMaxDeviationM'
            X-Waypoint-Count:
              $ref: '#/components/headers/WaypointCount'
            X-Waypoint-Min-Spacing-M:
              $ref: '#/components/headers/WaypointMinSpacingM'
            X-Waypoint-Max-Speed-Departure-Mps:
              $ref: '#/components/headers/WaypointMaxSpeedDepartureMps'
          content:
            application/vnd.qgroundcontrol.plan+json:
              schema:
                $ref: '#/components/schemas/QgcPlan'
        '304':
          $ref: '#/components/responses/NotModified'
        '400':
          $ref: '#/components/responses/BadRequest'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          $ref: '#/components/responses/Conflict'
        '422':
          $ref: '#/components/responses/Unprocessable'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/Unavailable'

  /v1/jobs/{id}/result.mavlink-wpl:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [jobs]
      operationId: getJobResultMavlinkWpl
      security:
        - {}
        - bearerAuth: [read, submit, admin]
      summary: The plan as a MAVLink QGC WPL 110 mission
      description: >-
        The plan of a finished job as a MAVLink QGC WPL 110 mission (`?format=mavlink-wpl` on
        `/result` redirects here). Needs geographic input: without an `origin` in the scenario
        the answer is `422` naming `/origin`. See `/result` for how waypoints are chosen.
      parameters:
        - $ref: '#/components/parameters/Range'
        - $ref: '#/components/parameters/IfRange'
        - $ref: '#/components/parameters/Uav'
        - $ref: '#/components/parameters/ToleranceM'
        - $ref: '#/components/parameters/SpeedStepMps'
      responses:
        '416':
          $ref: '#/components/responses/RangeNotSatisfiable'
        '200':
          description: The plan as a MAVLink QGC WPL 110 mission.
          headers:
            Accept-Ranges:
              $ref: '#/components/headers/AcceptRanges'
            ETag:
              $ref: '#/components/headers/ETag'
            Cache-Control:
              $ref: '#/components/headers/CacheControl'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            Content-Disposition:
              description: '`inline; filename="{id}.EXT"` (`{id}.{uav}.EXT` with `?uav=`), the registry''s extension.'
              schema:
                type: string
            X-Waypoint-Tolerance-M:
              $ref: '#/components/headers/WaypointToleranceM'
            X-Waypoint-Max-Deviation-M:
              $ref: '#/components/headers/WaypointMaxDeviationM'
            X-Waypoint-Count:
              $ref: '#/components/headers/WaypointCount'
            X-Waypoint-Min-Spacing-M:
              $ref: '#/components/headers/WaypointMinSpacingM'
            X-Waypoint-Max-Speed-Departure-Mps:
              $ref: '#/components/headers/WaypointMaxSpeedDepartureMps'
          content:
            text/plain:
              schema:
                type: string
                description: A `QGC WPL 110` mission, tab-separated, home row first.
        '304':
          $ref: '#/components/responses/NotModified'
        '400':
          $ref: '#/components/responses/BadRequest'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          $ref: '#/components/responses/Conflict'
        '422':
          $ref: '#/components/responses/Unprocessable'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/Unavailable'

  /v1/jobs/{id}/result.kml:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [jobs]
      operationId: getJobResultKml
      security:
        - {}
        - bearerAuth: [read, submit, admin]
      summary: The plan as KML
      description: >-
        The plan of a finished job as KML (`?format=kml` on `/result` redirects here). Needs
        geographic input: without an `origin` in the scenario the answer is `422` naming
        `/origin`.
      parameters:
        - $ref: '#/components/parameters/Range'
        - $ref: '#/components/parameters/IfRange'
        - $ref: '#/components/parameters/Uav'
      responses:
        '416':
          $ref: '#/components/responses/RangeNotSatisfiable'
        '200':
          description: The plan as KML.
          headers:
            Accept-Ranges:
              $ref: '#/components/headers/AcceptRanges'
            ETag:
              $ref: '#/components/headers/ETag'
            Cache-Control:
              $ref: '#/components/headers/CacheControl'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            Content-Disposition:
              description: '`inline; filename="{id}.EXT"` (`{id}.{uav}.EXT` with `?uav=`), the registry''s extension.'
              schema:
                type: string
          content:
            application/vnd.google-earth.kml+xml:
              schema:
                type: string
                description: A KML 2.2 document; the path, the buoys, the plan's warnings.
        '304':
          $ref: '#/components/responses/NotModified'
        '400':
          $ref: '#/components/responses/BadRequest'
        '404':
          $ref: '#/components/responses/NotFound'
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
      security:
        - {}
        - bearerAuth: [read, submit, admin]
      summary: Server-Sent Events of a job
      description: |
        `text/event-stream`. Events: `state` (data: the Job; on connect and on every change
        of state), `progress` (data: Progress; while running), `done` (data: the final Job;
        the stream then ends) and `heartbeat` (data: `{}`; on a quiet stream). Each event has
        an `id` of its own: the job's version, and for `done` the version then `-done`
        (`7-done` after the final `state` `7`). `Last-Event-ID` resumes after that event, on
        any replica of a shared store without a gap or a repeat: after the final `state`
        the stream sends `done`; after `done` it answers `204`, which stops an EventSource. A stream also ends after the server's
        `--sse-max-duration`, or when the server stops; an EventSource then reconnects by
        itself (`retry:` is sent). Open streams are capped: beyond the cap, `503`.
        The `data` of every event is typed by `JobEvent`: a dashboard decodes `state` and
        `done` as `Job`, `progress` as `Progress`.
      parameters:
        - name: Last-Event-ID
          in: header
          description: The `id` of the last event seen; the stream resumes after it.
          schema:
            type: string
      responses:
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '204':
          description: '`Last-Event-ID` names the `done` event: the stream has ended (an
            EventSource stops reconnecting).'
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
        '200':
          description: The event stream.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            text/event-stream:
              schema:
                type: string
                description: 'Events `event: NAME`, `id: VERSION` (`VERSION-done` for done), `data: JSON` (see JobEvent).'
                contentSchema:
                  $ref: '#/components/schemas/JobEvent'
        '404':
          $ref: '#/components/responses/NotFound'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/Unavailable'

  /v1/jobs/{id}/scenario:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [jobs]
      operationId: getJobScenario
      security:
        - {}
        - bearerAuth: [read, submit, admin]
      summary: The scenario as the job ran it
      description: |
        The canonical scenario the job was solved for (what the result cache compares):
        every default filled in, keys in order. A fleet job's child job answers its tour's
        scenario. Whoever may read the job may read its scenario.
      responses:
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '200':
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          description: The canonical scenario.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Scenario'
        '404':
          $ref: '#/components/responses/NotFound'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/Unavailable'

  /v1/jobs/{id}/replans:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [jobs]
      operationId: listJobReplans
      security:
        - {}
        - bearerAuth: [read, submit, admin]
      summary: The replans of a job's plan, oldest first
      description: |
        Every successful `POST /v1/jobs/{id}/replan` (in any format) is kept on its job, in
        the job store (any replica lists it): when it came, its request and the plan document
        it answered. The latest `--max-replans-kept` (default 10; 0 keeps none) are kept,
        the oldest dropped first; `index` counts every replan of the job from 0, the dropped
        ones included. They count in the job's stored bytes (`--max-store-bytes`), expire
        with the job and are deleted with it. A job never replanned has none.
      responses:
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '200':
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          description: The kept replans.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobReplans'
              examples:
                none:
                  summary: A job never replanned
                  value:
                    replans: []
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
      security:
        - {}
        - bearerAuth: [submit, admin]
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
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          description: The job, cancelled.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Job'
        '202':
          description: The job, still running; it is being stopped.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            Retry-After:
              $ref: '#/components/headers/PollAfter'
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

  /v1/jobs/{id}/replan:
    parameters:
      - $ref: '#/components/parameters/JobId'
    post:
      tags: [jobs]
      operationId: replanJob
      security:
        - {}
        - bearerAuth: [submit, admin]
      summary: Re-plan the rest of a cyclical mission in flight
      description: |
        Synchronous, answered within `deadline_ms` of the request's arrival (default 100).
        The job must have succeeded with a cyclical plan (`404` no such job, `409` no plan
        yet or none to fly, `422` naming `mission.type` for a transit or a tour). The body
        gives the aircraft's state (where it is, its ground velocity, the time, the lap, the
        bits each buoy has sent) and the wind it measures; the answer is a plan document of
        the rest of the mission from the aircraft's position (its t = 0 is the aircraft's
        now: `start_time` moves on by the state's time), re-timed for the measured wind, and
        `replan` saying what was done. Each answer is kept on the job (`GET
        /v1/jobs/{id}/replans`), whatever its format. The answer's figures come from the one evaluator, as
        a job's do. It runs in the HTTP process: the re-timing calls no Ipopt. At most
        `--max-replans` (default 2) run at once; one more is refused at once with `503`
        `replan-busy` and `Retry-After: 1` rather than answered late.

        The wind may be given as the autopilot sends it:
        - ArduPilot's `WIND` (ardupilotmega.xml, id 168): `direction_deg` is where the wind
          comes FROM, compass degrees (ArduPlane's GCS_Mavlink.cpp sends
          `degrees(atan2f(-wind.y, -wind.x))`, in (-180, 180]), `speed` m/s: east =
          -speed sin(direction), north = -speed cos(direction). 270 deg at 5 m/s is
          [5, 0].
        - PX4's `WIND_COV` (common.xml, id 231): `wind_x` north and `wind_y` east (NED), the
          velocity of the air (where it blows TO). `var_horiz` is, as PX4 fills it
          (src/modules/mavlink/streams/WIND_COV.hpp: `variance_north + variance_east` of
          msg/Wind.msg), the sum of the north and east variances in (m/s)^2, not the "RMS"
          the message's text says: the measurement's standard deviation per axis is
          sqrt(var_horiz / 2), taken as the wind's uncertainty (`std_mps`, with the
          scenario's gusts). (0, 5) is [5, 0].
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/ReplanRequest'
      responses:
        '200':
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          description: The rest of the mission.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ReplanAnswer'
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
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
        '422':
          $ref: '#/components/responses/Unprocessable'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/ReplanUnavailable'

  /v1/jobs/{id}/replan.geojson:
    parameters:
      - $ref: '#/components/parameters/JobId'
    post:
      tags: [jobs]
      operationId: replanJobGeoJson
      security:
        - {}
        - bearerAuth: [submit, admin]
      summary: The rest of the mission as GeoJSON (RFC 7946)
      description: >-
        `/replan`, answered as GeoJSON (RFC 7946): the rest, from the aircraft's position, as
        `/result.geojson` renders a plan.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/ReplanRequest'
      responses:
        '200':
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          description: The rest of the mission as GeoJSON (RFC 7946).
          content:
            application/geo+json:
              schema:
                $ref: '#/components/schemas/GeoJsonFeatureCollection'
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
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
        '422':
          $ref: '#/components/responses/Unprocessable'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/ReplanUnavailable'

  /v1/jobs/{id}/replan.csv:
    parameters:
      - $ref: '#/components/parameters/JobId'
    post:
      tags: [jobs]
      operationId: replanJobCsv
      security:
        - {}
        - bearerAuth: [submit, admin]
      summary: The rest of the mission as CSV
      description: >-
        `/replan`, answered as CSV: the rest, from the aircraft's position, as
        `/result.csv` renders a plan.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/ReplanRequest'
      responses:
        '200':
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          description: The rest of the mission as CSV.
          content:
            text/csv:
              schema:
                type: string
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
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
        '422':
          $ref: '#/components/responses/Unprocessable'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/ReplanUnavailable'

  /v1/jobs/{id}/replan.svg:
    parameters:
      - $ref: '#/components/parameters/JobId'
    post:
      tags: [jobs]
      operationId: replanJobSvg
      security:
        - {}
        - bearerAuth: [submit, admin]
      summary: The rest of the mission as SVG
      description: >-
        `/replan`, answered as SVG: the rest, from the aircraft's position, as
        `/result.svg` renders a plan.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/ReplanRequest'
      responses:
        '200':
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          description: The rest of the mission as SVG.
          content:
            image/svg+xml:
              schema:
                type: string
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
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
        '422':
          $ref: '#/components/responses/Unprocessable'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/ReplanUnavailable'

  /v1/jobs/{id}/replan.qgc-plan:
    parameters:
      - $ref: '#/components/parameters/JobId'
    post:
      tags: [jobs]
      operationId: replanJobQgcPlan
      security:
        - {}
        - bearerAuth: [submit, admin]
      summary: The rest of the mission as a QGroundControl .plan
      description: >-
        `/replan`, answered as a QGroundControl .plan: the rest, from the aircraft's position, as
        `/result.qgc-plan` renders a plan.
      parameters:
        - $ref: '#/components/parameters/ToleranceM'
        - $ref: '#/components/parameters/SpeedStepMps'
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/ReplanRequest'
      responses:
        '200':
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          description: The rest of the mission as a QGroundControl .plan.
          content:
            application/vnd.qgroundcontrol.plan+json:
              schema:
                $ref: '#/components/schemas/QgcPlan'
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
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
        '422':
          $ref: '#/components/responses/Unprocessable'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/ReplanUnavailable'

  /v1/jobs/{id}/replan.mavlink-wpl:
    parameters:
      - $ref: '#/components/parameters/JobId'
    post:
      tags: [jobs]
      operationId: replanJobMavlinkWpl
      security:
        - {}
        - bearerAuth: [submit, admin]
      summary: The rest of the mission as a MAVLink waypoint list (QGC WPL 110)
      description: >-
        `/replan`, answered as a MAVLink waypoint list (QGC WPL 110): the rest, from the aircraft's position, as
        `/result.mavlink-wpl` renders a plan.
      parameters:
        - $ref: '#/components/parameters/ToleranceM'
        - $ref: '#/components/parameters/SpeedStepMps'
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/ReplanRequest'
      responses:
        '200':
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          description: The rest of the mission as a MAVLink waypoint list (QGC WPL 110).
          content:
            text/plain:
              schema:
                type: string
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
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
        '422':
          $ref: '#/components/responses/Unprocessable'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/ReplanUnavailable'

  /v1/jobs/{id}/replan.kml:
    parameters:
      - $ref: '#/components/parameters/JobId'
    post:
      tags: [jobs]
      operationId: replanJobKml
      security:
        - {}
        - bearerAuth: [submit, admin]
      summary: The rest of the mission as KML
      description: >-
        `/replan`, answered as KML: the rest, from the aircraft's position, as
        `/result.kml` renders a plan.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/ReplanRequest'
      responses:
        '200':
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          description: The rest of the mission as KML.
          content:
            application/vnd.google-earth.kml+xml:
              schema:
                type: string
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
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
        '422':
          $ref: '#/components/responses/Unprocessable'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/ReplanUnavailable'

  /v1/evaluate:
    post:
      tags: [evaluation]
      operationId: evaluatePlan
      security:
        - {}
        - bearerAuth: [submit, admin]
      summary: Evaluate a trajectory and schedule against a scenario
      description: |
        Synchronous. The body holds a scenario and a plan (at least `trajectory` and
        `schedule`, and `slot_s` when the slots are all alike; a whole plan document from
        `GET /result`, a tour's included, edited by hand or not, will do: its other members
        are ignored). The answer is the evaluator's verdict: the exact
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
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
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
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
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
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          description: Ready.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Readiness'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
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
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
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
      parameters:
        - $ref: '#/components/parameters/Range'
        - $ref: '#/components/parameters/IfRange'
      responses:
        '206':
          $ref: '#/components/responses/PartialContent'
        '416':
          $ref: '#/components/responses/RangeNotSatisfiable'
        '200':
          headers:
            Accept-Ranges:
              $ref: '#/components/headers/AcceptRanges'
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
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
        `read` (read any job) or `admin` (everything); each operation's `security` lists the
        roles it lets through, any other is `403`. Another client's job is `404`.
        `/healthz`, `/readyz`, `/metrics` and `/openapi.yaml` stay open. SIGHUP makes the
        server read the file again: a key taken out of it is refused (`401`) from then on.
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
    Range:
      name: Range
      in: header
      required: false
      description: |
        One byte range (RFC 9110 14.1.2): `bytes=FIRST-LAST`, `bytes=FIRST-` or `bytes=-SUFFIX`,
        answered `206` with `Content-Range: bytes FIRST-LAST/LENGTH` and those bytes of the
        representation, uncompressed; one that starts past the end is `416`. Several
        ranges, a unit other than `bytes` or a malformed range are ignored: `200` with the
        whole body. The results' operations do not list their `206` among their responses:
        a part of a plan is no plan, and a typed client, which asks for no range, reads one
        type per operation (as for the `303` of `/result`).
      schema:
        type: string
    IfRange:
      name: If-Range
      in: header
      required: false
      description: >-
        The representation's `ETag`: `Range` is answered only while it is current;
        another tag (or a date) gets the whole body.
      schema:
        type: string
    Uav:
      name: uav
      in: query
      description: |
        A fleet plan's aircraft (an `id` of its `uavs`): that aircraft's tour plan, with the
        fleet's `origin` and `start_time`, in this format. Without it a fleet plan is whole in
        json, geojson, svg and kml; csv, qgc-plan and mavlink-wpl hold one aircraft's flight
        and answer `400` naming `uav` with the fleet's ids. An id the fleet has not, or one
        given for a plan that is not a fleet's, is `400` naming `uav`; an aircraft with nothing
        to do is `422` nothing-to-fly.
      schema:
        type: string
    ToleranceM:
      name: tolerance_m
      in: query
      description: Waypoint formats; the largest distance of the planned track from the
        waypoints' segments, metres (default 5).
      schema:
        type: number
        exclusiveMinimum: 0
        maximum: 10000
    SpeedStepMps:
      name: speed_step_mps
      in: query
      description: Waypoint formats; the largest gap between the commanded and the
        planned airspeed, m/s (default 0.05). A waypoint in line wherever the plan's airspeed
        leaves this step, so an autopilot ramping at 1 m/s^2 flies the plan's own speeds
        (a 1 m/s staircase cost the chain 41 % more energy than its plan).
      schema:
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 0.05

  headers:
    RequestId:
      description: The request's id (the client's when it sent a short token), in the log too.
      schema:
        type: string
    PollAfter:
      description: Seconds after which polling the job again is worthwhile.
      required: true
      schema:
        type: integer
        minimum: 1
    ETag:
      description: The result's entity tag; send it back as `If-None-Match`.
      required: true
      schema:
        type: string
    CacheControl:
      description: '`max-age=31536000, immutable`: a finished job''s result never changes.'
      required: true
      schema:
        type: string
    WaypointToleranceM:
      description: The tolerance asked for, metres.
      schema:
        type: number
    WaypointMaxDeviationM:
      description: The largest distance measured between the planned track and the
        waypoints' segments, metres.
      schema:
        type: number
    WaypointCount:
      description: The NAV_WAYPOINT items in the mission.
      schema:
        type: integer
    WaypointMinSpacingM:
      description: The shortest segment but a leg's last, metres (never below the chord that
        a turn at a_max needs within the tolerance).
      schema:
        type: number
    WaypointMaxSpeedDepartureMps:
      description: The largest gap measured between a planned and the commanded airspeed,
        m/s. Above the speed step only on speed ramps.
      schema:
        type: number
    AcceptRanges:
      description: '`bytes`: this representation answers `Range` (HEAD of an operation that
        ignores `Range` says `none`).'
      schema:
        type: string
    RetryAfter:
      description: Seconds after which a retry may succeed.
      required: true
      schema:
        type: integer
        minimum: 1

  responses:
    PartialContent:
      description: >-
        The bytes of the one range `Range` asked for, in the representation's own media type
        (never compressed). Its content is not described here: a part of a document is not
        the document, and a typed client asks for no range.
      headers:
        Content-Range:
          description: '`bytes FIRST-LAST/LENGTH`.'
          required: true
          schema:
            type: string
        Accept-Ranges:
          $ref: '#/components/headers/AcceptRanges'
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
    RangeNotSatisfiable:
      description: '`range-not-satisfiable`: the range starts past the end (or is `bytes=-0`).'
      headers:
        Content-Range:
          description: '`bytes */LENGTH`: the length of the whole representation.'
          required: true
          schema:
            type: string
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    Unauthorized:
      description: '`unauthorized`: no API key, or one the server does not know.'
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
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
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    NotModified:
      description: '`If-None-Match` names the result''s `ETag`: the client''s copy is current.'
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
        ETag:
          $ref: '#/components/headers/ETag'
        Cache-Control:
          $ref: '#/components/headers/CacheControl'
    BadRequest:
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      description: |
        `malformed-json`: the body is not JSON; `invalid-parameter`: a query parameter or
        header (`errors[].parameter` names it) is bad.
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    NotFound:
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      description: '`not-found`: no such job (or it expired).'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    NotAcceptable:
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      description: '`not-acceptable`: no format of the result matches `Accept`.'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    Conflict:
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      description: |
        `job-not-finished` (result of a queued or running job), `no-result` (the job ended
        without a plan), `job-finished` (cancel of a job that ended), `job-active` (delete
        of a queued or running job).
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    LengthRequired:
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      description: '`length-required`: a body needs `Content-Length`; `Transfer-Encoding` is refused.'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    PayloadTooLarge:
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      description: '`payload-too-large`: the body exceeds the server''s `--max-body-bytes`.'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    UnsupportedMediaType:
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      description: '`unsupported-media-type`: the body is not `application/json`, or it is compressed.'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    Unprocessable:
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      description: |
        `validation-failed`: `errors` lists every bad field, each with its JSON pointer
        (`/buoys/2/position`) and a message, a key given twice in one object too (at the
        repeated key: it is never last-wins); `idempotency-key-reused`;
        `format-needs-input` (a map or mission format without `/origin`); `nothing-to-fly`
        (any format but the plan document of a plan whose trajectory has no points, a
        failed or cancelled solve's: the error at `/trajectory` gives its status and
        message; `GET /result` still answers the plan document itself). A scenario body
        is counted before it is parsed: an array longer than `--max-buoys` or more values
        and keys than `--max-json-values` is the one error, at that array or where the
        count passed the limit.
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    Unavailable:
      description: >-
        `queue-full`, `shutting-down`, `too-many-streams` or `store-unavailable` (the shared
        job store cannot be reached); retry after `Retry-After` seconds.
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
        Retry-After:
          $ref: '#/components/headers/RetryAfter'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    ReplanUnavailable:
      description: >-
        `replan-busy` (`--max-replans` replans are running), retry after `Retry-After`
        (1) seconds; or `store-unavailable` / `shutting-down`, as for every route.
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
        Retry-After:
          $ref: '#/components/headers/RetryAfter'
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    Internal:
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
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
            - urn:buoyplan:problem:range-not-satisfiable
            - urn:buoyplan:problem:unsupported-media-type
            - urn:buoyplan:problem:validation-failed
            - urn:buoyplan:problem:idempotency-key-reused
            - urn:buoyplan:problem:format-needs-input
            - urn:buoyplan:problem:nothing-to-fly
            - urn:buoyplan:problem:headers-too-large
            - urn:buoyplan:problem:queue-full
            - urn:buoyplan:problem:shutting-down
            - urn:buoyplan:problem:too-many-streams
            - urn:buoyplan:problem:store-unavailable
            - urn:buoyplan:problem:insufficient-storage
            - urn:buoyplan:problem:internal
            - urn:buoyplan:problem:not-implemented
            - urn:buoyplan:problem:too-many-connections
            - urn:buoyplan:problem:replan-busy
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
            - range-not-satisfiable
            - unsupported-media-type
            - validation-failed
            - idempotency-key-reused
            - format-needs-input
            - nothing-to-fly
            - headers-too-large
            - queue-full
            - shutting-down
            - too-many-streams
            - store-unavailable
            - insufficient-storage
            - internal
            - not-implemented
            - too-many-connections
            - replan-busy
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
      required: [id, name, state, parent, created_at, started_at, finished_at, progress, error,
                 cancel_requested, cached, attempts, result_available, plan_status, energy_J,
                 queue_position, links]
      properties:
        id:
          type: string
        name:
          type: [string, 'null']
          description: The `name` it was submitted with (`POST /v1/jobs?name=`); null for none
            (a fleet job's children have none).
        state:
          $ref: '#/components/schemas/JobState'
        parent:
          type: [string, 'null']
          description: |
            The fleet job whose tour this job solves; null for a job a client submitted. A
            fleet job (mission type `fleet`) fans out: the tours its assignment search
            prices are child jobs any worker takes, with leases, attempts and the result
            cache as for any job, owned by the fleet job's owner. Cancelling the fleet job
            cancels its unfinished children; deleting it deletes them; a child whose fleet
            job has ended, is gone or is being cancelled is cancelled when a worker takes
            it. Children are admitted beyond `--queue-depth` (their fleet job holds a place
            in the queue already); `GET /v1/jobs?parent=ID` lists them.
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
          required: [self, result, events, cancel, scenario, replans]
          properties:
            self:
              type: string
            result:
              type: string
            events:
              type: string
            cancel:
              type: string
            scenario:
              type: string
            replans:
              type: string
    JobError:
      type: object
      required: [code, message]
      properties:
        code:
          type: string
          enum: [infeasible, no_plan_found, time_limit, worker_crashed, worker_lost,
                 result_too_large, memory_limit, invalid_input, internal, cancelled, shutdown]
          description: |
            `infeasible`: no plan can meet every constraint, proven by the plan's
            `infeasibility` bound; `no_plan_found`: the solver found no feasible plan
            (status `failed`), with nothing that proves there is none;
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
          pattern: '^((tour [0-9]+/[0-9]+ )?((leg [0-9]+/[0-9]+ |entry )?(benchmark|nlp|sca|patterns)|tour|done)|fleet)$'
          description: |
            `benchmark` (the straight line), `nlp` or `sca` (an iteration of the optimiser),
            `patterns` (a cyclical search rating its initial laps), `tour` (between a
            tour's legs), `done` (the last event of a solve: the plan it returned). A
            tour's leg is named first, as the leg it is in the plan (`leg 2/3 nlp`; a
            loiter is solved before the leg to it), and so is a cyclical plan's entry leg
            (`entry nlp`), planned once the lap is. `fleet`: a fleet job's assignment
            search, its tours solved by child jobs (`children`); a fleet job solved in one worker
            (every `--fleet-coordinators` busy) names each tour first (`tour 2/10 leg 1/2 nlp`).
        iteration:
          type: integer
          description: The optimiser's iterations (Ipopt's, over every solve of the job, a
            tour's legs included) so far. It never goes back from one event to the next.
        best_energy_J:
          type: [number, 'null']
          description: The least energy, J, that the evaluator found for a whole plan it
            found feasible so far (an nlp iterate, looked at every 0.5 s once Ipopt is
            nearly feasible; an sca step; a cyclical mission's laps on the plan's grid),
            never an optimiser's objective. It never rises from one event to the next;
            `done` carries the plan's energy when the evaluator passed it. Null until one
            is known, and until `done` during a tour and a cyclical mission with a `start`
            (their legs, and laps without their entry, are not whole plans).
        elapsed_s:
          type: number
          description: s since the solve began, on one clock for the whole job (a tour's
            legs included). It never goes back from one event to the next.
        children:
          type: object
          description: A fleet job's only (phase `fleet`), its child jobs so far; its
            `iteration` is the tours its search has priced, its `best_energy_J` the
            least energy of a whole fleet plan found so far, by the evaluator.
          required: [done, total]
          properties:
            done:
              type: integer
              minimum: 0
              description: Children that have ended (succeeded, failed or cancelled).
            total:
              type: integer
              minimum: 0
              description: Children submitted so far; the search submits more round by round.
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
    JobReplans:
      type: object
      required: [replans]
      properties:
        replans:
          type: array
          description: Oldest first.
          items:
            $ref: '#/components/schemas/KeptReplan'
    KeptReplan:
      type: object
      required: [index, received_at, request, plan]
      properties:
        index:
          type: integer
          minimum: 0
          description: The job's replans counted from 0, the dropped ones included.
        received_at:
          type: string
          format: date-time
          description: When the server received the replan.
        request:
          $ref: '#/components/schemas/ReplanRequest'
          description: The request body as sent, keys in order.
        plan:
          $ref: '#/components/schemas/ReplanAnswer'
          description: The answer's plan document (JSON, whatever format was asked for).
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

    JobEvent:
      description: One Server-Sent Event of `GET /v1/jobs/{id}/events`, by its `event`.
      oneOf:
        - type: object
          required: [event, data]
          properties:
            event:
              type: string
              const: state
              description: On connect and on every change of state.
            data:
              $ref: '#/components/schemas/Job'
        - type: object
          required: [event, data]
          properties:
            event:
              type: string
              const: done
              description: The last event; the stream then ends.
            data:
              $ref: '#/components/schemas/Job'
        - type: object
          required: [event, data]
          properties:
            event:
              type: string
              const: progress
            data:
              $ref: '#/components/schemas/Progress'
        - type: object
          required: [event, data]
          properties:
            event:
              type: string
              const: heartbeat
            data:
              type: object
              maxProperties: 0
    QgcPlan:
      type: object
      description: A QGroundControl plan file (fileType Plan, version 1); its top-level
        `buoyplan` object holds the comments.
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
          minimum: 0
          maximum: 360
          description: >-
            Degrees clockwise from the north that the wind blows from, as weather reports
            give it: 0 and 360 are both north. A direction outside [0, 360] is refused
            (`422` at `/wind/from_deg`), not wrapped.
        uncertainty:
          $ref: '#/components/schemas/WindUncertainty'
      oneOf:
        - required: [velocity]
        - required: [speed, from_deg]
    WindUncertainty:
      type: object
      description: |
        How well the wind is known (issue 24). The plan is made for the wind above (the
        forecast's mean); each flight of its `risk` is flown in that wind plus an error drawn
        once per flight (normal, `std_mps` per axis; or, with `samples`, one of the
        ensemble's members in place of the mean), plus gusts: a first-order Gauss-Markov
        process per axis of `gust_std_mps` and correlation time `gust_time_s`. Every plan of
        a scenario with an uncertainty carries `risk`. Give `std_mps` or `samples`, not both
        (`422` at `/wind/uncertainty/samples`); a wind beyond any forecast (above 100 m/s)
        is `422` at its field. A member faster than `v_max` is valid: a flight in it fails,
        and the risk counts it.
      additionalProperties: false
      properties:
        std_mps:
          description: >-
            1 sigma of the forecast mean's error, m/s: one number for both axes, or
            [east, north]; each in [0, 100].
          oneOf:
            - type: number
              minimum: 0
              maximum: 100
            - type: array
              items:
                type: number
                minimum: 0
                maximum: 100
              minItems: 2
              maxItems: 2
          examples: [2, [2, 1]]
        samples:
          type: array
          description: >-
            An ensemble forecast's members, each a wind vector [east, north] m/s of norm at
            most 100, used in place of the mean (drawn with equal weight). At most 1000.
          minItems: 2
          maxItems: 1000
          items:
            $ref: '#/components/schemas/Vec2'
          examples: [[[4, -1], [5.5, 0.5], [6, 1]]]
        gust_std_mps:
          type: number
          minimum: 0
          maximum: 100
          default: 0
          description: 1 sigma of the gusts about the flight's mean wind, per axis, m/s.
        gust_time_s:
          type: number
          exclusiveMinimum: 0
          default: 5
          description: Correlation time of the gusts, s.
      oneOf:
        - required: [std_mps]
        - required: [samples]
    TransitMission:
      type: object
      description: |
        One flight from start to end (problem (P) of the paper). `end` may equal `start`: a
        round trip, its end velocity tied to its start's when neither is given.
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
      description: |
        Far-apart buoys visited in a good order from start to end: a cyclical loiter at every
        cluster whose data is large, transit legs between them that collect the rest on the
        way. `end` may equal `start` (launch and recovery at one place); a round trip that
        loiters nowhere is one transit from its start back to it.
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
          default: 1000000000
          description: A cluster whose buoys hold this much data together is loitered.
        cluster_radius_m:
          type: number
          minimum: 0
          default: 300
          description: Buoys this close to one another (transitively) form one cluster.
    FleetAircraft:
      type: object
      description: |
        One aircraft of a fleet: its launch and recovery points, its usable battery and,
        when it is another airframe, its own parameters over the scenario's.
      required: [id, start, battery_J]
      additionalProperties: false
      properties:
        id:
          type: string
          minLength: 1
          description: Unique in the fleet; `?uav=` of the result routes names it.
        start:
          $ref: '#/components/schemas/Position'
        end:
          $ref: '#/components/schemas/Position'
          description: Where it is recovered; its `start` when absent.
        battery_J:
          type: number
          exclusiveMinimum: 0
          description: Usable propulsion energy, J; its tour must fit it.
        params:
          $ref: '#/components/schemas/Parameters'
          description: Overrides of the scenario's `params` for this airframe (`battery_J` may
            stand here instead).
    FleetMission:
      type: object
      description: |
        Several aircraft share the buoys (issue 26): each buoy's data is collected by exactly
        one of them, each flies a tour (as `TourMission`) within its battery, and the fleet's
        total energy, or the time until the last one is home, is least.
      required: [type, uavs]
      additionalProperties: false
      properties:
        type:
          type: string
          const: fleet
        uavs:
          type: array
          minItems: 1
          items:
            $ref: '#/components/schemas/FleetAircraft'
        objective:
          type: string
          enum: [energy, makespan]
          default: energy
          description: The fleet's total energy, or the time until the last aircraft is home.
        loiter_bits:
          type: number
          exclusiveMinimum: 0
          default: 1000000000
          description: As a tour's, for every aircraft's tour.
        cluster_radius_m:
          type: number
          minimum: 0
          default: 300
          description: As a tour's, for every aircraft's tour.
    Mission:
      oneOf:
        - $ref: '#/components/schemas/TransitMission'
        - $ref: '#/components/schemas/CyclicalMission'
        - $ref: '#/components/schemas/TourMission'
        - $ref: '#/components/schemas/FleetMission'
    Parameters:
      type: object
      description: |
        The paper's parameters; each has a default (docs/model.md, "Defaults") and a range a
        real aircraft and radio can have (docs/model.md, "Parameter ranges"): a value outside
        it is `422` naming the field and the range, and so is `v_stall` not below `v_max`.
      additionalProperties: false
      properties:
        altitude_m:
          type: number
          description: 'Flight altitude, m.'
          minimum: 1
          maximum: 20000
        bandwidth_hz:
          type: number
          description: 'Channel bandwidth B, Hz.'
          minimum: 1000
          maximum: 10000000000
        snr_ref_db:
          type: number
          description: 'Reference SNR (at 1 m), dB.'
          minimum: -50
          maximum: 150
        v_max:
          type: number
          description: 'Largest airspeed, m/s.'
          minimum: 5
          maximum: 350
        v_stall:
          type: number
          description: 'Smallest airspeed (stall), m/s; below `v_max`.'
          minimum: 1
          maximum: 100
        a_max:
          type: number
          description: 'Largest acceleration, m/s².'
          minimum: 0.5
          maximum: 100
        A:
          type: number
          description: 'Parasitic-power coefficient (A v³ is watts), kg/m.'
          minimum: 0.000001
          maximum: 10
        C:
          type: number
          description: 'Induced-power coefficient (C / v is watts), kg·m³/s⁴.'
          minimum: 0.01
          maximum: 10000000000
        g:
          type: number
          description: 'Gravity, m/s² (the Earth''s).'
          minimum: 9.7
          maximum: 9.9
        mass_kg:
          type: number
          description: 'Mass, kg.'
          minimum: 0.1
          maximum: 1000000
        slot_s:
          type: number
          description: 'Nominal slot length, s.'
          minimum: 0.01
          maximum: 10
        battery_J:
          type: number
          description: >-
            Usable propulsion energy, J; no default (unknown when absent). With it, a flight
            of the plan's `risk` that needs more fails, counted in `probability.battery`.
            Echoed in the plan's `params` only when given.
          exclusiveMinimum: 0
          examples: [500000]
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
        max_slots:
          type: integer
          minimum: 2
          default: 20000
          description: >-
            The longest time grid any phase of the solve builds (initial pattern laps
            included). At most the server's --max-slots, which the server makes explicit.
        risk:
          $ref: '#/components/schemas/RiskOptions'
    RiskOptions:
      type: object
      description: How a plan's risk is measured, with `wind.uncertainty` (issue 24).
      additionalProperties: false
      properties:
        samples:
          type: integer
          minimum: 1
          maximum: 1000000
          default: 1000
          description: >-
            Seeded draws of the wind, each one flight of the plan. At most the server's
            --max-risk-samples (100 000 by default; a server whose limit is below 1000 makes
            its limit the default, explicit in the scenario).
        seed:
          type: integer
          minimum: 0
          maximum: 9007199254740991
          default: 1
          description: >-
            Of the draws: the same seed gives the same risk every time. At most 2^53 - 1,
            the largest integer every JSON reader holds exactly; a larger one is `422`, not
            rounded to another seed.
        max_probability:
          type: number
          exclusiveMinimum: 0
          exclusiveMaximum: 1
          description: >-
            epsilon: the solver returns the plan of least expected energy whose
            `risk.probability.any` is at most this. Needs `wind.uncertainty` (else `422`
            here: there is no risk to bound). The plan is made with margins (each buoy's data
            by its own factor, the least airspeed, a_max), chosen on in-sample draws of
            `seed` by sampling and discarding; its `message` names them. Its `risk` comes
            from `samples` fresh draws of another seed (`out_of_sample: true`). Status
            `feasible` when that risk is at most epsilon; `failed` when no plan met it
            within 10 times the nominal solve's time, with the best risk found. See
            docs/model.md.
          examples: [0.01]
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
        start_time:
          $ref: '#/components/schemas/StartTime'
    StartTime:
      type: string
      format: date-time
      pattern: '^\d{4}-\d{2}-\d{2}[Tt]\d{2}:\d{2}:\d{2}(\.\d{1,9})?[Zz]$'
      description: >-
        When the flight begins (its t = 0), RFC 3339 in UTC (ending in Z), to the
        millisecond; a bad one is 422 at /start_time. The solver ignores it; the plan echoes
        it (as 2026-12-21T09:30:00.000Z), and the formats give clock times with it: the
        SVG's time axis in UTC, the CSV's `time_utc`, each GeoJSON leg's `start_time` and
        `end_time`, each KML leg's `TimeSpan`. The mission must end by
        9999-12-31T23:59:59Z, the last time RFC 3339 writes: a fixed-duration transit that
        would end later is 422 at /start_time, and so is any format with clock times of a
        plan that does.
      examples: ['2026-12-21T09:30:00Z']

    # ----------------------------------------------------------------- replan
    ReplanRequest:
      type: object
      description: The aircraft's state and the measured wind (api/replan_json.h).
      required: [state, wind]
      additionalProperties: false
      properties:
        state:
          $ref: '#/components/schemas/AircraftState'
        wind:
          $ref: '#/components/schemas/MeasuredWind'
        deadline_ms:
          type: number
          exclusiveMinimum: 0
          maximum: 60000
          default: 100
          description: The answer comes within this many ms of the request's arrival; past
            it, the best plan so far, with `replan.deadline_reached`.
    AircraftState:
      type: object
      required: [position, velocity, lap, collected_bits]
      additionalProperties: false
      description: Give `time_s` or `time`, not both.
      properties:
        position:
          $ref: '#/components/schemas/Position'
        velocity:
          $ref: '#/components/schemas/Vec2'
        time_s:
          type: number
          minimum: 0
          description: Seconds since the mission began (the plan's t = 0).
        time:
          $ref: '#/components/schemas/StartTime'
        lap:
          type: integer
          minimum: 0
          description: The lap being flown, 1..laps (0 the entry leg).
        collected_bits:
          type: array
          description: The bits each buoy has sent so far, one per buoy, in the scenario's order.
          items:
            type: number
            minimum: 0
    MeasuredWind:
      description: The wind measured in flight (see the operation for the MAVLink conventions).
      oneOf:
        - type: object
          required: [velocity]
          additionalProperties: false
          properties:
            velocity:
              $ref: '#/components/schemas/Vec2'
        - type: object
          description: ArduPilot's WIND (ardupilotmega.xml, 168).
          required: [mavlink, direction_deg, speed]
          additionalProperties: false
          properties:
            mavlink:
              const: WIND
            direction_deg:
              type: number
              minimum: -180
              maximum: 360
              description: Where the wind comes from, degrees clockwise from north.
            speed:
              type: number
              minimum: 0
        - type: object
          description: PX4's WIND_COV (common.xml, 231).
          required: [mavlink, wind_x, wind_y]
          additionalProperties: false
          properties:
            mavlink:
              const: WIND_COV
            wind_x:
              type: number
              description: North, m/s, where the air moves to.
            wind_y:
              type: number
              description: East, m/s.
            var_horiz:
              type: number
              minimum: 0
              description: variance_north + variance_east, (m/s)^2, as PX4 fills it.
    ReplanAnswer:
      description: A plan document of the rest of the mission, and what the replan did.
      allOf:
        - $ref: '#/components/schemas/Plan'
        - type: object
          required: [replan]
          properties:
            replan:
              $ref: '#/components/schemas/ReplanRecord'
    ReplanRecord:
      type: object
      required: [from_time_s, lap, laps_left, time_scale, wind_reserve_mps, wind, deadline_ms,
        elapsed_ms, deadline_reached]
      properties:
        from_time_s:
          type: number
          description: The state's time since the mission began; the rest's t = 0.
        lap:
          type: integer
        laps_left:
          type: integer
          description: Whole laps after the rest of the current one.
        time_scale:
          $ref: '#/components/schemas/NumberOrNull'
          description: Every slot of the rest's laps is this times the plan's.
        wind_reserve_mps:
          type: number
          description: |
            The room the re-timing left for the wind's error, m/s: 2.5 sigma of the
            measurement's error and gusts together (`wind.mavlink` WIND_COV's var_horiz, else
            the scenario's `wind.uncertainty`), or half, a quarter or none of it when no
            re-timing leaves that much; 0 without an uncertainty (docs/model.md).
        wind:
          $ref: '#/components/schemas/Vec2'
        deadline_ms:
          type: number
        elapsed_ms:
          $ref: '#/components/schemas/NumberOrNull'
        deadline_reached:
          type: boolean
          description: The risk of the rest was cut short or left out by the deadline.

    # ----------------------------------------------------------------- plan
    NumberOrNull:
      type: [number, 'null']
      description: null when the figure does not exist (see where it is used).
    Probability:
      type: object
      description: A probability measured by the draws, with its 95 % Wilson score interval.
      required: [value, ci95]
      properties:
        value:
          type: number
          minimum: 0
          maximum: 1
        ci95:
          type: array
          description: '[low, high].'
          items:
            type: number
            minimum: 0
            maximum: 1
          minItems: 2
          maxItems: 2
    Spread:
      type: object
      description: A figure's distribution over the draws.
      required: [mean, p50, p95, max]
      properties:
        mean:
          $ref: '#/components/schemas/NumberOrNull'
        p50:
          $ref: '#/components/schemas/NumberOrNull'
        p95:
          $ref: '#/components/schemas/NumberOrNull'
        max:
          $ref: '#/components/schemas/NumberOrNull'
    Risk:
      type: object
      description: |
        The risk that the plan fails as flown (issue 24), from `samples` seeded draws of
        `wind.uncertainty`, each flown by the flown simulator. A flight fails by a data
        shortfall (some buoy short by more than 1e-4 of its data), an envelope breach
        (airspeed below `v_stall` or above `v_max`, acceleration above `a_max`, or a path
        the wind does not let it hold) or a flat battery (only with `params.battery_J`);
        `any` is either. Present on every plan of a scenario with `wind.uncertainty`.
      required: [samples, seed, out_of_sample, probability, energy_J, duration_s,
                 worst_buoy_fraction]
      properties:
        samples:
          type: integer
          minimum: 1
        seed:
          type: integer
          minimum: 0
          description: The seed of these draws.
        out_of_sample:
          type: boolean
          description: >-
            True when the draws use a seed the solver did not plan with (a risk-bounded
            plan's reported risk always does).
        probability:
          type: object
          required: [any, data_shortfall, envelope, battery]
          properties:
            any:
              $ref: '#/components/schemas/Probability'
            data_shortfall:
              $ref: '#/components/schemas/Probability'
            envelope:
              $ref: '#/components/schemas/Probability'
            battery:
              description: null without `params.battery_J`.
              oneOf:
                - $ref: '#/components/schemas/Probability'
                - type: 'null'
        energy_J:
          $ref: '#/components/schemas/Spread'
          description: The mission's energy as flown, J.
        duration_s:
          $ref: '#/components/schemas/Spread'
          description: The mission's duration as flown, s.
        worst_buoy_fraction:
          type: object
          description: The worst-served buoy's collected share of its data, per flight.
          required: [p5, min]
          properties:
            p5:
              $ref: '#/components/schemas/NumberOrNull'
            min:
              $ref: '#/components/schemas/NumberOrNull'
      examples:
        - samples: 1000
          seed: 1
          out_of_sample: false
          probability:
            any: {value: 0.412, ci95: [0.382, 0.443]}
            data_shortfall: {value: 0.405, ci95: [0.375, 0.436]}
            envelope: {value: 0.021, ci95: [0.014, 0.032]}
            battery: null
          energy_J: {mean: 85120.4, p50: 84990.1, p95: 87702.9, max: 90311.0}
          duration_s: {mean: 614.2, p50: 613.8, p95: 626.5, max: 641.0}
          worst_buoy_fraction: {p5: 0.962, min: 0.931}
    PlanStatus:
      type: string
      enum: [optimal, feasible, infeasible, time_limit, cancelled, failed]
      description: |
        `infeasible` only with `infeasibility`, the bound that proves no plan exists;
        `failed`: the solver found no feasible plan, but nothing proves there is none.
    TrajectoryPoint:
      type: object
      description: |
        Point n of a flight (or of one lap), at t = n * slot_s; in a tour, whose legs have
        slots of their own, slot n lasts from this point's t to the next's.
      required: [t, x, y, vx, vy, ax, ay]
      properties:
        t:
          type: number
          description: Seconds from the start of the flight or lap.
        x:
          type: number
          description: Metres east of the local frame's origin.
        y:
          type: number
          description: Metres north.
        vx:
          type: number
          description: Ground velocity east, m/s.
        vy:
          type: number
          description: Ground velocity north, m/s.
        ax:
          type: number
          description: Acceleration east over slot n, m/s²; 0 at the last point (it starts no slot).
        ay:
          type: number
          description: Acceleration north over slot n, m/s²; 0 at the last point.
    Trajectory:
      type: array
      description: Points n = 0..N+1; finite numbers only; [] when there is no trajectory.
      items:
        $ref: '#/components/schemas/TrajectoryPoint'
    Schedule:
      type: array
      description: |
        One row per slot n = 0..N, one entry per buoy: the seconds of the slot given to that
        buoy (TDMA). [] when there is no trajectory.
      items:
        type: array
        items:
          type: number
    Violations:
      type: object
      description: The worst violation of every constraint, in the unit its name ends with.
      required: [position_dynamics_m, velocity_dynamics_mps, min_airspeed_mps, max_airspeed_mps,
                 max_acceleration_mps2, tdma_s, negative_tau_s, throughput_bits,
                 throughput_relative, boundary_m, boundary_mps, worst_scaled, feasible]
      properties:
        position_dynamics_m:
          type: number
        velocity_dynamics_mps:
          type: number
        min_airspeed_mps:
          type: number
        max_airspeed_mps:
          type: number
        max_acceleration_mps2:
          type: number
        tdma_s:
          type: number
        negative_tau_s:
          type: number
        throughput_bits:
          type: number
        throughput_relative:
          type: number
          description: The data shortfall as a fraction of the buoy's data (no unit).
        boundary_m:
          type: number
        boundary_mps:
          type: number
        worst_scaled:
          type: number
          description: The largest violation divided by its tolerance; feasible when at most 1.
        feasible:
          type: boolean
    LapFigures:
      type: object
      description: |
        One lap's figures (the trajectory of a cyclical plan is one lap). Energy, lower
        bound and duration are null when the plan has no trajectory (nothing to fly).
      required: [energy_J, collected_bits, lower_bound_J, duration_s]
      properties:
        energy_J:
          $ref: '#/components/schemas/NumberOrNull'
          description: Exact energy of one lap, J.
        collected_bits:
          type: array
          description: Bits collected in one lap, per buoy in the scenario's order.
          items:
            type: number
        lower_bound_J:
          $ref: '#/components/schemas/NumberOrNull'
          description: The lower bound of one lap's energy, J.
        duration_s:
          $ref: '#/components/schemas/NumberOrNull'
          description: One lap's duration (the period), s.
    Evaluation:
      type: object
      description: |
        The one evaluator's verdict on a plan. `energy_J`, `collected_bits`, `violations`,
        `lower_bound_J`, `duration_s` and `feasible` are the whole mission's: a cyclical
        plan's entry leg plus `laps` times its lap (its trajectory), each violation the worst
        of either. With `laps` > 1, `lap` holds one lap's figures; with an entry leg, `entry`
        holds its own verdict.
      required: [energy_J, collected_bits, violations, lower_bound_J, duration_s, feasible]
      properties:
        energy_J:
          type: number
          description: Exact energy, J (sum over slots of |P| times the slot).
        collected_bits:
          type: array
          description: Bits collected per buoy, in the scenario's order.
          items:
            type: number
        violations:
          $ref: '#/components/schemas/Violations'
        lower_bound_J:
          type: number
          description: P_min times the duration plus the kinetic-energy change, J.
        duration_s:
          type: number
          description: s.
        feasible:
          type: boolean
        laps:
          type: integer
          minimum: 2
          description: The laps of the mission, when more than one.
        lap:
          $ref: '#/components/schemas/LapFigures'
        entry:
          $ref: '#/components/schemas/EntryVerdict'
        risk:
          $ref: '#/components/schemas/Risk'
        fleet:
          type: array
          description: |
            A fleet's plan, aircraft by aircraft; the totals above are the fleet's (energies
            summed, each buoy's bits from its aircraft, the makespan as the duration), feasible
            when every aircraft's tour is and fits its battery and every buoy's data is in.
          items:
            type: object
            required: [uav, battery_J, within_battery, evaluation]
            properties:
              uav:
                type: string
              battery_J:
                type: number
              within_battery:
                type: boolean
              evaluation:
                description: Its tour's verdict (an Evaluation); null when it flies nothing.
                type: [object, 'null']
    EntryVerdict:
      type: object
      description: The entry leg's own verdict, against its start, end and end velocity.
      required: [energy_J, collected_bits, violations, lower_bound_J, duration_s, feasible]
      properties:
        energy_J:
          type: number
          description: J.
        collected_bits:
          type: array
          description: Bits collected on the way, per buoy in the scenario's order.
          items:
            type: number
        violations:
          $ref: '#/components/schemas/Violations'
        lower_bound_J:
          type: number
          description: J.
        duration_s:
          type: number
          description: s.
        feasible:
          type: boolean
    PlanInput:
      oneOf:
        - $ref: '#/components/schemas/FlightPlanInput'
        - $ref: '#/components/schemas/FleetPlanInput'
    FleetPlanInput:
      type: object
      description: |
        A fleet scenario's plan: each aircraft's tour plan, judged against that aircraft's
        own tour (its buoys, airframe, start and end); the verdict's totals are the fleet's.
      required: [fleet]
      properties:
        fleet:
          type: array
          items:
            type: object
            required: [uav, buoys]
            properties:
              uav:
                type: string
                description: One of the mission's `uavs`.
              buoys:
                type: array
                description: The ids of the buoys it collects.
                items:
                  type: string
              plan:
                description: Its tour plan (a FlightPlanInput), or null when it flies nothing.
                type: [object, 'null']
    FlightPlanInput:
      type: object
      description: |
        What the evaluator reads of a plan; other members are ignored. A cyclical plan's
        `entry` is checked too: it must fly from the mission's `start` to the lap's first
        point, arriving with its first velocity (a plan that needs one and has none misses
        the start by the whole leg). The totals add the entry and `laps` times the lap.
      required: [trajectory, schedule]
      properties:
        slot_s:
          type: number
          exclusiveMinimum: 0
          description: |
            The length of every slot, s; point n must then be at t = n * slot_s. Without it
            (a tour's plan) the slots vary: slot n lasts from point n's t to point n+1's,
            and every t must exceed the one before.
        laps:
          type: integer
          minimum: 1
          description: A cyclical plan's trajectory is one lap of `laps`.
        trajectory:
          $ref: '#/components/schemas/PlanInputTrajectory'
        schedule:
          $ref: '#/components/schemas/PlanInputSchedule'
        entry:
          type: object
          description: |
            A cyclical plan's entry leg, with a slot of its own; without `slot_s` its slots
            vary and its points' `t` give them (a replan's rest of the current lap joins the
            lap in slots of their own).
          required: [trajectory, schedule]
          properties:
            slot_s:
              type: number
              exclusiveMinimum: 0
              description: s, when the entry's slots are all alike.
            trajectory:
              $ref: '#/components/schemas/PlanInputTrajectory'
            schedule:
              $ref: '#/components/schemas/PlanInputSchedule'
    PlanInputTrajectory:
      type: array
      minItems: 2
      items:
        type: object
        required: [t, x, y, vx, vy]
        additionalProperties: false
        properties:
          t:
            type: number
            description: s.
          x:
            type: number
            description: m.
          y:
            type: number
            description: m.
          vx:
            type: number
            description: m/s.
          vy:
            type: number
            description: m/s.
          ax:
            type: number
            description: m/s².
          ay:
            type: number
            description: m/s².
    PlanInputSchedule:
      type: array
      items:
        type: array
        items:
          type: number
          description: s.
    EvaluateRequest:
      type: object
      required: [scenario, plan]
      additionalProperties: false
      properties:
        scenario:
          $ref: '#/components/schemas/Scenario'
        plan:
          $ref: '#/components/schemas/PlanInput'
    PlanBuoy:
      type: object
      required: [id, position, data_bits]
      properties:
        id:
          type: string
        position:
          $ref: '#/components/schemas/Vec2'
        data_bits:
          type: number
          description: Bits to collect (per lap for a cyclical plan's lap), bits.
    LapShape:
      type: object
      description: A lap pattern (Algorithm 2 of the paper).
      required: [pattern, loops, radius_m, center]
      properties:
        pattern:
          type: string
          enum: [circle, eight, loops]
        loops:
          type: integer
          minimum: 1
          description: Circles per lap.
        radius_m:
          type: number
          description: m.
        center:
          $ref: '#/components/schemas/Vec2'
        orientation_deg:
          type: number
          description: An 8-shape's axis, degrees anticlockwise from east.
    SweepRow:
      type: object
      description: One (laps, pattern) tried by the laps sweep.
      required: [laps, pattern, loops, initial_energy_J, energy_J]
      properties:
        laps:
          type: integer
        pattern:
          type: string
          enum: [circle, eight, loops]
        loops:
          type: integer
        initial_energy_J:
          type: number
          description: The mission's energy with the initial pattern lap, J.
        energy_J:
          $ref: '#/components/schemas/NumberOrNull'
          description: >-
            The mission's energy of the refined lap, J; null when not refined at the nominal
            slot (a search over M ranks its candidates on a grid of twice the slot).
    EntryLeg:
      type: object
      description: |
        A cyclical plan's flight from the mission's `start` to its lap's first point,
        arriving with the lap's first velocity: problem (P), refined by the plan's method,
        for energy alone (it owes no data), then scheduled to collect from the buoys on the
        way. Its figures are its own; the plan's totals add them to the laps'.
      required: [trajectory, schedule, power_W, energy_J, collected_bits, violations,
                 lower_bound_J, duration_s, feasible]
      properties:
        trajectory:
          $ref: '#/components/schemas/Trajectory'
        slot_s:
          type: number
          description: |
            s, when the entry's slots are all alike. A replan's entry (the rest of the
            current lap) joins the lap in slots of their own and has none: its points' `t`
            give every slot's length.
        schedule:
          type: array
          description: One row per slot of the entry, one entry (seconds) per buoy.
          items:
            type: array
            items:
              type: number
        power_W:
          type: array
          description: The power of every slot of the entry's `trajectory`, W.
          items:
            type: number
        energy_J:
          type: number
          description: J.
        collected_bits:
          type: array
          description: Bits collected on the way, per buoy in the scenario's order.
          items:
            type: number
        violations:
          $ref: '#/components/schemas/Violations'
        lower_bound_J:
          type: number
          description: J.
        duration_s:
          type: number
          description: s.
        feasible:
          type: boolean
    TourLeg:
      type: object
      description: |
        One leg of a tour: the points `first_point` to `last_point` of the plan's
        `trajectory` (its slots, and rows of `schedule` and `power_W`, are `first_point`
        to `last_point` - 1; the last point is the next leg's first), and the leg's own
        evaluation, of one flight of it (`collected_bits` per buoy of its `buoys`). A loiter
        leg is one lap flown `laps` times, all of them in the trajectory: its figures are
        one lap's, `total_energy_J` all of them.
      required: [kind, laps, total_energy_J, slot_s, first_point, last_point, buoys,
                 energy_J, collected_bits, violations, lower_bound_J, duration_s, feasible]
      properties:
        kind:
          type: string
          enum: [transit, loiter]
        laps:
          type: integer
          minimum: 1
        total_energy_J:
          type: number
          description: laps times energy_J, J.
        slot_s:
          type: number
          description: The length of each of the leg's slots, s.
        first_point:
          type: integer
          minimum: 0
          description: The index in the plan's `trajectory` of the leg's first point.
        last_point:
          type: integer
          minimum: 0
          description: |
            The index of its last point: first_point + laps times the slots of one flight
            of the leg.
        buoys:
          type: array
          description: What the leg collects, per flight of it (per lap of a loiter).
          items:
            $ref: '#/components/schemas/PlanBuoy'
        shape:
          $ref: '#/components/schemas/LapShape'
        energy_J:
          type: number
          description: One flight of the leg (one lap of a loiter), J.
        collected_bits:
          type: array
          items:
            type: number
        violations:
          $ref: '#/components/schemas/Violations'
        lower_bound_J:
          type: number
          description: J.
        duration_s:
          type: number
          description: One flight of the leg (one lap of a loiter), s.
        feasible:
          type: boolean
    SolverRecord:
      type: object
      description: One iteration of the solver.
      required: [iteration, objective, infeasibility, energy_J, elapsed_s]
      properties:
        iteration:
          type: integer
        objective:
          $ref: '#/components/schemas/NumberOrNull'
          description: The method's own objective (J); null when it has none.
        infeasibility:
          $ref: '#/components/schemas/NumberOrNull'
          description: Ipopt's primal infeasibility, or the SCA data shortfall (bits); null when unknown.
        energy_J:
          $ref: '#/components/schemas/NumberOrNull'
          description: The iterate's exact energy, J; null when it was not evaluated.
        elapsed_s:
          type: number
          description: s since the solve began.
    FoundPlan:
      description: A plan that meets every constraint.
      allOf:
        - $ref: '#/components/schemas/PlanDocument'
        - type: object
          required: [status, energy_J, duration_s, lower_bound_J]
          properties:
            status:
              type: string
              enum: [optimal, feasible]
            energy_J:
              type: number
              description: The whole mission's exact energy, J.
            duration_s:
              type: number
              description: The whole mission's duration, s.
            lower_bound_J:
              type: number
              description: The whole mission's lower bound, J.
    UnfoundPlan:
      description: |
        No plan met every constraint: proven impossible (`infeasible`, with `infeasibility`),
        not found without a proof (`failed`), or the solver stopped early (`time_limit`,
        `cancelled`) with its best iterate so far; `message` says why. The
        energy, duration and lower bound (the mission's and the lap's) are null, and `slot_s`
        is absent, when there is no trajectory at all: nothing to fly.
      allOf:
        - $ref: '#/components/schemas/PlanDocument'
        - type: object
          required: [status, energy_J, duration_s, lower_bound_J]
          properties:
            status:
              type: string
              enum: [infeasible, time_limit, cancelled, failed]
            energy_J:
              $ref: '#/components/schemas/NumberOrNull'
              description: The whole mission's exact energy, J.
            duration_s:
              $ref: '#/components/schemas/NumberOrNull'
              description: The whole mission's duration, s.
            lower_bound_J:
              $ref: '#/components/schemas/NumberOrNull'
              description: The whole mission's lower bound, J.
    Plan:
      description: |
        The plan document (the solver core's contract, api/plan_json.cpp), by status. Every
        number comes from the one evaluator. `energy_J`, `duration_s`, `collected_bits` and
        `lower_bound_J` are always the whole mission's; a cyclical plan's one lap is its
        `trajectory`, `schedule` and `lap`; a tour's `trajectory` and `schedule` are its
        whole flight, every leg and every lap, and its `legs` say where each leg lies. A
        fleet's `trajectory`, `schedule` and `power_W` are empty: each aircraft's tour plan
        is in its entry of `fleet`, and the totals are theirs (energies summed, each buoy's
        bits from its aircraft, `duration_s` the makespan).
      oneOf:
        - $ref: '#/components/schemas/FoundPlan'
        - $ref: '#/components/schemas/UnfoundPlan'
    PlanDocument:
      type: object
      description: What every plan has, whatever its status. Cyclical plans add `laps`,
        `lap`, `pattern`, `loops`, `orientation_deg`, `initial`, `sweep` and `entry`; tours
        add `legs`; fleets add `fleet`, `objective`, `makespan_s`, `baseline` and `search`.
      required: [message, collected_bits, violations, gap_to_lower_bound, trajectory,
                 schedule, power_W, buoys, benchmark, solver, params, warnings, wind, mission,
                 version]
      properties:
        message:
          type: string
          description: Why, for anything but optimal.
        collected_bits:
          type: array
          description: Bits collected in the whole mission, per buoy in the scenario's order.
          items:
            type: number
        violations:
          $ref: '#/components/schemas/Violations'
        gap_to_lower_bound:
          $ref: '#/components/schemas/NumberOrNull'
          description: energy_J / lower_bound_J - 1 (no unit); null without a positive bound.
        infeasibility:
          type: object
          description: |
            Only with status `infeasible`: the bound every flight of the mission obeys and
            the mission exceeds (`needed` > `limit`). `data_volume`: the buoys' bits against
            the duration times the rate directly above a buoy, in bits; `reach`:
            |end - start - wind * duration| against v_max * duration, in metres. Both widened
            by the evaluator's tolerances. Fleets: `battery_reach`, the least energy to fly
            to a buoy and home against the largest battery, in J; `battery_data`, the buoys'
            bits against what the batteries buy at the best bits per joule, in bits.
          required: [bound, unit, needed, limit]
          properties:
            bound:
              type: string
              enum: [data_volume, reach, battery_reach, battery_data]
            unit:
              type: string
              enum: [bit, m, J]
            needed:
              type: number
            limit:
              type: number
        slot_s:
          type: number
          description: |
            The length of every slot of `trajectory`, s. Absent for a tour: its legs have
            slots of their own (each leg's `slot_s`), and its points' `t` give every slot's.
        trajectory:
          $ref: '#/components/schemas/Trajectory'
        schedule:
          $ref: '#/components/schemas/Schedule'
        power_W:
          type: array
          description: The power of every slot of `trajectory`, W.
          items:
            type: number
        buoys:
          type: array
          items:
            $ref: '#/components/schemas/PlanBuoy'
        benchmark:
          type: object
          description: The paper's baseline, a straight line at the best constant airspeed (0s
            when it cannot collect the data; `message` says why).
          required: [feasible, energy_J, airspeed, ground_speed, duration_s, capacity_bits,
                     message]
          properties:
            feasible:
              type: boolean
            energy_J:
              type: number
              description: J.
            airspeed:
              type: number
              description: m/s.
            ground_speed:
              type: number
              description: m/s.
            duration_s:
              type: number
              description: s.
            capacity_bits:
              type: number
              description: The most the straight line can collect, bits.
            message:
              type: string
        solver:
          type: object
          description: The run, with the raw Ipopt detail.
          required: [method, termination, message, raw_status, iterations, inner_iterations,
                     ipopt_solves, wall_s, energy_history, records]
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
              type: number
              description: s.
            energy_history:
              type: array
              description: The exact energy after each outer iteration, J (null when unknown).
              items:
                $ref: '#/components/schemas/NumberOrNull'
            records:
              type: array
              items:
                $ref: '#/components/schemas/SolverRecord'
        params:
          type: object
          description: The effective parameters, defaults applied (same names and units as the
            input's `Parameters`).
          additionalProperties:
            type: number
        warnings:
          type: array
          description: Parameters a real airframe cannot fly (stall below 8 m/s, limit above
            50 m/s); the plan is made with them all the same.
          items:
            type: string
        wind:
          type: object
          description: The scenario's wind; its uncertainty as the input gives it (`std_mps`
            as [east, north], or `samples`), so that it reads back the same.
          required: [velocity]
          properties:
            velocity:
              $ref: '#/components/schemas/Vec2'
            uncertainty:
              $ref: '#/components/schemas/WindUncertainty'
        risk:
          $ref: '#/components/schemas/Risk'
        mission:
          type: object
          description: The mission as solved, positions in metres.
          required: [type]
          properties:
            type:
              type: string
              enum: [transit, cyclical, tour, fleet]
        origin:
          $ref: '#/components/schemas/LatLon'
        start_time:
          $ref: '#/components/schemas/StartTime'
        version:
          type: string
        laps:
          type: integer
          minimum: 1
          description: Cyclical; the laps flown (M).
        lap:
          $ref: '#/components/schemas/LapFigures'
        pattern:
          type: string
          enum: [circle, eight, loops]
          description: Cyclical; the pattern the lap was refined from.
        loops:
          type: integer
          minimum: 1
          description: Cyclical; circles per lap of that pattern.
        orientation_deg:
          type: number
          description: Cyclical 8-shape; its axis, degrees anticlockwise from east.
        initial:
          type: object
          description: Cyclical; the pattern lap before refinement (Algorithm 2).
          required: [shape, period_s, energy_J, total_energy_J]
          properties:
            shape:
              $ref: '#/components/schemas/LapShape'
            period_s:
              type: number
              description: One initial lap, s.
            energy_J:
              type: number
              description: One initial lap, J.
            total_energy_J:
              type: number
              description: laps times one initial lap, J.
        sweep:
          type: array
          description: Cyclical with `laps` searched; every (laps, pattern) tried.
          items:
            $ref: '#/components/schemas/SweepRow'
        entry:
          $ref: '#/components/schemas/EntryLeg'
        legs:
          type: array
          description: Tour; the legs in flight order.
          items:
            $ref: '#/components/schemas/TourLeg'
        fleet:
          type: array
          description: Fleet; every aircraft's part, in the mission's order of `uavs`.
          items:
            $ref: '#/components/schemas/FleetPart'
        objective:
          type: string
          enum: [energy, makespan]
          description: Fleet; what the assignment made least.
        makespan_s:
          $ref: '#/components/schemas/NumberOrNull'
          description: Fleet; the longest aircraft's tour, s (the plan's `duration_s`).
        baseline:
          type: object
          description: |
            Fleet; the baseline every search starts from (buoys clustered by position into as
            many groups as aircraft, each to the nearest launch point), priced by the same
            exact tour solves, and the plan's gain over it (1 - plan / baseline). All null
            when the baseline does not fit the batteries.
          required: [energy_J, makespan_s, energy_gain, makespan_gain]
          properties:
            energy_J:
              $ref: '#/components/schemas/NumberOrNull'
              description: J.
            makespan_s:
              $ref: '#/components/schemas/NumberOrNull'
              description: s.
            energy_gain:
              $ref: '#/components/schemas/NumberOrNull'
              description: Fraction of the baseline's energy saved (no unit).
            makespan_gain:
              $ref: '#/components/schemas/NumberOrNull'
              description: Fraction of the baseline's makespan saved (no unit).
        search:
          type: object
          description: Fleet; how much the assignment search priced.
          required: [assignments_priced, tours_solved]
          properties:
            assignments_priced:
              type: integer
              minimum: 0
              description: Candidate assignments whose every tour was solved.
            tours_solved:
              type: integer
              minimum: 0
              description: Distinct tours (aircraft and buoys) solved.
    FleetPart:
      type: object
      description: |
        One aircraft of a fleet plan: the buoys it serves in visiting order and its tour plan
        document (a `Plan` of mission type `tour`, positions in metres; `?uav=` of the result
        routes gives it with the fleet's `origin` and `start_time`), or, with nothing to do,
        a null `plan`, 0 energy and a `message` saying so.
      required: [uav, buoys, battery_J, energy_J, duration_s, within_battery, plan]
      properties:
        uav:
          type: string
        buoys:
          type: array
          description: The ids of the buoys it collects from, in visiting order.
          items:
            type: string
        battery_J:
          type: number
          description: Its usable battery, J.
        energy_J:
          $ref: '#/components/schemas/NumberOrNull'
          description: Its tour's exact energy, J.
        duration_s:
          $ref: '#/components/schemas/NumberOrNull'
          description: Its tour's duration, s.
        within_battery:
          type: boolean
          description: Its energy is at most its battery.
        battery_used:
          $ref: '#/components/schemas/NumberOrNull'
          description: energy_J / battery_J (no unit); absent when it has nothing to do.
        message:
          type: string
          description: Only when it has nothing to do; why.
        plan:
          oneOf:
            - $ref: '#/components/schemas/Plan'
            - type: 'null'
    GeoJsonPosition:
      type: array
      description: '[longitude, latitude], WGS84 degrees.'
      minItems: 2
      maxItems: 2
      items:
        type: number
    GeoJsonLegFeature:
      type: object
      description: A leg or lap as a LineString, with its own figures.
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
              const: LineString
            coordinates:
              type: array
              items:
                $ref: '#/components/schemas/GeoJsonPosition'
        properties:
          type: object
          required: [status, kind, leg, laps, energy_J, duration_s, lap_energy_J,
                     lap_duration_s]
          properties:
            status:
              $ref: '#/components/schemas/PlanStatus'
            kind:
              type: string
              description: flight, entry, lap, transit or loiter.
            leg:
              type: integer
              description: Index in flight order.
            laps:
              type: integer
            energy_J:
              $ref: '#/components/schemas/NumberOrNull'
              description: The leg's energy, all its laps, J.
            duration_s:
              $ref: '#/components/schemas/NumberOrNull'
              description: The leg's duration, all its laps, s.
            lap_energy_J:
              $ref: '#/components/schemas/NumberOrNull'
              description: One lap of the leg, J.
            lap_duration_s:
              $ref: '#/components/schemas/NumberOrNull'
              description: One lap of the leg, s.
            start_time:
              type: string
              format: date-time
              description: With the plan's `start_time`, when the leg begins (UTC, RFC 3339).
            end_time:
              type: string
              format: date-time
              description: With the plan's `start_time`, when its last lap ends (UTC).
    GeoJsonBuoyFeature:
      type: object
      description: A buoy as a Point.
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
              const: Point
            coordinates:
              $ref: '#/components/schemas/GeoJsonPosition'
        properties:
          type: object
          required: [kind, id, data_bits, collected_bits]
          properties:
            kind:
              type: string
              const: buoy
            id:
              type: string
            data_bits:
              type: number
              description: bits.
            collected_bits:
              type: number
              description: bits (per lap for a cyclical plan).
            uav:
              type: [string, 'null']
              description: A fleet plan's; the aircraft that serves it (null when none does).
    GeoJsonAircraftFeature:
      type: object
      description: |
        A fleet's aircraft: kind `flight`, its whole ground track as a LineString (each
        loiter's lap once), or kind `idle`, the Point where it stays with nothing to do.
      required: [type, geometry, properties]
      properties:
        type:
          type: string
          const: Feature
        geometry:
          oneOf:
            - type: object
              required: [type, coordinates]
              properties:
                type:
                  type: string
                  const: LineString
                coordinates:
                  type: array
                  items:
                    $ref: '#/components/schemas/GeoJsonPosition'
            - type: object
              required: [type, coordinates]
              properties:
                type:
                  type: string
                  const: Point
                coordinates:
                  $ref: '#/components/schemas/GeoJsonPosition'
        properties:
          type: object
          required: [kind, uav, buoys, energy_J, battery_J, battery_used, within_battery,
                     duration_s]
          properties:
            kind:
              type: string
              enum: [flight, idle]
            uav:
              type: string
            buoys:
              type: array
              description: The buoys it serves, in visiting order.
              items:
                type: string
            energy_J:
              $ref: '#/components/schemas/NumberOrNull'
              description: Its tour's energy, J.
            battery_J:
              $ref: '#/components/schemas/NumberOrNull'
              description: Its battery, J.
            battery_used:
              $ref: '#/components/schemas/NumberOrNull'
              description: energy_J / battery_J (no unit).
            within_battery:
              type: boolean
            duration_s:
              $ref: '#/components/schemas/NumberOrNull'
              description: Its tour's duration, s.
            status:
              $ref: '#/components/schemas/PlanStatus'
              description: Its tour plan's status; absent when it has no tour.
            message:
              type: string
              description: Kind `idle`; why it stays.
            start_time:
              type: string
              format: date-time
              description: With the plan's `start_time`, when it launches (UTC, RFC 3339).
            end_time:
              type: string
              format: date-time
              description: With the plan's `start_time`, when it is home (UTC).
    GeoJsonFeatureCollection:
      type: object
      description: |
        RFC 7946, WGS84 lon/lat; a LineString per leg or lap, a Point per buoy. A fleet plan
        without `?uav=`: a feature per aircraft (`GeoJsonAircraftFeature`), and a Point per
        buoy whose `uav` is the aircraft serving it.
      required: [type, features]
      properties:
        type:
          type: string
          const: FeatureCollection
        features:
          type: array
          items:
            oneOf:
              - $ref: '#/components/schemas/GeoJsonLegFeature'
              - $ref: '#/components/schemas/GeoJsonBuoyFeature'
              - $ref: '#/components/schemas/GeoJsonAircraftFeature'
