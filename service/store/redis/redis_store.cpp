#include "service/store/redis/redis_store.h"

#include <unistd.h>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <vector>

#include "service/store/redis/codec.h"
#include "service/store/redis/url.h"

namespace buoyplan::service {
namespace {

using redis::Args;
using redis::entry_field;
using redis::Millis;
using redis::Reply;
using redis::to_ms;
using SteadyClock = std::chrono::steady_clock;

constexpr const char* kGroup = "workers";
constexpr int kUpdateRetries = 100;      // WATCH conflicts before giving up
constexpr long long kEventsKept = 2000;  // snapshots per job stream (progress included)
constexpr Millis kBlockSlice{1000};      // longest single blocking read

std::string job_key(const std::string& id) { return "bp:job:" + id; }
std::string events_key(const std::string& id) { return "bp:ev:" + id; }
std::string state_key(JobState s) { return std::string("bp:state:") + to_string(s); }
std::string idempotency_key(const std::string& k) { return "bp:key:" + k; }
const std::string kJobs = "bp:jobs", kFinished = "bp:finished", kSequence = "bp:seq",
                  kCache = "bp:cache", kCacheOrder = "bp:cache_order", kQueue = "bp:queue",
                  kQueued = "bp:queued", kSizes = "bp:sizes", kBytes = "bp:bytes";

std::string consumer_name() {
  char host[256] = "host";
  gethostname(host, sizeof host - 1);
  std::random_device rd;
  return std::string(host) + ":" + std::to_string(getpid()) + ":" + std::to_string(rd() % 100000);
}

const std::vector<ReplanRecord> kNoReplans;

// The commands that write a job's record, its indexes and its snapshot, after `before`
// (nullopt: a new job).
std::vector<Args> write_job(const JobRecord& job, const std::optional<JobRecord>& before,
                            Millis ttl) {
  const std::string key = job_key(job.id), seq = std::to_string(job.sequence);
  const std::string meta = record_to_meta(job);
  std::vector<Args> out;
  Args hset = {"HSET", key, "meta", meta};
  if (!before && job.scenario) hset.insert(hset.end(), {"scenario", *job.scenario});
  if (job.result && (!before || !before->result)) hset.insert(hset.end(), {"result", *job.result});
  if (!job.replans.empty() && !same_replans(job.replans, before ? before->replans : kNoReplans))
    hset.insert(hset.end(), {"replans", replans_to_text(job.replans)});
  out.push_back(hset);
  if (!before || before->state != job.state) {
    if (before) out.push_back({"ZREM", state_key(before->state), job.id});
    out.push_back({"ZADD", state_key(job.state), seq, job.id});
  }
  if (!before) out.push_back({"ZADD", kJobs, seq, job.id});
  out.push_back({"XADD", events_key(job.id), "MAXLEN", "~", std::to_string(kEventsKept),
                 "0-" + std::to_string(job.version), "job", meta});
  if (is_terminal(job.state) && (!before || !is_terminal(before->state))) {
    const std::string ms = std::to_string(ttl.count());
    out.push_back({"ZADD", kFinished, std::to_string(to_ms(expires_at(job, ttl))), job.id});
    out.push_back({"ZREM", kQueued, job.id});
    out.push_back({"PEXPIRE", key, ms});
    out.push_back({"PEXPIRE", events_key(job.id), ms});
    if (!job.idempotency_key.empty())
      out.push_back({"PEXPIRE", idempotency_key(job.idempotency_key), ms});
  }
  return out;
}

// The commands that move a job's entry in the byte count by delta.
std::vector<Args> count_bytes(const std::string& id, long long delta) {
  if (delta == 0) return {};
  const std::string d = std::to_string(delta);
  return {{"HINCRBY", kSizes, id, d}, {"INCRBY", kBytes, d}};
}

void append(std::vector<Args>& to, const std::vector<Args>& more) {
  to.insert(to.end(), more.begin(), more.end());
}

// The commands that store a new job: its record, its place in the queue when queued, its
// bytes.
std::vector<Args> new_job_commands(const JobRecord& job, Millis ttl) {
  std::vector<Args> commands = write_job(job, std::nullopt, ttl);
  if (job.state == JobState::kQueued) {
    commands.push_back({"ZADD", kQueued, std::to_string(job.sequence), job.id});
    commands.push_back({"XADD", kQueue, "*", "id", job.id});
  }
  append(commands, count_bytes(job.id, static_cast<long long>(stored_bytes(job))));
  return commands;
}

redis::Pool make_pool(const std::string& url, const StoreOptions& options) {
  if (options.max_connections == 0)
    throw std::invalid_argument("a Redis store needs at least one connection");
  return redis::Pool(redis::parse_url(url), options.timeout, options.max_connections);
}

}  // namespace

RedisStore::RedisStore(const std::string& url, const StoreOptions& options)
    : StoreBackend(options), consumer_(consumer_name()), pool_(make_pool(url, options)) {}

std::string RedisStore::check_health() {
  try {
    Connection c(pool_);
    const Reply r = c.run({"PING"});
    return r.str == "PONG" ? std::string() : "redis answered " + r.str;
  } catch (const StoreUnavailable& e) {
    return e.what();
  }
}

// --- records ----------------------------------------------------------------------------

std::optional<JobRecord> RedisStore::read_job(Connection& c, const std::string& id) const {
  return redis::decode_job(
      c.run({"HMGET", job_key(id), "meta", "scenario", "result", "replans"}));
}

// Claims job's Idempotency-Key; the job that holds it already, if any.
std::optional<JobRecord> RedisStore::claim_key(Connection& c, const JobRecord& job) const {
  const std::string key = idempotency_key(job.idempotency_key);
  if (!c.run({"SET", key, job.id, "NX"}).nil()) return std::nullopt;
  const Reply owner = c.run({"GET", key});
  if (!owner.nil())
    if (std::optional<JobRecord> existing = read_job(c, owner.str)) return existing;
  c.run({"SET", key, job.id});  // its job has expired or never got written: take it over
  return std::nullopt;
}

JobStore::InsertResult RedisStore::insert(JobRecord job) {
  Connection c(pool_);
  if (!job.idempotency_key.empty())
    if (std::optional<JobRecord> existing = claim_key(c, job))
      return {InsertStatus::kKeyExists, *existing};
  // With a byte limit, the count is read under WATCH: any replica's change of it before
  // EXEC makes this try again, so the sum never passes max_bytes by an insert.
  const bool watch_bytes = options_.max_bytes > 0;
  const auto watch = [&] {
    if (watch_bytes) c.run({"WATCH", kBytes});
  };
  const auto usage = [&] {
    const std::vector<Reply> held = c.pipeline({{"ZCARD", kJobs}, {"GET", kBytes}});
    const long long bytes = held[1].nil() ? 0 : std::stoll(held[1].str);
    return StoreUsage{static_cast<std::size_t>(held[0].integer),
                      static_cast<std::size_t>(std::max(bytes, 0LL))};
  };
  const auto evict = [&] {
    c.run({"UNWATCH"});
    const bool evicted = evict_oldest_finished(c);
    watch();
    return evicted;
  };
  const std::size_t need = stored_bytes(job);
  if (job.state == JobState::kQueued && !group_ready_) ensure_group(c);
  std::vector<Args> commands;
  for (int attempt = 0; attempt < kUpdateRetries; ++attempt) {
    watch();
    const InsertStatus room = make_room(options_, need, usage, evict);
    if (room != InsertStatus::kInserted) {
      c.run({"UNWATCH"});
      if (!job.idempotency_key.empty()) c.run({"DEL", idempotency_key(job.idempotency_key)});
      return {room, job};
    }
    if (commands.empty()) {
      job.sequence = static_cast<std::uint64_t>(c.run({"INCR", kSequence}).integer);
      job.version = 1;
      commands = new_job_commands(job, options_.ttl);
    }
    if (!c.transaction(commands).back().nil()) return {InsertStatus::kInserted, job};
  }
  throw StoreUnavailable("redis: the store's byte count kept changing under this insert");
}

bool RedisStore::evict_oldest_finished(Connection& c) const {
  const Reply oldest = c.run({"ZRANGE", kFinished, "0", "0"});
  if (oldest.elements.empty()) return false;
  forget_finished(c, oldest[0].str);
  return true;
}

void RedisStore::forget_finished(Connection& c, const std::string& id) const {
  // Its keys may have expired already (PEXPIRE): then only the indexes are left.
  const Reply meta = c.run({"HGET", job_key(id), "meta"});
  forget(c, id, meta.nil() ? std::string() : record_from_meta(meta.str).idempotency_key);
}

std::optional<JobRecord> RedisStore::get(const std::string& id) const {
  Connection c(pool_);
  return read_job(c, id);
}

std::optional<JobRecord> RedisStore::get_status(const std::string& id) const {
  Connection c(pool_);
  const Reply meta = c.run({"HGET", job_key(id), "meta"});
  if (meta.nil()) return std::nullopt;
  return record_from_meta(meta.str);
}

std::optional<JobRecord> RedisStore::find_by_idempotency_key(const std::string& key) const {
  Connection c(pool_);
  const Reply id = c.run({"GET", idempotency_key(key)});
  if (id.nil()) return std::nullopt;
  return read_job(c, id.str);
}

std::optional<JobRecord> RedisStore::replace(const std::string& id, const NextRecord& next_of) {
  Connection c(pool_);
  const std::string key = job_key(id);
  for (int attempt = 0; attempt < kUpdateRetries; ++attempt) {
    c.run({"WATCH", key});
    const std::optional<JobRecord> before = read_job(c, id);
    if (!before) {
      c.run({"UNWATCH"});
      return std::nullopt;
    }
    const std::optional<JobRecord> next = next_of(*before);
    if (!next) {
      c.run({"UNWATCH"});
      return before;
    }
    std::vector<Args> commands = write_job(*next, before, options_.ttl);
    append(commands, count_bytes(id, static_cast<long long>(stored_bytes(*next)) -
                                         static_cast<long long>(stored_bytes(*before))));
    // EXEC ran it; nil: another writer came first.
    if (!c.transaction(commands).back().nil()) return next;
  }
  throw StoreUnavailable("redis: job " + id + " kept changing under this update");
}

void RedisStore::forget(Connection& c, const std::string& id, const std::string& key) const {
  std::vector<Args> commands = {{"DEL", job_key(id), events_key(id)},
                                {"ZREM", kJobs, id},
                                {"ZREM", kFinished, id},
                                {"ZREM", kQueued, id}};
  for (JobState s : kAllJobStates) commands.push_back({"ZREM", state_key(s), id});
  if (!key.empty()) commands.push_back({"DEL", idempotency_key(key)});
  // The job's size is read under WATCH: of two replicas forgetting it at once (janitors),
  // one takes it off the count; the other's EXEC fails, and it finds no size left.
  for (int attempt = 0; attempt < kUpdateRetries; ++attempt) {
    c.run({"WATCH", kSizes});
    const Reply size = c.run({"HGET", kSizes, id});
    std::vector<Args> all = commands;
    if (!size.nil()) append(all, {{"HDEL", kSizes, id}, {"DECRBY", kBytes, size.str}});
    if (!c.transaction(all).back().nil()) return;
  }
  throw StoreUnavailable("redis: the store's sizes kept changing under forgetting job " + id);
}

std::optional<JobRecord> RedisStore::erase(const std::string& id) {
  Connection c(pool_);
  std::optional<JobRecord> job = read_job(c, id);
  if (job) forget(c, id, job->idempotency_key);
  return job;
}

void RedisStore::scan_newest_first(std::optional<std::uint64_t> before,
                                   std::optional<JobState> state, std::size_t batch,
                                   const std::function<bool(const JobRecord&)>& visit) const {
  Connection c(pool_);
  const std::string index = state ? state_key(*state) : kJobs;
  std::string from = before ? "(" + std::to_string(*before) : "+inf";
  // Ids whose job has expired but which the janitor has not removed yet are skipped, and
  // more are read in their place.
  for (;;) {
    const Reply ids = c.run({"ZREVRANGEBYSCORE", index, from, "-inf", "WITHSCORES", "LIMIT", "0",
                             std::to_string(batch)});
    std::vector<Args> reads;
    for (std::size_t i = 0; i < ids.elements.size(); i += 2)
      reads.push_back({"HMGET", job_key(ids[i].str), "meta"});
    if (reads.empty()) return;
    for (const Reply& m : c.pipeline(reads))
      if (const std::optional<JobRecord> job = redis::decode_job(m))
        if (!visit(*job)) return;
    if (reads.size() < batch) return;  // the index has no more
    from = "(" + ids.elements.back().str;
  }
}

StateCounts RedisStore::counts() const {
  Connection c(pool_);
  std::vector<Args> commands;
  for (JobState s : kAllJobStates) commands.push_back({"ZCARD", state_key(s)});
  const std::vector<Reply> replies = c.pipeline(commands);
  StateCounts out;
  for (std::size_t i = 0; i < replies.size(); ++i)
    out.by_state[i] = static_cast<std::size_t>(replies[i].integer);
  return out;
}

// --- the result cache -------------------------------------------------------------------

std::size_t RedisStore::remember(const JobRecord& succeeded) {
  Connection c(pool_);
  const std::string hash = std::to_string(succeeded.scenario_hash);
  const std::vector<Reply> replies =
      c.pipeline({{"HSET", kCache, hash, succeeded.id},
                  {"ZADD", kCacheOrder, std::to_string(to_ms(WallClock::now())), hash},
                  {"ZCARD", kCacheOrder}});
  return static_cast<std::size_t>(replies.back().integer);
}

void RedisStore::forget_oldest_results(std::size_t count) {
  Connection c(pool_);
  const Reply oldest = c.run({"ZPOPMIN", kCacheOrder, std::to_string(count)});
  std::vector<Args> forget;
  for (std::size_t i = 0; i < oldest.elements.size(); i += 2)
    forget.push_back({"HDEL", kCache, oldest[i].str});
  if (!forget.empty()) c.pipeline(forget);
}

std::optional<JobRecord> RedisStore::remembered(std::uint64_t scenario_hash) const {
  Connection c(pool_);
  const Reply id = c.run({"HGET", kCache, std::to_string(scenario_hash)});
  if (id.nil()) return std::nullopt;
  return read_job(c, id.str);
}

// --- caps and eviction ------------------------------------------------------------------

std::vector<std::string> RedisStore::expire(WallClock::time_point now) {
  Connection c(pool_);
  const Reply due =
      c.run({"ZRANGEBYSCORE", kFinished, "-inf", std::to_string(to_ms(now)), "LIMIT", "0", "500"});
  std::vector<std::string> expired;
  for (const Reply& id : due.elements) {
    forget_finished(c, id.str);
    expired.push_back(id.str);
  }
  return expired;
}

// --- the change feed --------------------------------------------------------------------

std::vector<JobRecord> RedisStore::changes(const std::string& id, std::uint64_t after_version,
                                           Deadline deadline) const {
  Connection c(pool_);
  c.set_timeout(kBlockSlice + options_.timeout);
  std::vector<JobRecord> out;
  while (out.empty() && !closed_) {
    const auto left = std::chrono::duration_cast<Millis>(deadline - SteadyClock::now());
    const std::vector<Reply> replies =
        c.pipeline({{"EXISTS", job_key(id)},
                    {"XREAD", "COUNT", "500", "BLOCK",
                     std::to_string(std::clamp(left, Millis(1), kBlockSlice).count()), "STREAMS",
                     events_key(id), "0-" + std::to_string(after_version)}});
    if (replies[0].integer == 0) break;  // deleted or expired
    if (!replies[1].nil())
      for (const Reply& entry : replies[1][0][1].elements)
        out.push_back(record_from_meta(entry_field(entry, "job")));
    if (SteadyClock::now() >= deadline) break;
  }
  c.set_timeout(options_.timeout);
  return out;
}

// --- the queue --------------------------------------------------------------------------

void RedisStore::ensure_group(Connection& c) const {
  const Reply r = c.run({"XGROUP", "CREATE", kQueue, kGroup, "0", "MKSTREAM"}, true);
  if (r.error() && r.str.rfind("BUSYGROUP", 0) != 0)
    throw StoreUnavailable("redis: " + r.str + " (XGROUP CREATE)");
  group_ready_ = true;
}

void RedisStore::dequeue(const std::string& id) {
  Connection c(pool_);
  c.run({"ZREM", kQueued, id});
}

std::optional<Lease> RedisStore::take(Deadline deadline) {
  Connection c(pool_);
  while (!closed_) {
    // First a job whose worker went silent for a whole lease, then a new one.
    Reply claimed = c.run({"XAUTOCLAIM", kQueue, kGroup, consumer_,
                           std::to_string(options_.lease.count()), "0-0", "COUNT", "1"},
                          true);
    if (claimed.error() && claimed.str.rfind("NOGROUP", 0) == 0) {
      ensure_group(c);  // a Redis that lost its data (no AOF) comes back without the group
      continue;
    }
    if (claimed.error()) throw StoreUnavailable("redis: " + claimed.str + " (XAUTOCLAIM)");
    if (claimed.elements.size() > 1)
      for (const Reply& entry : claimed[1].elements)
        if (!entry.nil() && entry.type == REDIS_REPLY_ARRAY && entry.elements.size() == 2)
          return Lease{entry_field(entry, "id"), entry[0].str, true};

    const auto left = std::chrono::duration_cast<Millis>(deadline - SteadyClock::now());
    if (left <= Millis(0)) return std::nullopt;
    const Millis block = std::min(left, kBlockSlice);
    c.set_timeout(block + options_.timeout);
    const Reply read = c.run({"XREADGROUP", "GROUP", kGroup, consumer_, "COUNT", "1", "BLOCK",
                              std::to_string(block.count()), "STREAMS", kQueue, ">"},
                             true);
    c.set_timeout(options_.timeout);
    if (read.error() && read.str.rfind("NOGROUP", 0) == 0) {
      ensure_group(c);
      continue;
    }
    if (read.error()) throw StoreUnavailable("redis: " + read.str + " (XREADGROUP)");
    if (read.nil() || read.elements.empty()) continue;
    const Reply& entry = read[0][1][0];
    Lease lease{entry_field(entry, "id"), entry[0].str, false};
    c.run({"ZREM", kQueued, lease.job_id});
    return lease;
  }
  return std::nullopt;
}

bool RedisStore::renew(const Lease& lease) {
  // XCLAIM of our own entry resets its idle time; only while the lease holds, checked in
  // one atomic step: the entry is still this consumer's (another worker takes it over
  // after a pause or an outage longer than the lease), it has not sat idle for a whole
  // lease (XAUTOCLAIM may take it any moment: the holder gives it up rather than race),
  // and the job still runs as the lease's attempt (this very process may have taken it
  // again after an outage: same consumer, next attempt).
  static const std::string script = R"(
    local p = redis.call('XPENDING', KEYS[1], ARGV[1], ARGV[3], ARGV[3], 1)
    if #p ~= 1 or p[1][2] ~= ARGV[2] or p[1][3] >= tonumber(ARGV[4]) then return 0 end
    local meta = redis.call('HGET', KEYS[2], 'meta')
    if not meta then return 0 end
    local job = cjson.decode(meta)
    if job.state ~= 'running' or job.attempts ~= tonumber(ARGV[5]) then return 0 end
    redis.call('XCLAIM', KEYS[1], ARGV[1], ARGV[2], 0, ARGV[3], 'JUSTID')
    return 1)";
  Connection c(pool_);
  const Reply r =
      c.run({"EVAL", script, "2", kQueue, job_key(lease.job_id), kGroup, consumer_, lease.token,
             std::to_string(options_.lease.count()), std::to_string(lease.attempt)});
  return r.integer == 1;
}

void RedisStore::ack(const Lease& lease) {
  if (lease.token.empty()) return;
  Connection c(pool_);
  c.pipeline({{"XACK", kQueue, kGroup, lease.token}, {"XDEL", kQueue, lease.token}});
}

std::optional<std::size_t> RedisStore::queue_position(const std::string& id) const {
  Connection c(pool_);
  const Reply r = c.run({"ZRANK", kQueued, id});
  if (r.nil()) return std::nullopt;
  return static_cast<std::size_t>(r.integer);
}

std::size_t RedisStore::queue_depth() const {
  Connection c(pool_);
  return static_cast<std::size_t>(c.run({"ZCARD", kQueued}).integer);
}

}  // namespace buoyplan::service
