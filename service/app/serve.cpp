#include "service/app/serve.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <optional>
#include <ostream>
#include <thread>

#include "service/app/config.h"
#include "service/jobs/job_manager.h"
#include "service/app/log.h"
#include "service/store/store_registry.h"
#include "service/app/metrics.h"
#include "service/app/wiring.h"
#include "service/http/server.h"
#include "service/exec/worker_pool.h"

namespace buoyplan::service {
namespace {

// SIGTERM and SIGINT (stop) and SIGHUP (reload --api-keys) are blocked in every thread and
// taken by sigwait in the main thread: no async-signal-safety concerns, and the children get
// them unblocked (child_process.cpp).
sigset_t handled_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGHUP);
  return set;
}

// Waits up to timeout for a signal of handled_signals(); returns it, or 0.
int wait_for_signal(std::chrono::milliseconds timeout) {
  const sigset_t set = handled_signals();
  timespec ts{static_cast<time_t>(timeout.count() / 1000),
              static_cast<long>((timeout.count() % 1000) * 1000000)};
  const int sig = sigtimedwait(&set, nullptr, &ts);
  return sig > 0 ? sig : 0;
}

// Stop accepting, let running jobs finish within the grace period (a second signal cuts
// it short), cancel the rest, stop the workers, then the HTTP server.
void shut_down(const Config& config, JobManager& jobs, WorkerPool& pool, int signal_number) {
  log::info("shutdown_started", {{"signal", signal_number},
                                 {"grace_s", config.shutdown_grace_s},
                                 {"running", jobs.running()},
                                 {"queued", jobs.queue_depth()}});
  jobs.stop_accepting();
  jobs.cancel_queued({kJobErrorShutdown, "cancelled: the server shut down before the job started"});
  const auto deadline =
      SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                               std::chrono::duration<double>(config.shutdown_grace_s));
  while (jobs.running() > 0 && SteadyClock::now() < deadline) {
    if (const int again = wait_for_signal(std::chrono::milliseconds(50));
        again && again != SIGHUP) {
      log::warn("shutdown_hurried", {{"signal", again}});
      break;
    }
  }
  if (jobs.running() > 0) {
    log::info("shutdown_cancelling", {{"running", jobs.running()}});
    jobs.stop_running(StopReason::kShutdown);
  }
  jobs.close();  // workers end after their current child; waits and streams return
  pool.join();
}

// SIGHUP: --api-keys read again. A file that does not load keeps the keys in force (a
// typo must not open the API or lock everyone out); without --api-keys there is nothing
// to reload.
void reload_api_keys(const Config& config, HttpServer* http) {
  if (!http || config.api_keys_file.empty()) {
    log::info("reload_skipped", {{"reason", http ? "no --api-keys" : "a worker has no keys"}});
    return;
  }
  try {
    http->replace_api_keys(ApiKeys::load(config.api_keys_file));
    log::info("api_keys_reloaded", {{"file", config.api_keys_file}});
  } catch (const std::runtime_error& e) {
    log::error("api_keys_reload_failed", {{"file", config.api_keys_file}, {"reason", e.what()}});
  }
}

// serve: HTTP (and workers, unless --workers 0); worker: workers of a shared store only.
enum class Role { kServe, kWorker };

int run_role(Role role, const std::vector<std::string>& args, std::ostream& out,
             std::ostream& err) {
  const char* name = role == Role::kServe ? "serve" : "worker";
  const ConfigResult parsed = parse_config(args, [](const char* n) { return std::getenv(n); });
  if (parsed.help) {
    out << config_help(role == Role::kWorker);
    return 0;
  }
  std::string problem = parsed.error;
  if (problem.empty() && role == Role::kWorker && parsed.config.store == "memory")
    problem = "a worker needs a shared store: --store redis://HOST:PORT";
  if (problem.empty() && role == Role::kWorker && parsed.config.workers == 0)
    problem = "a worker needs --workers >= 1";
  ApiKeys keys;
  if (problem.empty() && !parsed.config.api_keys_file.empty()) {
    try {
      keys = ApiKeys::load(parsed.config.api_keys_file);
    } catch (const std::runtime_error& e) {
      problem = e.what();
    }
  }
  std::unique_ptr<JobStore> store;
  if (problem.empty()) {
    try {
      store = make_store(parsed.config.store, store_options(parsed.config));
    } catch (const std::invalid_argument& e) {
      problem = e.what();
    }
  }
  if (!problem.empty()) {
    err << "error: " << name << ": " << problem << "\nrun 'buoyplan " << name
        << " --help' for the options\n";
    return 2;
  }
  const Config& config = parsed.config;
  log::setup(config.log_format, config.log_level);

  // Before any thread exists, so that every thread inherits the mask.
  const sigset_t signals = handled_signals();
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  ::signal(SIGPIPE, SIG_IGN);  // a client that hangs up must not kill the server

  Metrics metrics;
  const JobManagerOptions job_options = job_manager_options(config);
  JobManager jobs(*store, metrics, job_options.queue_capacity, job_options.retry_after_s,
                  job_options.limits);
  WorkerPool pool(jobs, worker_options(config));
  std::optional<HttpServer> http;
  int port = 0;
  if (role == Role::kServe) {
    http.emplace(config, jobs, pool, metrics, std::move(keys));
    port = http->bind();
    if (port < 0) {
      log::error("listen_failed", {{"host", config.host}, {"port", config.port}});
      err << "error: serve: cannot listen on " << config.host << ":" << config.port
          << " (another process may hold the port, or the address is not on this machine)\n";
      jobs.close();
      return 1;
    }
  }
  pool.start();
  std::atomic<bool> stopping{false};
  std::thread http_thread;
  if (http)
    http_thread = std::thread([&] {
      const bool ok = http->run();
      if (!stopping) {  // the server ended by itself: stop the rest as for a signal
        log::error("server_stopped", {{"ok", ok}});
        kill(getpid(), SIGTERM);
      }
    });
  nlohmann::json fields = {{"workers", pool.size()},
                           {"store", config.store.rfind("memory", 0) == 0 ? "memory" : "redis"},
                           {"pid", static_cast<long>(getpid())}};
  if (http) {
    fields["url"] = "http://" + config.host + ":" + std::to_string(port);
    fields["host"] = config.host;
    fields["port"] = port;
    fields["queue_depth"] = config.queue_depth;
  }
  log::info(http ? "listening" : "worker_started", fields);
  if (const std::string health = store->check_health(); !health.empty())
    log::warn("store_unavailable", {{"reason", health}});

  int sig = 0;
  while (sig == 0 || sig == SIGHUP) {
    if (sig == SIGHUP) reload_api_keys(config, http ? &*http : nullptr);
    sig = wait_for_signal(std::chrono::milliseconds(1000));
  }
  shut_down(config, jobs, pool, sig);
  stopping = true;
  if (http) {
    http->stop();
    http_thread.join();
  }
  log::info("shutdown_complete", {{"signal", sig}});
  return 0;
}

}  // namespace

int run_serve(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return run_role(Role::kServe, args, out, err);
}

int run_worker(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return run_role(Role::kWorker, args, out, err);
}

}  // namespace buoyplan::service
