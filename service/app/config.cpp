#include "service/app/config.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>
#include <thread>

#include "service/store/store_registry.h"
#include "solver/number_text.h"

namespace buoyplan::service {
namespace {

// One option: a flag --NAME and a variable BUOYPLAN_NAME (upper case, '-' -> '_').
struct Option {
  const char* name;
  const char* help;
  std::function<void(Config&)> reset;  // to the default
  // Parses text into the config; returns "" or what is wrong.
  std::function<std::string(Config&, const std::string&)> set;
  std::function<std::string(const Config&)> show;
  // The value against the option's range, once every option is read; "" or what is wrong.
  std::function<std::string(const Config&)> check;
};

// The values a number option may take; checked after every flag and variable is read (a
// flag may mend a bad variable).
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_excluded = false;
  bool zero_is_none = false;  // 0 turns the limit off, whatever min is
  const char* note = "";      // after the bound: " (256 MiB)", " seconds"

  bool holds(double x) const {
    if (zero_is_none && x == 0) return true;
    return (min_excluded ? x > min : x >= min) && x <= max;
  }
  std::string text() const {
    std::string out = zero_is_none ? "0 (none) or " : "";
    if (std::isfinite(max))
      out += "in [" + bound(min) + ", " + bound(max) + "]";
    else if (std::isfinite(min))
      out += (min_excluded ? "> " : ">= ") + bound(min);
    return out + note;
  }
  static std::string bound(double x) {
    return x == std::floor(x) ? std::to_string(static_cast<long long>(x)) : number_text(x);
  }
};

Range any() { return {}; }
Range at_least(double min, const char* note = "") { return {min, Range().max, false, false, note}; }
Range above(double min) { return {min, Range().max, true}; }
Range between(double min, double max, const char* note = "") {
  return {min, max, false, false, note};
}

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
  const std::optional<long long> x = integer_from_text(trim(text));
  if (x) *out = *x;
  return x.has_value();
}

bool parse_double(const std::string& text, double* out) {
  const std::optional<double> x = number_from_text(trim(text));
  if (!x || !std::isfinite(*x)) return false;
  *out = *x;
  return true;
}

// What a text must be to become a T, and its parse.
std::string parse_into(const std::string& text, int* out) {
  long long x = 0;
  if (!parse_long(text, &x) || x < -2147483647LL || x > 2147483647LL) return "must be an integer";
  *out = static_cast<int>(x);
  return {};
}
std::string parse_into(const std::string& text, std::size_t* out) {
  long long x = 0;
  if (!parse_long(text, &x) || x < 0) return "must be an integer >= 0";
  *out = static_cast<std::size_t>(x);
  return {};
}
std::string parse_into(const std::string& text, double* out) {
  return parse_double(text, out) ? std::string() : "must be a number of seconds";
}

std::string shown(int x) { return std::to_string(x); }
std::string shown(std::size_t x) { return std::to_string(x); }
std::string shown(double x) { return number_text(x); }

// A number option: an int, a size (bytes, counts) or a double (seconds).
template <class T>
Option number(const char* name, T Config::*member, T fallback, Range range, const char* help) {
  return {name,
          help,
          [member, fallback](Config& c) { c.*member = fallback; },
          [member](Config& c, const std::string& text) { return parse_into(text, &(c.*member)); },
          [member](const Config& c) { return shown(c.*member); },
          [name, member, range](const Config& c) -> std::string {
            if (range.holds(static_cast<double>(c.*member))) return {};
            return std::string(name) + " must be " + range.text();
          }};
}

// A text option, trimmed; check: "" or what is wrong with it.
Option text(const char* name, std::string Config::*member, const char* fallback,
            std::function<std::string(const std::string&)> check, const char* help,
            const char* shown_when_empty = "") {
  return {name,
          help,
          [member, fallback](Config& c) { c.*member = fallback; },
          [member](Config& c, const std::string& v) {
            c.*member = trim(v);
            return std::string();
          },
          [member, shown_when_empty](const Config& c) {
            return (c.*member).empty() ? std::string(shown_when_empty) : c.*member;
          },
          [member, check](const Config& c) { return check(c.*member); }};
}

std::string anything(const std::string&) { return {}; }

// The forms of --store come from the store registry: a new backend is one row there.
const char* store_help() {
  static const std::string help = store_url_forms() + " (shared by replicas)";
  return help.c_str();
}

