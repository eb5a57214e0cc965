#include "service/events.h"

#include <httplib.h>

#include <chrono>
#include <memory>

#include "service/job_json.h"
#include "service/problem.h"

namespace buoyplan::service {
namespace {

using Json = nlohmann::json;

std::string event(const char* name, std::uint64_t id, const Json& data) {
  return std::string("event: ") + name + "\nid: " + std::to_string(id) + "\ndata: " +
         data.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n\n";
}

// One open stream: what it has sent so far.
struct Stream {
  EventStreams& owner;
  std::string job_id;
  SteadyClock::time_point closes_at;
  bool started = false;
  std::uint64_t version = 0;
  JobState state = JobState::kQueued;
  std::optional<JobProgress> progress;

  Json job_json(const JobRecord& job) const {
    return job_to_json(job, owner.jobs.queue_position(job.id));
  }

  // One call of httplib's content provider: waits at most one heartbeat interval, writes
  // what changed, ends the stream when the job is done. false aborts the connection.
  bool step(httplib::DataSink& sink) {
    std::string out;
    bool finished = false;
    if (!started) {
      started = true;
      const std::optional<JobRecord> job = owner.jobs.get(job_id);
      if (!job) {
        sink.done();
        return true;
      }
      out = "retry: 2000\n\n" + event("state", job->version, job_json(*job));
      remember(*job);
      if (is_terminal(job->state)) {
        out += event("done", job->version, job_json(*job));
        finished = true;
      }
    } else {
      const auto heartbeat = std::chrono::duration_cast<SteadyClock::duration>(
          std::chrono::duration<double>(owner.config.sse_heartbeat_s));
      const SteadyClock::time_point deadline = std::min(SteadyClock::now() + heartbeat, closes_at);
      const std::optional<JobRecord> job = owner.jobs.wait(job_id, deadline, version);
      if (!job) {  // deleted or expired meanwhile
        finished = true;
      } else if (job->version != version) {
        if (job->state != state)
          out += event("state", job->version, job_json(*job));
        else if (job->progress && !same_progress(*job->progress))
          out += event("progress", job->version, progress_to_json(*job->progress));
        remember(*job);
        if (is_terminal(job->state)) {
          out += event("done", job->version, job_json(*job));
          finished = true;
        }
      } else if (owner.jobs.closed() || SteadyClock::now() >= closes_at) {
        finished = true;  // the client reconnects (retry:) and gets the state afresh
      } else {
        out += "event: heartbeat\ndata: {}\n\n";
      }
    }
    if (!out.empty() && (!sink.is_writable() || !sink.write(out.data(), out.size())))
      return false;  // the client has gone
    if (finished) sink.done();
    return true;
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

}  // namespace

void serve_events(EventStreams& streams, const std::string& job_id, httplib::Response& res) {
  if (!streams.jobs.get(job_id)) throw ProblemError(ProblemCode::kNotFound, "no job " + job_id);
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
      false, 0, JobState::kQueued, std::nullopt});
  res.set_header("Cache-Control", "no-cache");
  res.set_header("X-Accel-Buffering", "no");
  res.set_chunked_content_provider(
      "text/event-stream",
      [stream](std::size_t, httplib::DataSink& sink) { return stream->step(sink); },
      [&streams](bool) { --streams.open; });
}

}  // namespace buoyplan::service
