#include "service/app/config.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <thread>

#include "solver/number_text.h"

namespace buoyplan::service {
namespace {

// One option: a flag --NAME and a variable BUOYPLAN_NAME (upper case, '-' -> '_').
struct Option {
  const char* name;
  const char* help;
  // Parses text into the config; returns "" or what is wrong.
  std::function<std::string(Config&, const std::string&)> set;
  std::function<std::string(const Config&)> show;
};

std::string env_name(const char* name) {
  std::string out = "BUOYPLAN_";
  for (const char* c = name; *c; ++c)
    out += *c == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(*c)));
  return out;
}

std::string trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t");
  if (begin == std::string::npos) return {};
  return s.substr(begin, s.find_last_not_of(" \t") - begin + 1);
}

bool parse_long(const std::string& text, long long* out) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const long long x = std::strtoll(t.c_str(), &end, 10);
  if (errno != 0 || *end != '\0') return false;
  *out = x;
  return true;
}

bool parse_double(const std::string& text, double* out) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(t.c_str(), &end);
  if (errno != 0 || *end != '\0' || !std::isfinite(x)) return false;
  *out = x;
  return true;
}

Option int_option(const char* name, const char* help, int Config::*member) {
  return {name, help,
          [member](Config& c, const std::string& text) -> std::string {
            long long x = 0;
            if (!parse_long(text, &x) || x < -2147483647LL || x > 2147483647LL)
              return "must be an integer";
            c.*member = static_cast<int>(x);
            return {};
          },
          [member](const Config& c) { return std::to_string(c.*member); }};
}

Option size_option(const char* name, const char* help, std::size_t Config::*member) {
  return {name, help,
          [member](Config& c, const std::string& text) -> std::string {
            long long x = 0;
            if (!parse_long(text, &x) || x < 0) return "must be an integer >= 0";
            c.*member = static_cast<std::size_t>(x);
            return {};
          },
          [member](const Config& c) { return std::to_string(c.*member); }};
}

Option seconds_option(const char* name, const char* help, double Config::*member) {
  return {name, help,
          [member](Config& c, const std::string& text) -> std::string {
            double x = 0;
            if (!parse_double(text, &x)) return "must be a number of seconds";
            c.*member = x;
            return {};
          },
          [member](const Config& c) { return number_text(c.*member); }};
}

