// GET /v1/jobs/{id}/events: the handler, and the event streams it opens (events.h).
#include "service/http/events.h"

#include <httplib.h>

#include <chrono>
#include <memory>

#include "service/http/handlers/handlers.h"
#include "service/http/http_limits.h"
#include "service/http/params.h"
#include "service/jobs/job_json.h"
#include "service/app/log.h"
#include "service/http/problem.h"

namespace buoyplan::service {
namespace {

using Json = nlohmann::json;

// An event's id: the job's version, and for `done` the version and "-done", so that the
// final `state` and `done` (of one version) have ids of their own and a resume tells them
// apart (events.h).
constexpr const char* kDoneSuffix = "-done";
struct EventId {
  std::uint64_t version = 0;
  bool done = false;
};

std::string event(const char* name, const EventId& id, const Json& data) {
  return std::string("event: ") + name + "\nid: " + std::to_string(id.version) +
         (id.done ? kDoneSuffix : "") +
         "\ndata: " + data.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n\n";
}

// One open stream: what it has sent so far.
struct Stream {
  EventStreams& owner;
  std::string job_id;
  SteadyClock::time_point closes_at;
  std::optional<std::uint64_t> resume_after;  // Last-Event-ID: events up to it were seen
  bool started = false;
  std::uint64_t version = 0;
  std::optional<JobState> state;  // of the last snapshot sent (or seen before a resume)
  std::optional<JobProgress> progress;

  // The events of one snapshot, after the one remembered; true when it is the end.
  bool describe(const JobRecord& job, std::string& out) {
    if (!state || job.state != *state)
      out += event("state", {job.version}, job_to_json(job, owner.jobs));
    else if (job.progress && !same_progress(*job.progress))
      out += event("progress", {job.version}, progress_to_json(*job.progress));
    remember(job);
    if (!is_terminal(job.state)) return false;
    out += done(job);
    return true;
  }
  std::string done(const JobRecord& job) const {
    return event("done", {job.version, true}, job_to_json(job, owner.jobs));
  }

  // The first write: the job as it is, or on a resume every snapshot after Last-Event-ID
  // that the store still has (a shared store keeps them all: no gap, no repeat).
  bool begin(std::string& out, bool& gone) {
    out = "retry: 2000\n\n";
    if (resume_after && *resume_after > 0) {
      const std::vector<JobRecord> seen =
          owner.jobs.changes(job_id, *resume_after - 1, SteadyClock::now());
      std::size_t first = 0;
      if (!seen.empty() && seen[0].version == *resume_after) {
        remember(seen[0]);  // the last event the client has: the final state, then done is due
        if (is_terminal(seen[0].state)) {
          out += done(seen[0]);
          return true;
        }
        first = 1;
      }
      for (std::size_t i = first; i < seen.size(); ++i)
        if (describe(seen[i], out)) return true;
      if (!seen.empty()) return false;
    }
    const std::optional<JobRecord> job = owner.jobs.status(job_id);
    if (!job) {
      gone = true;
      return true;
    }
    state.reset();
    return describe(*job, out);
  }

  // One call of httplib's content provider: waits at most one heartbeat interval, writes
  // what changed, ends the stream when the job is done. false aborts the connection.
  // httplib calls it outside any handler's try: nothing may escape.
  bool step(httplib::DataSink& sink) {
    try {
      return write_next(sink);
    } catch (const std::exception& e) {  // the store is down: the client resumes later
      log::warn("event_stream_cut", {{"job_id", job_id}, {"reason", e.what()}});
      return false;
    }
  }

