#include "service/app/log.h"

#include <atomic>
#include <chrono>
#include <ctime>
#include <memory>

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

namespace buoyplan::service::log {
namespace {

std::atomic<LogFormat> g_format{LogFormat::kPlain};

std::shared_ptr<spdlog::logger> logger() {
  static const std::shared_ptr<spdlog::logger> instance = [] {
    auto l = std::make_shared<spdlog::logger>("buoyplan",
                                              std::make_shared<spdlog::sinks::stderr_sink_mt>());
    l->set_pattern("%v");  // the line is composed here, time included
    l->flush_on(spdlog::level::trace);
    return l;
  }();
  return instance;
}

spdlog::level::level_enum to_spdlog(Level level) {
  switch (level) {
    case Level::kDebug: return spdlog::level::debug;
    case Level::kInfo: return spdlog::level::info;
    case Level::kWarn: return spdlog::level::warn;
    case Level::kError: return spdlog::level::err;
  }
  return spdlog::level::info;
}

const char* level_name(Level level) {
  switch (level) {
    case Level::kDebug: return "debug";
    case Level::kInfo: return "info";
    case Level::kWarn: return "warn";
    case Level::kError: return "error";
  }
  return "info";
}

// A plain value: bare when it is a simple token, else JSON-quoted.
std::string plain_value(const nlohmann::json& v) {
  if (v.is_string()) {
    const std::string& s = v.get_ref<const std::string&>();
    bool bare = !s.empty();
    for (char c : s) bare = bare && c > ' ' && c != '"' && c != '=' && c != '\\';
    if (bare) return s;
  }
  return v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace

std::string timestamp(std::chrono::system_clock::time_point t) {
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch());
  const std::time_t seconds = static_cast<std::time_t>(ms.count() / 1000);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char buffer[40];
  const std::size_t n = std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &tm);
  std::snprintf(buffer + n, sizeof buffer - n, ".%03dZ", static_cast<int>(ms.count() % 1000));
  return buffer;
}

void setup(LogFormat format, const std::string& level) {
  g_format = format;
  logger()->set_level(spdlog::level::from_str(level == "warn" ? "warning" : level));
}

void event(Level level, const char* name, const nlohmann::json& fields) {
  const auto l = logger();
  if (!l->should_log(to_spdlog(level))) return;
  const std::string ts = timestamp(std::chrono::system_clock::now());
  std::string line;
  if (g_format == LogFormat::kJson) {
    nlohmann::json j = {{"ts", ts}, {"level", level_name(level)}, {"event", name}};
    for (const auto& item : fields.items()) j[item.key()] = item.value();
    line = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  } else {
    line = ts + " " + level_name(level) + " " + name;
    for (const auto& item : fields.items())
      line += " " + item.key() + "=" + plain_value(item.value());
  }
  l->log(to_spdlog(level), "{}", line);
}

}  // namespace buoyplan::service::log
