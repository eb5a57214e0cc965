// The queue part of a job store: delivery to workers, with leases. A worker takes a job,
// renews its lease while it solves, acknowledges it at the end; a job whose lease ran out
// is taken again by another worker. Positions are the store's answer.
#pragma once

#include <chrono>
#include <cstddef>
#include <optional>
#include <string>

namespace buoyplan::service {

// A job handed to a worker by JobQueue::take, held until ack.
struct Lease {
  std::string job_id;
  std::string token;         // the store's handle of the delivery (a stream entry id)
  bool redelivered = false;  // an earlier worker took it and went silent
  // The fencing token: the job's attempts once this delivery started it (the taker sets
  // it, JobManager::start; 0 until then). renew() and update_attempt() check it.
  int attempt = 0;
};

class JobQueue {
 public:
  using Deadline = std::chrono::steady_clock::time_point;
  virtual ~JobQueue() = default;

  // Forgets a queued job that will not run (cancelled); a lease of it may still come.
  virtual void dequeue(const std::string& id) = 0;
  // The next job for this worker, or a job whose worker's lease ran out; waits until
  // deadline for one (nullopt: none).
  virtual std::optional<Lease> take(Deadline deadline) = 0;
  // The worker still runs it: renews the lease and returns true while it is this
  // worker's. false when the lease is lost, for good: its delivery was taken over by
  // another worker, or sat idle for a whole lease (anyone may take it over now), or the
  // job no longer runs as lease.attempt. The worker must then stop and write nothing more.
  virtual bool renew(const Lease& lease) = 0;
  virtual void ack(const Lease& lease) = 0;  // the job has ended: never deliver it again
  virtual std::optional<std::size_t> queue_position(const std::string& id) const = 0;
  virtual std::size_t queue_depth() const = 0;
  // take() (and waiting for changes) returns at once from now on (this process is stopping).
  virtual void close() = 0;
};

}  // namespace buoyplan::service
