// What the service's unit tests share: a configuration parsed from flags and a fake
// environment, a job record, a submission, and the problem code a call throws.
#pragma once

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "api/scenario_json.h"
#include "service/jobs/admission.h"
#include "service/http/auth.h"
#include "service/http/byte_range.h"
#include "service/exec/child_process.h"
#include "service/exec/child_protocol.h"
#include "service/app/config.h"
#include "service/app/wiring.h"
#include "service/exec/evaluate_child.h"
#include "service/exec/evaluate_request.h"
#include "service/http/formats.h"
#include "service/jobs/job_json.h"
#include "service/jobs/job_manager.h"
#include "service/store/memory_store.h"
#include "service/app/metrics.h"
#include "service/http/problem.h"
#include "service/store/redis/codec.h"
#include "service/store/store_registry.h"
#include "service/exec/worker_pool.h"

using namespace buoyplan::service;
using Json = nlohmann::json;

inline ConfigResult parse(std::vector<std::string> args,
                          std::map<std::string, std::string> env = {}) {
  return parse_config(args, [env](const char* name) -> const char* {
    const auto it = env.find(name);
    return it == env.end() ? nullptr : it->second.c_str();
  });
}

inline JobRecord record(const std::string& id, JobState state = JobState::kQueued) {
  JobRecord j;
  j.id = id;
  j.state = state;
  j.created_at = WallClock::now();
  if (is_terminal(state)) j.finished_at = j.created_at;
  return j;
}

inline SubmitRequest request(const std::string& scenario, const std::string& key = "") {
  SubmitRequest r;
  r.scenario = scenario;
  r.scenario_hash = fingerprint(scenario);
  r.idempotency_key = key;
  r.body_hash = fingerprint(scenario);
  return r;
}

inline ProblemCode code_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ProblemError& e) {
    return e.code;
  }
  FAIL("no ProblemError thrown");
  return ProblemCode::kInternal;
}
