// Structured log lines on stderr through spdlog: an event name and fields, written either
// as "TIME LEVEL EVENT key=value ..." (plain) or as one JSON object per line (json).
#pragma once

#include <chrono>
#include <string>

#include <nlohmann/json.hpp>

#include "service/app/config.h"

namespace buoyplan::service::log {

enum class Level { kDebug, kInfo, kWarn, kError };

// Call once, before any other thread logs.
void setup(LogFormat format, const std::string& level);

// fields must be an object; its values are written in key order.
void event(Level level, const char* name, const nlohmann::json& fields);

inline void info(const char* name, const nlohmann::json& fields) {
  event(Level::kInfo, name, fields);
}
inline void warn(const char* name, const nlohmann::json& fields) {
  event(Level::kWarn, name, fields);
}
inline void error(const char* name, const nlohmann::json& fields) {
  event(Level::kError, name, fields);
}

// RFC 3339 UTC with milliseconds: 2026-12-14T05:10:39.123Z
std::string timestamp(std::chrono::system_clock::time_point t);

}  // namespace buoyplan::service::log
