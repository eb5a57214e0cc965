// GET /v1/jobs/{id}/events: Server-Sent Events. `state` (the job, on connect and on every
// change of state), `progress` (while running), `done` (the final job; the stream then
// ends) and `heartbeat` (on a quiet stream). A stream holds a server thread, so it never
// blocks longer than one heartbeat interval between writes, ends after a maximum duration
// (EventSource reconnects by itself), ends when the server stops, and the number of open
// streams is capped.
#pragma once

#include <atomic>
#include <string>

#include "service/app/config.h"
#include "service/http/httplib_fwd.h"
#include "service/jobs/job_manager.h"

namespace buoyplan::service {

struct EventStreams {
  const Config& config;
  JobManager& jobs;
  std::atomic<int> open{0};
};

// Answers the request with an event stream for the job; a Last-Event-ID resumes after that
// event. An event's id is the job's version, and the version then "-done" for `done` (the
// final `state` has the same version): a resume after the final state gets `done`, and one
// after `done` is answered 204, which tells an EventSource not to reconnect (the SSE
// standard). Throws ProblemError not-found, too-many-streams.
void serve_events(EventStreams& streams, const std::string& job_id,
                  const std::string& last_event_id, httplib::Response& res);

}  // namespace buoyplan::service
