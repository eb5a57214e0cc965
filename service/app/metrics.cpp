#include "service/app/metrics.h"

#include <sstream>

#include "solver/number_text.h"

namespace buoyplan::service {
namespace {

// Label values are ours (route templates, states), but escape them as the format requires.
std::string label(const std::string& value) {
  std::string out;
  for (char c : value) {
    if (c == '\\' || c == '"') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out;
}

void header(std::ostringstream& out, const char* name, const char* type, const char* help) {
  out << "# HELP " << name << " " << help << "\n# TYPE " << name << " " << type << "\n";
}

}  // namespace

void Histogram::observe(double seconds) {
  ++count_;
  sum_ += seconds;
  for (std::size_t i = 0; i < bounds_.size(); ++i)
    if (seconds <= bounds_[i]) ++counts_[i];
}

void Histogram::render(std::ostream& out, const char* name) const {
  for (std::size_t i = 0; i < bounds_.size(); ++i)
    out << name << "_bucket{le=\"" << number_text(bounds_[i]) << "\"} " << counts_[i] << "\n";
  out << name << "_bucket{le=\"+Inf\"} " << count_ << "\n";
  out << name << "_sum " << sum_ << "\n";
  out << name << "_count " << count_ << "\n";
}

void Metrics::count_request(const std::string& route, int status) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++requests_[{route, status}];
}

void Metrics::count_submitted(bool from_cache) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++submitted_;
  if (from_cache) ++cache_hits_;
}

void Metrics::count_finished(JobState state, double solve_seconds, bool ran) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++finished_[to_string(state)];
  if (ran) solve_seconds_.observe(solve_seconds);
}

void Metrics::count_replan(double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  replan_seconds_.observe(seconds);
}

void Metrics::count_replan_refused() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++replans_refused_;
}

void Metrics::count_rejected(const std::string& reason) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++rejected_[reason];
}

std::string Metrics::render(const Gauges& g) const {
  std::ostringstream out;
  out.precision(17);
  header(out, "buoyplan_jobs", "gauge", "Jobs in the store by state.");
  for (JobState s : kAllJobStates)
    out << "buoyplan_jobs{state=\"" << to_string(s) << "\"} " << g.jobs.of(s) << "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  // One number each, no labels: written by one loop so that each is one row here.
  const struct {
    const char* name;
    const char* type;
    const char* help;
    std::uint64_t value;
  } singles[] = {
      {"buoyplan_queue_depth", "gauge", "Jobs waiting for a worker.", g.queue_depth},
      {"buoyplan_queue_capacity", "gauge", "Most jobs that may wait for a worker.",
       g.queue_capacity},
      {"buoyplan_workers", "gauge", "Worker slots (solver processes at once).", g.workers},
      {"buoyplan_workers_busy", "gauge", "Workers running a solve now.", g.busy_workers},
      {"buoyplan_sse_streams", "gauge", "Open event streams.", g.sse_streams},
      {"buoyplan_long_polls", "gauge", "Long-polls waiting now.", g.waiters},
      {"buoyplan_shutting_down", "gauge", "1 while the server is shutting down.",
       g.shutting_down ? 1u : 0u},
      {"buoyplan_connections_open", "gauge", "Open client connections.", g.connections.open},
      {"buoyplan_connections_max", "gauge", "Most connections open at once (--max-connections).",
       g.connections_max},
      {"buoyplan_connections_accepted_total", "counter", "Connections accepted.",
       g.connections.accepted},
      {"buoyplan_connections_refused_total", "counter",
       "Connections refused at the cap with no idle one to close (503).", g.connections.refused},
      {"buoyplan_connections_timed_out_total", "counter",
       "Connections cut by the header or body deadline.", g.connections.timed_out},
      {"buoyplan_connections_idle_closed_total", "counter",
       "Idle keep-alive connections closed to make room at the cap.", g.connections.idle_closed},
      {"buoyplan_jobs_submitted_total", "counter", "Jobs accepted.", submitted_},
      {"buoyplan_jobs_cache_hits_total", "counter", "Jobs answered from the result cache.",
       cache_hits_},
      {"buoyplan_replans_refused_total", "counter",
       "Replans refused 503 replan-busy (--max-replans were running).", replans_refused_},
  };
  for (const auto& single : singles) {
    header(out, single.name, single.type, single.help);
    out << single.name << " " << single.value << "\n";
  }
  header(out, "buoyplan_jobs_finished_total", "counter", "Jobs that reached a terminal state.");
  for (JobState s : kAllJobStates) {
    if (!is_terminal(s)) continue;
    const auto it = finished_.find(to_string(s));
    out << "buoyplan_jobs_finished_total{state=\"" << to_string(s) << "\"} "
        << (it == finished_.end() ? 0 : it->second) << "\n";
  }
  header(out, "buoyplan_jobs_rejected_total", "counter", "Job submissions refused, by reason.");
  for (const auto& [reason, n] : rejected_)
    out << "buoyplan_jobs_rejected_total{reason=\"" << label(reason) << "\"} " << n << "\n";

  header(out, "buoyplan_solve_duration_seconds", "histogram",
         "Wall-clock seconds of worker processes, from start to exit.");
  solve_seconds_.render(out, "buoyplan_solve_duration_seconds");
  header(out, "buoyplan_replan_duration_seconds", "histogram",
         "Seconds of answered replans, from the request's arrival to the answer.");
  replan_seconds_.render(out, "buoyplan_replan_duration_seconds");

  header(out, "buoyplan_http_requests_total", "counter", "HTTP requests by route and status.");
  for (const auto& [key, n] : requests_)
    out << "buoyplan_http_requests_total{route=\"" << label(key.first) << "\",code=\"" << key.second
        << "\"} " << n << "\n";
  return out.str();
}

}  // namespace buoyplan::service