const std::vector<Option>& options() {
  static const std::vector<Option> table = {
      {"host", "address to listen on (127.0.0.1 = this machine only; 0.0.0.0 = all)",
       [](Config& c, const std::string& v) -> std::string {
         c.host = trim(v);
         return {};
       },
       [](const Config& c) { return c.host; }},
      int_option("port", "TCP port; 0 picks a free one", &Config::port),
      int_option("workers", "solver processes at once; -1 = number of cores; 0 = none (API only)",
                 &Config::workers),
      int_option("max-connections",
                 "connections open at once (at the cap idle keep-alives are closed, then 503)",
                 &Config::max_connections),
      int_option("listen-backlog", "connections waiting to be accepted", &Config::listen_backlog),
      seconds_option("header-timeout", "seconds to read a request's headers",
                     &Config::header_timeout_s),
      seconds_option("body-timeout", "seconds to read a request's body after its headers",
                     &Config::body_timeout_s),
      int_option("keep-alive", "seconds an idle keep-alive connection stays open",
                 &Config::keep_alive_s),
      int_option("queue-depth", "jobs waiting for a worker; beyond it POST answers 503",
                 &Config::queue_depth),
      int_option("store-capacity", "jobs remembered at most", &Config::store_capacity),
      int_option("result-cache", "identical scenarios answered from a finished job (0 = off)",
                 &Config::result_cache),
      seconds_option("result-ttl", "seconds a finished job is kept", &Config::result_ttl_s),
      {"store", "memory, redis://HOST:PORT[/DB] or unix:///PATH[?db=DB] (shared by replicas)",
       [](Config& c, const std::string& v) -> std::string {
         c.store = trim(v);
         return {};
       },
       [](const Config& c) { return c.store; }},
      seconds_option("lease", "seconds a silent worker keeps its job (shared store)",
                     &Config::lease_s),
      int_option("max-attempts", "takes of one job before it fails worker_lost",
                 &Config::max_attempts),
      size_option("max-job-bytes", "largest stored scenario or plan of one job",
                  &Config::max_job_bytes),
      size_option("max-store-bytes",
                  "bytes of scenarios and plans the store holds (finished jobs go first)",
                  &Config::max_store_bytes),
      size_option("max-body-bytes", "largest request body", &Config::max_body_bytes),
      int_option("max-buoys", "most buoys in a scenario", &Config::max_buoys),
      int_option("max-slots", "most time slots of a flight", &Config::max_slots),
      size_option("max-string-chars", "longest string (a buoy id) or key of a scenario",
                  &Config::max_string_chars),
      size_option("max-json-values",
                  "most values and keys of a scenario body; 0 = 16 per max-buoys + 256, more "
                  "than a valid scenario holds",
                  &Config::max_json_values),
      int_option("max-laps", "most laps of a cyclical mission", &Config::max_laps),
      seconds_option("job-time-limit", "wall-clock seconds of one solve",
                     &Config::job_time_limit_s),
      size_option("job-memory-limit",
                  "bytes of address space of one solver process (RLIMIT_AS); 0 = none",
                  &Config::job_memory_limit_bytes),
      seconds_option("kill-grace", "seconds between SIGTERM and SIGKILL of a worker",
                     &Config::kill_grace_s),
      seconds_option("max-wait", "longest long-poll (?wait=)", &Config::max_wait_s),
      int_option("max-waiters", "long-polls at once; more are answered at once",
                 &Config::max_waiters),
      int_option("max-sse-streams", "open event streams; more are answered 503",
                 &Config::max_sse_streams),
      seconds_option("sse-heartbeat", "seconds between heartbeats of a quiet event stream",
                     &Config::sse_heartbeat_s),
      seconds_option("sse-max-duration", "seconds an event stream stays open",
                     &Config::sse_max_duration_s),
      int_option("retry-after", "seconds in Retry-After of 503 answers", &Config::retry_after_s),
      {"api-keys", "file of API keys (NAME ROLE SHA256HEX lines); empty = /v1 is open",
       [](Config& c, const std::string& v) -> std::string {
         c.api_keys_file = trim(v);
         return {};
       },
       [](const Config& c) { return c.api_keys_file.empty() ? "(none)" : c.api_keys_file; }},
      {"cors-origins", "comma-separated origins allowed by CORS (* = any); empty = none",
       [](Config& c, const std::string& v) -> std::string {
         c.cors_origins.clear();
         std::istringstream in(v);
         for (std::string item; std::getline(in, item, ',');)
           if (!trim(item).empty()) c.cors_origins.push_back(trim(item));
         return {};
       },
       [](const Config& c) {
         std::string out;
         for (const std::string& o : c.cors_origins) out += (out.empty() ? "" : ",") + o;
         return out.empty() ? std::string("(none)") : out;
       }},
      {"log-format", "plain or json (one JSON object per line)",
       [](Config& c, const std::string& v) -> std::string {
         if (trim(v) == "plain")
           c.log_format = LogFormat::kPlain;
         else if (trim(v) == "json")
           c.log_format = LogFormat::kJson;
         else
           return "must be plain or json";
         return {};
       },
       [](const Config& c) {
         return std::string(c.log_format == LogFormat::kJson ? "json" : "plain");
       }},
      {"log-level", "debug, info, warn or error",
       [](Config& c, const std::string& v) -> std::string {
         const std::string level = trim(v);
         if (level != "debug" && level != "info" && level != "warn" && level != "error")
           return "must be debug, info, warn or error";
         c.log_level = level;
         return {};
       },
       [](const Config& c) { return c.log_level; }},
      seconds_option("shutdown-grace", "seconds running jobs may take to finish on SIGTERM",
                     &Config::shutdown_grace_s),
  };
  return table;
}

const Option* find_option(const std::string& name) {
  for (const Option& o : options())
    if (name == o.name) return &o;
  return nullptr;
}

}  // namespace

int Config::effective_workers() const {
  if (workers >= 0) return workers;
  const unsigned cores = std::thread::hardware_concurrency();
  return cores > 0 ? static_cast<int>(cores) : 1;
}

