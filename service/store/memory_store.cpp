#include "service/store/memory_store.h"

#include <utility>

namespace buoyplan::service {

MemoryStore::MemoryStore(const StoreOptions& options) : StoreBackend(options) {}

std::size_t MemoryStore::bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return bytes_;
}

JobStore::InsertResult MemoryStore::insert(JobRecord job) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!job.idempotency_key.empty()) {
    const auto it = by_key_.find(job.idempotency_key);
    if (it != by_key_.end()) return {InsertStatus::kKeyExists, jobs_.at(it->second)};
  }
  const std::size_t need = stored_bytes(job);
  const auto usage = [&] { return StoreUsage{jobs_.size(), bytes_}; };
  const InsertStatus room = make_room(options_, need, usage, [&] { return evict_one_finished(); });
  if (room != InsertStatus::kInserted) return {room, job};
  bytes_ += need;
  job.sequence = next_sequence_++;
  job.version = 1;
  by_sequence_.emplace(job.sequence, job.id);
  if (!job.idempotency_key.empty()) by_key_.emplace(job.idempotency_key, job.id);
  const JobRecord copy = job;
  jobs_.emplace(job.id, std::move(job));
  if (copy.state == JobState::kQueued) {
    queue_.push_back(copy.id);
    queued_.notify_one();
  }
  changed_.notify_all();
  return {InsertStatus::kInserted, copy};
}

std::optional<JobRecord> MemoryStore::get(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) return std::nullopt;
  return it->second;
}

std::optional<JobRecord> MemoryStore::find_by_idempotency_key(const std::string& key) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = by_key_.find(key);
  if (it == by_key_.end()) return std::nullopt;
  return jobs_.at(it->second);
}

std::optional<JobRecord> MemoryStore::replace(const std::string& id, const NextRecord& next) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) return std::nullopt;
  if (std::optional<JobRecord> replaced = next(it->second)) {
    bytes_ += stored_bytes(*replaced);
    bytes_ -= stored_bytes(it->second);
    it->second = std::move(*replaced);
    changed_.notify_all();
  }
  return it->second;
}

void MemoryStore::erase_locked(const std::string& id) {
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) return;
  by_sequence_.erase(it->second.sequence);
  if (!it->second.idempotency_key.empty()) by_key_.erase(it->second.idempotency_key);
  bytes_ -= stored_bytes(it->second);
  // A cache entry pointing here is dropped lazily: find_result checks the job exists.
  jobs_.erase(it);
  changed_.notify_all();
}

std::optional<JobRecord> MemoryStore::erase(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) return std::nullopt;
  JobRecord removed = it->second;
  erase_locked(id);
  return removed;
}

bool MemoryStore::evict_one_finished() {
  for (const auto& [sequence, id] : by_sequence_) {
    if (is_terminal(jobs_.at(id).state)) {
      erase_locked(std::string(id));
      return true;
    }
  }
  return false;
}

void MemoryStore::scan_newest_first(std::optional<std::uint64_t> before, std::optional<JobState>,
                                    std::size_t,
                                    const std::function<bool(const JobRecord&)>& visit) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = before ? by_sequence_.lower_bound(*before) : by_sequence_.end();
  while (it != by_sequence_.begin())
    if (!visit(jobs_.at((--it)->second))) return;
}

std::size_t MemoryStore::remember(const JobRecord& succeeded) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = cache_.find(succeeded.scenario_hash);
  if (found != cache_.end()) {
    cache_order_.erase(found->second);
    cache_.erase(found);
  }
  cache_order_.emplace_back(succeeded.scenario_hash, succeeded.id);
  cache_.emplace(succeeded.scenario_hash, std::prev(cache_order_.end()));
  return cache_.size();
}

void MemoryStore::forget_oldest_results(std::size_t count) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (; count > 0 && !cache_order_.empty(); --count) {
    cache_.erase(cache_order_.front().first);
    cache_order_.pop_front();
  }
}

std::optional<JobRecord> MemoryStore::remembered(std::uint64_t scenario_hash) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = cache_.find(scenario_hash);
  if (found == cache_.end()) return std::nullopt;
  const auto job = jobs_.find(found->second->second);
  if (job == jobs_.end()) return std::nullopt;
  return job->second;
}

std::vector<std::string> MemoryStore::expire(WallClock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> expired;
  for (const auto& [id, job] : jobs_)
    if (has_expired(job, options_.ttl, now)) expired.push_back(id);
  for (const std::string& id : expired) erase_locked(id);
  return expired;
}

StateCounts MemoryStore::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  StateCounts c;
  for (const auto& [id, job] : jobs_) ++c.by_state[static_cast<int>(job.state)];
  return c;
}

std::vector<JobRecord> MemoryStore::changes(const std::string& id, std::uint64_t after_version,
                                            Deadline deadline) const {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    const auto it = jobs_.find(id);
    if (it == jobs_.end()) return {};
    if (it->second.version > after_version) {
      JobRecord snapshot = it->second;
      snapshot.scenario.reset();
      snapshot.replans.clear();
      return {snapshot};
    }
    if (closed_ || changed_.wait_until(lock, deadline) == std::cv_status::timeout) return {};
  }
}

void MemoryStore::dequeue(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto it = queue_.begin(); it != queue_.end(); ++it)
    if (*it == id) {
      queue_.erase(it);
      return;
    }
}

std::optional<Lease> MemoryStore::take(Deadline deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!queued_.wait_until(lock, deadline, [&] { return closed_ || !queue_.empty(); }) || closed_)
    return std::nullopt;
  Lease lease{queue_.front(), {}, false};
  queue_.pop_front();
  return lease;
}

bool MemoryStore::renew(const Lease& lease) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = jobs_.find(lease.job_id);
  return it != jobs_.end() && runs_as_attempt(it->second, lease.attempt);
}

std::optional<std::size_t> MemoryStore::queue_position(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t i = 0; i < queue_.size(); ++i)
    if (queue_[i] == id) return i;
  return std::nullopt;
}

std::size_t MemoryStore::queue_depth() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return queue_.size();
}

void MemoryStore::close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
  }
  queued_.notify_all();
  changed_.notify_all();
}

}  // namespace buoyplan::service
