// The embedded job store: everything in this process's memory, behind one mutex; the
// queue is a deque, leases are implicit (a worker of this process cannot go silent alone:
// a lease is lost only when its job no longer runs as the lease's attempt).
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <list>
#include <map>
#include <mutex>
#include <unordered_map>

#include "service/store/store_backend.h"

namespace buoyplan::service {

class MemoryStore final : public StoreBackend {
 public:
  // Of the options: capacity, ttl, cache_entries and max_bytes (no lease: a worker of
  // this process cannot go silent alone; no connections).
  explicit MemoryStore(const StoreOptions& options);

  // Records: written under the mutex, the indexes and the byte count with them.
  InsertResult insert(JobRecord job) override;
  std::optional<JobRecord> erase(const std::string& id) override;
  // Records: copied out under the mutex; a status is the whole job (it costs no more).
  std::optional<JobRecord> get(const std::string& id) const override;
  std::optional<JobRecord> get_status(const std::string& id) const override { return get(id); }
  std::optional<JobRecord> find_by_idempotency_key(const std::string& key) const override;
  StateCounts counts() const override;
  std::size_t bytes() const;  // what the stored texts take now

  // The queue: a deque; a lease is held while its job runs as the lease's attempt.
  std::optional<Lease> take(Deadline deadline) override;
  bool renew(const Lease& lease) override;
  void ack(const Lease&) override {}
  void dequeue(const std::string& id) override;
  std::optional<std::size_t> queue_position(const std::string& id) const override;
  std::size_t queue_depth() const override;
  void close() override;

  // The change feed: a condition variable, and the latest snapshot only.
  std::vector<JobRecord> changes(const std::string& id, std::uint64_t after_version,
                                 Deadline deadline) const override;
  // Upkeep: expire() looks at every job (insert() makes room: store_policy.h); always up.
  std::vector<std::string> expire(WallClock::time_point now) override;
  std::string check_health() override { return {}; }
  bool shared() const override { return false; }

 private:
  // StoreBackend's primitives: a job replaced and the jobs scanned under the mutex; the
  // result cache a list, least recently remembered first.
  std::optional<JobRecord> replace(const std::string& id, const NextRecord& next) override;
  // Every job is at hand: no index of a state, no batches.
  void scan_newest_first(std::optional<std::uint64_t> before, std::optional<JobState>, std::size_t,
                         const std::function<bool(const JobRecord&)>& visit) const override;
  std::size_t remember(const JobRecord& succeeded) override;
  void forget_oldest_results(std::size_t count) override;
  std::optional<JobRecord> remembered(std::uint64_t scenario_hash) const override;

  bool evict_one_finished();  // the oldest finished job; false when there is none
  void erase_locked(const std::string& id);

  std::size_t bytes_ = 0;  // stored_bytes() of every job

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;  // a job changed, or the store closed
  std::condition_variable queued_;           // a job was queued, or the store closed
  bool closed_ = false;
  std::deque<std::string> queue_;
  std::uint64_t next_sequence_ = 1;
  std::unordered_map<std::string, JobRecord> jobs_;
  std::map<std::uint64_t, std::string> by_sequence_;     // oldest first
  std::unordered_map<std::string, std::string> by_key_;  // Idempotency-Key -> id
  // Result cache, least recently remembered first.
  std::list<std::pair<std::uint64_t, std::string>> cache_order_;
  std::unordered_map<std::uint64_t, std::list<std::pair<std::uint64_t, std::string>>::iterator>
      cache_;
};

}  // namespace buoyplan::service
