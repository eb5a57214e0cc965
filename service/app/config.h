// The service's configuration: every limit is here, with its default, and can be set by a
// flag (--queue-depth 64) or an environment variable (BUOYPLAN_QUEUE_DEPTH=64); a flag wins.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace buoyplan::service {

enum class LogFormat { kPlain, kJson };

struct Config {
  // Where to listen. The default is loopback only; a container sets 0.0.0.0.
  std::string host = "127.0.0.1";
  int port = 8080;  // 0 picks a free port (logged)

  // Capacity.
  int workers = -1;  // solver processes at once; -1 = the number of cores; 0 = API only
  // Connections open at once, each served by its own thread (long-polls and streams hold
  // one each). At the cap, an idle keep-alive is closed to make room; else 503.
  int max_connections = 512;
  int listen_backlog = 1024;     // connections the kernel holds before they are accepted
  double header_timeout_s = 10;  // to read a request's headers (slow clients are cut)
  double body_timeout_s = 15;    // to read a request's body, after its headers
  // An idle keep-alive connection is closed after this. Longer than clients' own idle
  // timeout (Node: 5 s), or a client may reuse a connection as it closes; shutdown waits
  // up to this for idle connections.
  int keep_alive_s = 10;
  int queue_depth = 64;        // jobs waiting for a worker; more are answered 503
  int store_capacity = 10000;  // jobs remembered (finished ones are evicted oldest first)
  int result_cache = 256;      // identical scenarios answered from a finished job; 0 = off
  double result_ttl_s = 3600;  // a finished job is forgotten this long after it ended

  // Where jobs live: "memory" (this process only) or a Redis server shared by replicas and
  // workers: redis://HOST:PORT[/DB] or unix:///PATH[?db=DB].
  std::string store = "memory";
  double lease_s = 10;   // a worker silent this long loses its job (<= 15 by default)
  int max_attempts = 3;  // takes of one job before it fails worker_lost
  std::size_t max_job_bytes = 4 << 20;  // stored scenario (413) and result (the job fails)
  // Bytes of every job's texts the memory store holds; finished jobs are evicted oldest
  // first to make room, and past it (unfinished jobs alone) POST answers 507.
  std::size_t max_store_bytes = 64 << 20;

  // Limits on a request.
  std::size_t max_body_bytes = 1 << 20;
  int max_buoys = 100;
  int max_slots = 20000;              // time slots of a flight (duration / slot_s)
  int max_laps = 50;                  // laps of a cyclical mission
  std::size_t max_string_chars = 64;  // any string of a scenario (buoy ids), and its keys
  double job_time_limit_s = 600;      // wall clock of one solve; the worker is then stopped
  double kill_grace_s = 2;            // SIGTERM, then SIGKILL this much later
  // Address space of one solver process (RLIMIT_AS): past it the job fails memory_limit,
  // and admission refuses a scenario whose estimated memory exceeds it.
  std::size_t job_memory_limit_bytes = std::size_t{2} << 30;
  // Values and keys of a POST /v1/jobs body, counted before it is parsed; 0: 16 per
  // max_buoys + 256 (service/jobs/admission.h, json_values_limit).
  std::size_t max_json_values = 0;

  // Waiting.
  double max_wait_s = 60;           // longest ?wait= of a long-poll
  int max_waiters = 16;             // long-polls at once; more are answered at once
  int max_sse_streams = 16;         // open event streams; more are answered 503
  double sse_heartbeat_s = 15;      // a heartbeat event this often on a quiet stream
  double sse_max_duration_s = 600;  // a stream is closed after this (clients reconnect)
  int retry_after_s = 2;            // Retry-After of 503 answers

  // API keys (auth.h): a file of "NAME ROLE SHA256HEX" lines. Empty = no keys: /v1 is open
  // (fine on 127.0.0.1; anything wider needs keys).
  std::string api_keys_file;

  // Browsers: origins allowed to call the API ("*" = any). Empty = no CORS headers.
  std::vector<std::string> cors_origins;

  // Logs go to stderr, one line per request and per job transition.
  LogFormat log_format = LogFormat::kPlain;
  std::string log_level = "info";  // debug, info, warn, error

  // SIGTERM / SIGINT: running jobs may finish within this, then they are cancelled.
  double shutdown_grace_s = 30;

  // Names the first bad field in *error and returns false.
  bool IsValid(std::string* error) const;
  // workers, with -1 resolved to the number of cores.
  int effective_workers() const;
};

struct ConfigResult {
  Config config;
  bool help = false;  // --help was given: print config_help() and exit 0
  std::string error;  // non-empty: a bad flag, variable or value
};

// Flags of `buoyplan serve`, then BUOYPLAN_* variables read through getenv, then defaults;
// the result is checked with IsValid.
ConfigResult parse_config(const std::vector<std::string>& args,
                          const std::function<const char*(const char*)>& getenv);

// The text of `buoyplan serve --help` (worker: `buoyplan worker --help`): its usage line,
// then every flag, its variable and its default (the two commands share the options).
std::string config_help(bool worker = false);

}  // namespace buoyplan::service
