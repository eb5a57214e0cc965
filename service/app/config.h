// The service's configuration: every limit is here, and can be set by a flag
// (--queue-depth 64) or an environment variable (BUOYPLAN_QUEUE_DEPTH=64); a flag wins.
// Each option is one row of the table in config.cpp: its flag, the field below, its
// default, its range and its help. What each part of the service is given of it: wiring.h.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace buoyplan::service {

enum class LogFormat { kPlain, kJson };

struct Config {
  Config();  // every field at its row's default

  // Where to listen.
  std::string host;
  int port;

  // Capacity.
  int workers;
  int max_connections;
  int listen_backlog;
  double header_timeout_s;
  double body_timeout_s;
  int keep_alive_s;
  int queue_depth;
  int store_capacity;
  int result_cache;
  double result_ttl_s;

  // Where jobs live.
  std::string store;
  double lease_s;
  int max_attempts;
  int fleet_coordinators;
  std::size_t max_job_bytes;
  std::size_t max_store_bytes;
  int max_replans_kept;

  // Limits on a request.
  std::size_t max_body_bytes;
  int max_buoys;
  int max_slots;
  int max_laps;
  int max_risk_samples;
  std::size_t max_string_chars;
  std::size_t max_job_name_bytes;
  double job_time_limit_s;
  double kill_grace_s;
  std::size_t job_memory_limit_bytes;
  std::size_t max_json_values;

  // Waiting.
  double max_wait_s;
  int max_waiters;
  int max_sse_streams;
  int max_replans;
  double sse_heartbeat_s;
  double sse_max_duration_s;
  int retry_after_s;

  // API keys, browsers, logs, shutdown.
  std::string api_keys_file;
  std::vector<std::string> cors_origins;
  LogFormat log_format;
  std::string log_level;
  double shutdown_grace_s;

  // Names the first bad field in *error and returns false: every row's range, in the
  // table's order, then the rules between options.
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