const std::vector<Option>& options() {
  static const std::vector<Option> table = {
      // Loopback only by default; a container sets 0.0.0.0.
      text(
          "host", &Config::host, "127.0.0.1",
          [](const std::string& v) { return v.empty() ? "host must not be empty" : ""; },
          "address to listen on (127.0.0.1 = this machine only; 0.0.0.0 = all)"),
      number("port", &Config::port, 8080, between(0, 65535), "TCP port; 0 picks a free one"),
      number("workers", &Config::workers, -1, between(-1, 1024),
             "solver processes at once; -1 = number of cores; 0 = none (API only)"),
      // Each connection is served by its own thread (long-polls and streams hold one each).
      number("max-connections", &Config::max_connections, 512, any(),
             "connections open at once (at the cap idle keep-alives are closed, then 503)"),
      number("listen-backlog", &Config::listen_backlog, 1024, at_least(1),
             "connections waiting to be accepted"),
      number("header-timeout", &Config::header_timeout_s, 10.0, above(0),
             "seconds to read a request's headers"),
      number("body-timeout", &Config::body_timeout_s, 15.0, above(0),
             "seconds to read a request's body after its headers"),
      // Longer than clients' own idle timeout (Node: 5 s), or a client may reuse a
      // connection as it closes; shutdown waits up to this for idle connections.
      number("keep-alive", &Config::keep_alive_s, 10, between(1, 300),
             "seconds an idle keep-alive connection stays open"),
      number("queue-depth", &Config::queue_depth, 64, at_least(1),
             "jobs waiting for a worker; beyond it POST answers 503"),
      // Finished jobs are evicted oldest first.
      number("store-capacity", &Config::store_capacity, 10000, any(), "jobs remembered at most"),
      number("result-cache", &Config::result_cache, 256, at_least(0),
             "identical scenarios answered from a finished job (0 = off)"),
      number("result-ttl", &Config::result_ttl_s, 3600.0, above(0),
             "seconds a finished job is kept"),
      text(
          "store", &Config::store, "memory",
          [](const std::string& v) {
            return takes_store_url(v) ? "" : "store must be " + store_url_forms();
          },
          store_help()),
      number("lease", &Config::lease_s, 10.0, between(1, 300, " seconds"),
             "seconds a silent worker keeps its job (shared store)"),
      number("max-attempts", &Config::max_attempts, 3, at_least(1),
             "takes of one job before it fails worker_lost"),
      // Each a thread and a store connection that waits for its tours' child jobs; a fleet
      // job beyond them runs its tours one after another in one solver process.
      number("fleet-coordinators", &Config::fleet_coordinators, 8, between(0, 256),
             "fleet jobs this process fans out as child jobs at once"),
      // The scenario is refused 413; a larger result fails its job.
      number("max-job-bytes", &Config::max_job_bytes, std::size_t{4} << 20, at_least(1024),
             "largest stored scenario or plan of one job"),
      // Past it, with unfinished jobs alone, POST answers 507.
      number("max-store-bytes", &Config::max_store_bytes, std::size_t{64} << 20, any(),
             "bytes of scenarios and plans the store holds (finished jobs go first)"),
      // Each a request and a plan document more in the job's stored bytes.
      number("max-replans-kept", &Config::max_replans_kept, 10, between(0, 1000),
             "a job's latest replans kept (GET /v1/jobs/{id}/replans); 0 = none"),
      number("max-body-bytes", &Config::max_body_bytes, std::size_t{1} << 20, at_least(1024),
             "largest request body"),
      number("max-buoys", &Config::max_buoys, 100, at_least(1), "most buoys in a scenario"),
      number("max-slots", &Config::max_slots, 20000, at_least(2), "most time slots of a flight"),
      number("max-string-chars", &Config::max_string_chars, std::size_t{64}, at_least(16),
             "longest string (a buoy id) or key of a scenario"),
      number("max-job-name-bytes", &Config::max_job_name_bytes, std::size_t{100},
             between(1, 4096), "longest job name (POST /v1/jobs?name=), in bytes of UTF-8"),
      // Counted before the body is parsed (service/jobs/admission.h, json_values_limit).
      number("max-json-values", &Config::max_json_values, std::size_t{0}, any(),
             "most values and keys of a scenario body; 0 = 16 per max-buoys + 3256, more "
             "than a valid scenario holds"),
      number("max-laps", &Config::max_laps, 50, at_least(1), "most laps of a cyclical mission"),
      // Each draw flies the whole plan once: about 1 ms for a 6 Gbit 8-shape.
      number("max-risk-samples", &Config::max_risk_samples, 100000, between(1, 1000000),
             "most draws of a plan's risk (solver.risk.samples)"),
      number("job-time-limit", &Config::job_time_limit_s, 600.0, above(0),
             "wall-clock seconds of one solve"),
      // Past it the job fails memory_limit, and admission refuses a scenario whose estimated
      // memory exceeds it. A solver process maps some 100 MB before it allocates anything
      // (Ipopt, MUMPS, libc): hence the least limit.
      number("job-memory-limit", &Config::job_memory_limit_bytes, std::size_t{2} << 30,
             Range{268435456, Range().max, false, true, " (256 MiB)"},
             "bytes of address space of one solver process (RLIMIT_AS); 0 = none"),
      number("kill-grace", &Config::kill_grace_s, 2.0, above(0),
             "seconds between SIGTERM and SIGKILL of a worker"),
      number("max-wait", &Config::max_wait_s, 60.0, at_least(0), "longest long-poll (?wait=)"),
      number("max-waiters", &Config::max_waiters, 16, at_least(0),
             "long-polls at once; more are answered at once"),
      // Each runs on its HTTP thread (a replan re-times the plan: no Ipopt), one core each.
      number("max-replans", &Config::max_replans, 2, at_least(0),
             "replans (POST /v1/jobs/{id}/replan) at once; more are answered 503"),
      number("max-sse-streams", &Config::max_sse_streams, 16, at_least(0),
             "open event streams; more are answered 503"),
      number("sse-heartbeat", &Config::sse_heartbeat_s, 15.0, above(0),
             "seconds between heartbeats of a quiet event stream"),
      // Clients reconnect.
      number("sse-max-duration", &Config::sse_max_duration_s, 600.0, above(0),
             "seconds an event stream stays open"),
      number("retry-after", &Config::retry_after_s, 2, at_least(1),
             "seconds in Retry-After of 503 answers"),
      // Empty: /v1 is open (fine on 127.0.0.1; anything wider needs keys).
      text("api-keys", &Config::api_keys_file, "", anything,
           "file of API keys (NAME ROLE SHA256HEX lines); empty = /v1 is open", "(none)"),
      {"cors-origins", "comma-separated origins allowed by CORS (* = any); empty = none",
       [](Config& c) { c.cors_origins.clear(); },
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
       },
       [](const Config& c) -> std::string {
         for (const std::string& origin : c.cors_origins)
           if (origin != "*" && origin.rfind("http://", 0) != 0 && origin.rfind("https://", 0) != 0)
             return "cors-origins: \"" + origin + "\" must be * or start with http:// or https://";
         return {};
       }},
      {"log-format", "plain or json (one JSON object per line)",
       [](Config& c) { c.log_format = LogFormat::kPlain; },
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
       },
       [](const Config&) { return std::string(); }},
      {"log-level", "debug, info, warn or error", [](Config& c) { c.log_level = "info"; },
       [](Config& c, const std::string& v) -> std::string {
         const std::string level = trim(v);
         if (level != "debug" && level != "info" && level != "warn" && level != "error")
           return "must be debug, info, warn or error";
         c.log_level = level;
         return {};
       },
       [](const Config& c) { return c.log_level; }, [](const Config&) { return std::string(); }},
      // Running jobs may finish within this, then they are cancelled.
      number("shutdown-grace", &Config::shutdown_grace_s, 30.0, at_least(0),
             "seconds running jobs may take to finish on SIGTERM"),
  };
  return table;
}

const Option* find_option(const std::string& name) {
  for (const Option& o : options())
    if (name == o.name) return &o;
  return nullptr;
}

}  // namespace

Config::Config() {
  for (const Option& o : options()) o.reset(*this);
}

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
  for (const Option& o : options())
    if (const std::string problem = o.check(*this); !problem.empty()) return fail(problem);
  // The rules between options.
  if (store == "memory" && workers == 0)
    return fail("workers 0 (API only) needs a shared store: --store redis://HOST:PORT");
  if (max_store_bytes < 2 * max_job_bytes)
    return fail("max-store-bytes must be >= 2 * max-job-bytes (" +
                std::to_string(2 * max_job_bytes) + ")");
  // Long-polls and event streams each hold a thread: keep some for everything else.
  if (max_connections < max_waiters + max_sse_streams + 4)
    return fail("max-connections must be >= max-waiters + max-sse-streams + 4 (" +
                std::to_string(max_waiters + max_sse_streams + 4) + ")");
  // Every queued and running job must fit, with room for finished ones to be read.
  if (store_capacity < 2 * (queue_depth + effective_workers()))
    return fail("store-capacity must be >= 2 * (queue-depth + workers) (" +
                std::to_string(2 * (queue_depth + effective_workers())) + ")");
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