bool Config::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (host.empty()) return fail("host must not be empty");
  if (port < 0 || port > 65535) return fail("port must be in [0, 65535]");
  if (workers < -1 || workers > 1024) return fail("workers must be in [-1, 1024]");
  const bool memory = store == "memory";
  if (!memory && store.rfind("redis://", 0) != 0 && store.rfind("unix://", 0) != 0)
    return fail("store must be memory, redis://HOST:PORT[/DB] or unix:///PATH");
  if (memory && workers == 0)
    return fail("workers 0 (API only) needs a shared store: --store redis://HOST:PORT");
  if (!(lease_s >= 1 && lease_s <= 300)) return fail("lease must be in [1, 300] seconds");
  if (max_attempts < 1) return fail("max-attempts must be >= 1");
  if (max_job_bytes < 1024) return fail("max-job-bytes must be >= 1024");
  if (max_store_bytes < 2 * max_job_bytes)
    return fail("max-store-bytes must be >= 2 * max-job-bytes (" +
                std::to_string(2 * max_job_bytes) + ")");
  if (queue_depth < 1) return fail("queue-depth must be >= 1");
  if (keep_alive_s < 1 || keep_alive_s > 300) return fail("keep-alive must be in [1, 300]");
  if (max_body_bytes < 1024) return fail("max-body-bytes must be >= 1024");
  if (max_buoys < 1) return fail("max-buoys must be >= 1");
  if (max_slots < 2) return fail("max-slots must be >= 2");
  if (max_laps < 1) return fail("max-laps must be >= 1");
  if (max_string_chars < 16) return fail("max-string-chars must be >= 16");
  if (!(job_time_limit_s > 0)) return fail("job-time-limit must be > 0");
  if (!(kill_grace_s > 0)) return fail("kill-grace must be > 0");
  // A solver process maps some 100 MB before it allocates anything (Ipopt, MUMPS, libc).
  if (job_memory_limit_bytes != 0 && job_memory_limit_bytes < (std::size_t{256} << 20))
    return fail("job-memory-limit must be 0 (none) or >= 268435456 (256 MiB)");
  if (!(result_ttl_s > 0)) return fail("result-ttl must be > 0");
  if (result_cache < 0) return fail("result-cache must be >= 0");
  if (max_wait_s < 0) return fail("max-wait must be >= 0");
  if (max_waiters < 0) return fail("max-waiters must be >= 0");
  if (max_sse_streams < 0) return fail("max-sse-streams must be >= 0");
  if (!(sse_heartbeat_s > 0)) return fail("sse-heartbeat must be > 0");
  if (!(sse_max_duration_s > 0)) return fail("sse-max-duration must be > 0");
  if (retry_after_s < 1) return fail("retry-after must be >= 1");
  if (shutdown_grace_s < 0) return fail("shutdown-grace must be >= 0");
  // Long-polls and event streams each hold a thread: keep some for everything else.
  if (listen_backlog < 1) return fail("listen-backlog must be >= 1");
  if (!(header_timeout_s > 0)) return fail("header-timeout must be > 0");
  if (!(body_timeout_s > 0)) return fail("body-timeout must be > 0");
  if (max_connections < max_waiters + max_sse_streams + 4)
    return fail("max-connections must be >= max-waiters + max-sse-streams + 4 (" +
                std::to_string(max_waiters + max_sse_streams + 4) + ")");
  // Every queued and running job must fit, with room for finished ones to be read.
  if (store_capacity < 2 * (queue_depth + effective_workers()))
    return fail("store-capacity must be >= 2 * (queue-depth + workers) (" +
                std::to_string(2 * (queue_depth + effective_workers())) + ")");
  for (const std::string& origin : cors_origins)
    if (origin != "*" && origin.rfind("http://", 0) != 0 && origin.rfind("https://", 0) != 0)
      return fail("cors-origins: \"" + origin + "\" must be * or start with http:// or https://");
  return true;
}

ConfigResult parse_config(const std::vector<std::string>& args,
                          const std::function<const char*(const char*)>& getenv) {
  ConfigResult result;
  Config& c = result.config;
  // Variables first, so that flags override them.
  for (const Option& o : options()) {
    const std::string name = env_name(o.name);
    const char* value = getenv ? getenv(name.c_str()) : nullptr;
    if (!value) continue;
    if (const std::string problem = o.set(c, value); !problem.empty()) {
      result.error = name + ": " + problem;
      return result;
    }
  }
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--help" || arg == "-h") {
      result.help = true;
      return result;
    }
    if (arg.rfind("--", 0) != 0) {
      result.error = "unexpected argument \"" + arg + "\"";
      return result;
    }
    std::string name = arg.substr(2), value;
    bool has_value = false;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      has_value = true;
    }
    const Option* o = find_option(name);
    if (!o) {
      result.error = "unknown option --" + name + " (see buoyplan serve --help)";
      return result;
    }
    if (!has_value) {
      if (i + 1 == args.size()) {
        result.error = "--" + name + " needs a value";
        return result;
      }
      value = args[++i];
    }
    if (const std::string problem = o->set(c, value); !problem.empty()) {
      result.error = "--" + name + ": " + problem;
      return result;
    }
  }
  std::string problem;
  if (!c.IsValid(&problem)) result.error = problem;
  return result;
}

std::string config_help(bool worker) {
  std::ostringstream out;
  if (worker)
    out << "usage: buoyplan worker --store redis://HOST:PORT [OPTIONS]\n"
           "  Solves jobs of a shared store's queue, with no HTTP. It takes the options of\n"
           "  serve (those of HTTP are unused). SIGTERM or SIGINT stops it gracefully (exit 0).\n";
  else
    out << "usage: buoyplan serve [OPTIONS]\n"
           "  The HTTP/JSON planning service. SIGTERM or SIGINT stops the service gracefully\n"
           "  (exit 0); SIGHUP reads --api-keys again (a key removed is refused at once).\n";
  out << "  Every option can also be given by its environment variable; a flag overrides\n"
         "  the variable.\n\noptions (variable, default):\n";
  const Config defaults;
  for (const Option& o : options()) {
    out << "  --" << o.name << " VALUE\n      " << o.help << "\n      " << env_name(o.name)
        << ", default " << o.show(defaults) << "\n";
  }
  out << "  --help\n      this text\n";
  return out.str();
}

}  // namespace buoyplan::service