  bool write_next(httplib::DataSink& sink) {
    std::string out;
    bool finished = false;
    if (!started) {
      started = true;
      bool gone = false;
      finished = begin(out, gone);
      if (gone) {
        sink.done();
        return true;
      }
    } else {
      const auto heartbeat = std::chrono::duration_cast<SteadyClock::duration>(
          std::chrono::duration<double>(owner.config.sse_heartbeat_s));
      const SteadyClock::time_point deadline = std::min(SteadyClock::now() + heartbeat, closes_at);
      const std::vector<JobRecord> changed = wait_for_changes(deadline);
      if (!connection::client_connected()) return false;  // gone: the stream's slot is freed
      for (const JobRecord& job : changed)
        if (describe(job, out)) {
          finished = true;
          break;
        }
      if (changed.empty()) {
        if (!owner.jobs.status(job_id) || owner.jobs.closed() || SteadyClock::now() >= closes_at)
          finished = true;  // gone; or the client reconnects (retry:) and resumes
        else
          out += "event: heartbeat\ndata: {}\n\n";
      }
    }
    if (!out.empty() && (!sink.is_writable() || !sink.write(out.data(), out.size())))
      return false;  // the client has gone
    if (finished) sink.done();
    return true;
  }

  // The snapshots after the last one sent, once there are any (JobManager::wait polls in
  // slices: a client that hangs up is noticed within one, and its stream's slot freed).
  std::vector<JobRecord> wait_for_changes(SteadyClock::time_point deadline) const {
    const std::optional<JobRecord> job =
        owner.jobs.wait(job_id, deadline, version, connection::client_connected);
    if (!job || job->version == version) return {};
    return owner.jobs.changes(job_id, version, SteadyClock::now());
  }

  void remember(const JobRecord& job) {
    version = job.version;
    state = job.state;
    progress = job.progress;
  }
  bool same_progress(const JobProgress& p) const {
    return progress && progress->iteration == p.iteration && progress->phase == p.phase &&
           progress->elapsed_s == p.elapsed_s;
  }
};

std::optional<EventId> parse_event_id(std::string text) {
  EventId id;
  const std::size_t suffix = std::string(kDoneSuffix).size();
  if (text.size() > suffix && text.compare(text.size() - suffix, suffix, kDoneSuffix) == 0) {
    id.done = true;
    text.resize(text.size() - suffix);
  }
  const std::optional<std::uint64_t> version =
      text.size() > 19 ? std::nullopt : parse_digits(text);
  if (!version) return std::nullopt;
  id.version = *version;
  return id;
}

}  // namespace

void serve_events(EventStreams& streams, const std::string& job_id,
                  const std::string& last_event_id, httplib::Response& res) {
  if (!streams.jobs.status(job_id)) throw ProblemError(ProblemCode::kNotFound, "no job " + job_id);
  const std::optional<EventId> resume = parse_event_id(last_event_id);
  if (resume && resume->done) {  // the client saw the end: 204 tells an EventSource to stop
    res.status = 204;
    return;
  }
  if (++streams.open > streams.config.max_sse_streams) {
    --streams.open;
    ProblemError e(ProblemCode::kTooManyStreams,
                   "all " + std::to_string(streams.config.max_sse_streams) +
                       " event streams are open; poll GET /v1/jobs/{id}?wait= instead, or retry");
    e.retry_after_s = streams.config.retry_after_s;
    throw e;
  }
  auto stream = std::make_shared<Stream>(Stream{
      streams, job_id,
      SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                               std::chrono::duration<double>(streams.config.sse_max_duration_s)),
      resume ? std::optional(resume->version) : std::nullopt, false, 0, std::nullopt,
      std::nullopt});
  res.set_header("Cache-Control", "no-cache");
  res.set_header("X-Accel-Buffering", "no");
  res.set_chunked_content_provider(
      "text/event-stream",
      [stream](std::size_t, httplib::DataSink& sink) { return stream->step(sink); },
      [&streams](bool) { --streams.open; });
}

void stream_job_events(HandlerContext& context, const httplib::Request& req,
                       httplib::Response& res, const PathParams& params) {
  find_job(context, params["id"], JobAction::kRead);
  serve_events(context.streams, params["id"], req.get_header_value("Last-Event-ID"), res);
}

}  // namespace buoyplan::service
