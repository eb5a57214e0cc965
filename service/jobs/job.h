// Plain data of a planning job, shared by the job store, the job manager, the workers and
// the HTTP layer. No behaviour beyond names of states.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace buoyplan::service {

using WallClock = std::chrono::system_clock;

enum class JobState { kQueued, kRunning, kSucceeded, kFailed, kCancelled };
inline constexpr JobState kAllJobStates[] = {JobState::kQueued, JobState::kRunning,
                                             JobState::kSucceeded, JobState::kFailed,
                                             JobState::kCancelled};
const char* to_string(JobState state);
std::optional<JobState> job_state_from_string(std::string_view name);
inline bool is_terminal(JobState s) { return s != JobState::kQueued && s != JobState::kRunning; }

// A fleet job's child jobs (its tours): how many have ended of those submitted so far.
struct ChildCount {
  int done = 0;
  int total = 0;
};

// The latest progress line of the worker: as `buoyplan solve --progress` writes it; a fleet
// job's coordinator adds its children's count (phase "fleet").
struct JobProgress {
  std::string phase;
  int iteration = 0;
  std::optional<double> best_energy_J;  // absent until a feasible iterate exists
  double elapsed_s = 0;
  std::optional<ChildCount> children;  // a fleet job's only
};

// Why a worker stops its child (what each does to it: service/exec/child_protocol.h). The
// job manager sets kCancel, kShutdown and kLeaseLost (another attempt owns the job now:
// nothing of this one is written) in Assignment::stop; the worker adds kTimeLimit.
enum class StopReason : int {
  kNone = 0,
  kCancel = 1,
  kShutdown = 2,
  kLeaseLost = 3,
  kTimeLimit = 4
};

// Why a job failed or was cancelled: a fixed code and a sentence.
struct JobError {
  std::string code;  // one of the kJobError* below
  std::string message;
};
inline constexpr const char* kJobErrorInfeasible = "infeasible";      // proven: the plan's bound
inline constexpr const char* kJobErrorNoPlanFound = "no_plan_found";  // failed, not proven
inline constexpr const char* kJobErrorTimeLimit = "time_limit";       // the server's limit
inline constexpr const char* kJobErrorWorkerCrashed = "worker_crashed";
inline constexpr const char* kJobErrorInvalidInput = "invalid_input";
inline constexpr const char* kJobErrorInternal = "internal";
inline constexpr const char* kJobErrorCancelled = "cancelled";     // by a client
inline constexpr const char* kJobErrorShutdown = "shutdown";       // by the server stopping
inline constexpr const char* kJobErrorWorkerLost = "worker_lost";  // leases ran out, max_attempts
inline constexpr const char* kJobErrorTooLarge = "result_too_large";  // over --max-job-bytes
inline constexpr const char* kJobErrorMemoryLimit = "memory_limit";   // over --job-memory-limit

// One answer of POST /v1/jobs/{id}/replan, kept on its job (GET /v1/jobs/{id}/replans).
struct ReplanRecord {
  std::uint64_t index = 0;  // the job's replans counted from 0, the dropped ones included
  WallClock::time_point received_at{};
  std::shared_ptr<const std::string> request;  // the request body, canonical JSON
  std::shared_ptr<const std::string> plan;     // the answer's plan document (JSON)
};

struct JobRecord {
  std::string id;
  std::uint64_t sequence = 0;  // creation order, assigned by the store: newer is larger
  std::uint64_t version = 0;   // bumped by the store on every change
  JobState state = JobState::kQueued;
  WallClock::time_point created_at{};
  std::optional<WallClock::time_point> started_at, finished_at;
  std::optional<JobProgress> progress;
  std::optional<JobError> error;
  bool cancel_requested = false;
  bool cached = false;  // answered from the result of an earlier identical scenario
  int attempts = 0;     // times a worker took the job (a lost worker's job is taken again)

  std::string owner;                // name of the API key that created it; "" = keys off
  std::string name;                 // the client's name of the job (?name=); "" = none
  std::string parent;               // the fleet job whose tour this job solves; "" = none
  std::string idempotency_key;      // "" = none
  std::uint64_t body_hash = 0;      // of the request body: an Idempotency-Key replay must match
  std::uint64_t scenario_hash = 0;  // of the canonical scenario: the result cache key
  std::shared_ptr<const std::string> scenario;  // canonical scenario JSON, sent to the worker

  std::shared_ptr<const std::string> result;  // the plan document (JSON text), once there is one
  std::string plan_status;                    // the plan's "status", with the result
  std::optional<double> energy_J;             // the plan's "energy_J", with the result
  // The latest replans of the plan, oldest first (at most --max-replans-kept). A texts
  // field: a status (JobStore::get_status) and a snapshot leave them out.
  std::vector<ReplanRecord> replans;
};

// The same replans (indices are unique and increasing: the ends decide).
bool same_replans(const std::vector<ReplanRecord>& a, const std::vector<ReplanRecord>& b);

// The bytes a job's texts hold: what grows with a client's input or a plan (the measure of
// --max-store-bytes in both stores).
std::size_t stored_bytes(const JobRecord& job);

// 64-bit FNV-1a: a fingerprint of canonical JSON text (never trusted alone: the cache
// compares the full text on a hit).
std::uint64_t fingerprint(std::string_view text);

}  // namespace buoyplan::service
