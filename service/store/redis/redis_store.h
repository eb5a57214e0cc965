// The shared job store: Redis 7 through hiredis, for any number of API replicas and
// workers. Every replica answers from here alone. Keys (prefix bp:):
//   job:{id}      hash: meta (the record as JSON, redis/codec.h), scenario, result
//   ev:{id}       stream of the job's snapshots, entry id 0-{version}: long-polls and event
//                 streams block on it (XREAD), Last-Event-ID resumes from it on any replica
//   jobs, state:{s}  sorted sets of ids by sequence: listing and paging, counts
//   finished      sorted set of ids by expiry time: the janitor's TTL
//   key:{k}       Idempotency-Key -> id;  cache, cache_order: the result cache
//   queue         stream with consumer group "workers": delivery, leases (pending entries,
//                 renewed by XCLAIM, taken over by XAUTOCLAIM), XACK at the end; a lease
//                 idle for a whole lease is lost: renewable no more, claimable by any
//   queued        sorted set of queued ids by sequence: positions and depth
//   sizes, bytes  hash of id -> stored_bytes() of the job, and their sum (--max-store-bytes)
// A change of a job is WATCH/MULTI/EXEC on job:{id}: the record, its indexes and its
// snapshot change together. Finished jobs' keys get the TTL (PEXPIRE) as well. The byte
// count changes in the same transactions; an insert WATCHes it, so that the sum of every
// replica's jobs stays within max_bytes. Each operation holds one pooled connection.
#pragma once

#include <atomic>
#include <memory>
#include <string>

#include "service/store/redis/client.h"
#include "service/store/store_backend.h"

namespace buoyplan::service {

class RedisStore final : public StoreBackend {
 public:
  // url: redis://HOST:PORT[/DB] or unix:///PATH[?db=DB]. Throws std::invalid_argument for a
  // bad URL. Does not connect yet: a store that is down at start is a store that is down
  // (503), not a process that will not start.
  RedisStore(const std::string& url, const StoreOptions& options);

  // Records: each write one WATCH/MULTI/EXEC on job:{id}, retried on a concurrent write.
  InsertResult insert(JobRecord job) override;
  std::optional<JobRecord> erase(const std::string& id) override;
  // Records: read from job:{id}; a status leaves the scenario and result texts there.
  std::optional<JobRecord> get(const std::string& id) const override;
  std::optional<JobRecord> get_status(const std::string& id) const override;
  std::optional<JobRecord> find_by_idempotency_key(const std::string& key) const override;
  StateCounts counts() const override;  // ZCARDs of the state indexes

  // The queue: a stream read by a consumer group; a lease is a pending entry.
  std::optional<Lease> take(Deadline deadline) override;
  bool renew(const Lease& lease) override;
  void ack(const Lease& lease) override;
  void dequeue(const std::string& id) override;
  std::optional<std::size_t> queue_position(const std::string& id) const override;
  std::size_t queue_depth() const override;
  void close() override { closed_ = true; }

  // The change feed: XREAD on ev:{id}, every snapshot since after_version.
  std::vector<JobRecord> changes(const std::string& id, std::uint64_t after_version,
                                 Deadline deadline) const override;
  // Upkeep: expire() reads the finished index (keys PEXPIRE too); health is a PING.
  std::vector<std::string> expire(WallClock::time_point now) override;
  std::string check_health() override;
  bool shared() const override { return true; }

 private:
  using Connection = redis::Connection;

  // StoreBackend's primitives: a job replaced by WATCH/MULTI/EXEC, jobs scanned from the
  // jobs or state:{s} index in batches; the result cache is cache (fingerprint -> id) and
  // cache_order (fingerprints by the time remembered).
  std::optional<JobRecord> replace(const std::string& id, const NextRecord& next) override;
  void scan_newest_first(std::optional<std::uint64_t> before, std::optional<JobState> state,
                         std::size_t batch,
                         const std::function<bool(const JobRecord&)>& visit) const override;
  std::size_t remember(const JobRecord& succeeded) override;
  void forget_oldest_results(std::size_t count) override;
  std::optional<JobRecord> remembered(std::uint64_t scenario_hash) const override;

  // Steps of the operations above, on the connection the operation holds.
  std::optional<JobRecord> claim_key(Connection& c, const JobRecord& job) const;
  std::optional<JobRecord> read_job(Connection& c, const std::string& id) const;
  void ensure_group(Connection& c) const;
  void forget(Connection& c, const std::string& id, const std::string& idempotency_key) const;
  void forget_finished(Connection& c, const std::string& id) const;
  bool evict_oldest_finished(Connection& c) const;  // false when no job has finished

  const std::string consumer_;  // this process's name in the consumer group
  mutable redis::Pool pool_;
  std::atomic<bool> closed_{false};
  mutable std::atomic<bool> group_ready_{false};  // the consumer group exists (as far as known)
};

}  // namespace buoyplan::service
