#include "service/store/redis_store.h"

#include <hiredis.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <random>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

namespace buoyplan::service {
namespace {

using Json = nlohmann::json;
using Args = std::vector<std::string>;
using Millis = std::chrono::milliseconds;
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

// A reply, copied out of hiredis's tree.
struct Reply {
  int type = REDIS_REPLY_NIL;
  long long integer = 0;
  std::string str;
  std::vector<Reply> elements;

  bool nil() const { return type == REDIS_REPLY_NIL; }
  bool error() const { return type == REDIS_REPLY_ERROR; }
  const Reply& operator[](std::size_t i) const { return elements.at(i); }
};

Reply copy_reply(const redisReply* r) {
  Reply out;
  out.type = r->type;
  out.integer = r->integer;
  if (r->str) out.str.assign(r->str, r->len);
  for (std::size_t i = 0; i < r->elements; ++i) out.elements.push_back(copy_reply(r->element[i]));
  return out;
}

timeval to_timeval(Millis m) {
  return {static_cast<time_t>(m.count() / 1000), static_cast<suseconds_t>(m.count() % 1000 * 1000)};
}

std::int64_t to_ms(WallClock::time_point t) {
  return std::chrono::duration_cast<Millis>(t.time_since_epoch()).count();
}
WallClock::time_point from_ms(std::int64_t ms) { return WallClock::time_point(Millis(ms)); }

// Where the server is: redis://HOST:PORT[/DB] or unix:///PATH[?db=DB].
struct Endpoint {
  std::string host, path;
  int port = 6379;
  int db = 0;
};

int parse_int(const std::string& text, const std::string& what) {
  char* end = nullptr;
  const long x = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || x < 0 || x > 65535)
    throw std::invalid_argument("store URL: bad " + what + " \"" + text + "\"");
  return static_cast<int>(x);
}

Endpoint parse_url(const std::string& url) {
  Endpoint e;
  if (url.rfind("unix://", 0) == 0) {
    e.path = url.substr(7);
    if (const auto q = e.path.find("?db="); q != std::string::npos) {
      e.db = parse_int(e.path.substr(q + 4), "db");
      e.path.resize(q);
    }
    if (e.path.empty() || e.path[0] != '/')
      throw std::invalid_argument("store URL: unix:// needs an absolute path");
    return e;
  }
  if (url.rfind("redis://", 0) != 0)
    throw std::invalid_argument("store URL must start with redis:// or unix://");
  std::string rest = url.substr(8);
  if (const auto slash = rest.find('/'); slash != std::string::npos) {
    if (slash + 1 < rest.size()) e.db = parse_int(rest.substr(slash + 1), "db");
    rest.resize(slash);
  }
  if (const auto colon = rest.rfind(':'); colon != std::string::npos) {
    e.port = parse_int(rest.substr(colon + 1), "port");
    rest.resize(colon);
  }
  if (rest.empty()) throw std::invalid_argument("store URL: no host");
  e.host = rest;
  return e;
}

std::string consumer_name() {
  char host[256] = "host";
  gethostname(host, sizeof host - 1);
  std::random_device rd;
  return std::string(host) + ":" + std::to_string(getpid()) + ":" + std::to_string(rd() % 100000);
}

Json time_or_null(const std::optional<WallClock::time_point>& t) {
  return t ? Json(to_ms(*t)) : Json(nullptr);
}
std::optional<WallClock::time_point> time_from(const Json& j) {
  if (!j.is_number_integer()) return std::nullopt;
  return from_ms(j.get<std::int64_t>());
}

// Stands for a result text a snapshot leaves out (JobStore::changes).
const std::shared_ptr<const std::string> kResultLeftOut = std::make_shared<const std::string>();

}  // namespace

std::string record_to_meta(const JobRecord& j) {
  Json out = {{"id", j.id},
              {"sequence", j.sequence},
              {"version", j.version},
              {"state", to_string(j.state)},
              {"created_at", to_ms(j.created_at)},
              {"started_at", time_or_null(j.started_at)},
              {"finished_at", time_or_null(j.finished_at)},
              {"cancel_requested", j.cancel_requested},
              {"cached", j.cached},
              {"attempts", j.attempts},
              {"owner", j.owner},
              {"idempotency_key", j.idempotency_key},
              {"body_hash", j.body_hash},
              {"scenario_hash", j.scenario_hash},
              {"has_result", static_cast<bool>(j.result)},
              {"plan_status", j.plan_status},
              {"energy_J", j.energy_J ? Json(*j.energy_J) : Json(nullptr)}};
  if (j.progress) {
    out["progress"] = {
        {"phase", j.progress->phase},
        {"iteration", j.progress->iteration},
        {"best_energy_J",
         j.progress->best_energy_J ? Json(*j.progress->best_energy_J) : Json(nullptr)},
        {"elapsed_s", j.progress->elapsed_s}};
  }
  if (j.error) out["error"] = {{"code", j.error->code}, {"message", j.error->message}};
  return out.dump(-1, ' ', false, Json::error_handler_t::replace);
}

JobRecord record_from_meta(const std::string& meta) {
  const Json m = Json::parse(meta);
  JobRecord j;
  j.id = m.at("id").get<std::string>();
  j.sequence = m.at("sequence").get<std::uint64_t>();
  j.version = m.at("version").get<std::uint64_t>();
  j.state = job_state_from_string(m.at("state").get<std::string>()).value_or(JobState::kFailed);
  j.created_at = from_ms(m.at("created_at").get<std::int64_t>());
  j.started_at = time_from(m.at("started_at"));
  j.finished_at = time_from(m.at("finished_at"));
  j.cancel_requested = m.at("cancel_requested").get<bool>();
  j.cached = m.at("cached").get<bool>();
  j.attempts = m.value("attempts", 0);
  j.owner = m.value("owner", "");  // records written before keys had none
  j.idempotency_key = m.at("idempotency_key").get<std::string>();
  j.body_hash = m.at("body_hash").get<std::uint64_t>();
  j.scenario_hash = m.at("scenario_hash").get<std::uint64_t>();
  if (m.value("has_result", false)) j.result = kResultLeftOut;
  j.plan_status = m.at("plan_status").get<std::string>();
  if (m.at("energy_J").is_number()) j.energy_J = m.at("energy_J").get<double>();
  if (m.contains("progress")) {
    const Json& p = m["progress"];
    JobProgress progress;
    progress.phase = p.at("phase").get<std::string>();
    progress.iteration = p.at("iteration").get<int>();
    if (p.at("best_energy_J").is_number())
      progress.best_energy_J = p["best_energy_J"].get<double>();
    progress.elapsed_s = p.at("elapsed_s").get<double>();
    j.progress = progress;
  }
  if (m.contains("error"))
    j.error = JobError{m["error"].at("code").get<std::string>(),
                       m["error"].at("message").get<std::string>()};
  return j;
}

// --- connections ------------------------------------------------------------------------

// Idle connections, reused; one that failed is dropped, and the next use connects anew:
// that is the whole reconnect logic, and it makes a Redis restart invisible but for the
// requests during the outage (StoreUnavailable: 503).
struct RedisStore::Pool {
  Endpoint endpoint;
  Millis timeout;
  std::mutex mutex;
  std::vector<redisContext*> idle;

  ~Pool() {
    for (redisContext* c : idle) redisFree(c);
  }

  redisContext* connect() {
    const timeval tv = to_timeval(timeout);
    redisContext* c = endpoint.path.empty()
                          ? redisConnectWithTimeout(endpoint.host.c_str(), endpoint.port, tv)
                          : redisConnectUnixWithTimeout(endpoint.path.c_str(), tv);
    if (!c) throw StoreUnavailable("redis: cannot allocate a connection");
    if (c->err) {
      const std::string why = c->errstr;
      redisFree(c);
      throw StoreUnavailable("redis unreachable: " + why);
    }
    redisSetTimeout(c, tv);
    if (endpoint.db != 0) {
      const std::string db = std::to_string(endpoint.db);
      const char* argv[] = {"SELECT", db.c_str()};
      const std::size_t len[] = {6, db.size()};
      auto* r = static_cast<redisReply*>(redisCommandArgv(c, 2, argv, len));
      const bool ok = r && r->type != REDIS_REPLY_ERROR;
      if (r) freeReplyObject(r);
      if (!ok) {
        redisFree(c);
        throw StoreUnavailable("redis: SELECT " + db + " failed");
      }
    }
    return c;
  }

  redisContext* acquire() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (!idle.empty()) {
        redisContext* c = idle.back();
        idle.pop_back();
        return c;
      }
    }
    return connect();
  }
  void release(redisContext* c) {
    std::lock_guard<std::mutex> lock(mutex);
    idle.push_back(c);
  }
};

namespace {

// One connection for a sequence of commands (a transaction needs one), returned to the
// pool when it worked, dropped when it failed.
class Connection {
 public:
  explicit Connection(RedisStore::Pool& pool) : pool_(pool), c_(pool.acquire()) {}
  ~Connection() {
    if (!c_) return;
    if (broken_)
      redisFree(c_);
    else
      pool_.release(c_);
  }
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // Throws StoreUnavailable when the connection fails or Redis answers an error (unless
  // errors_ok: then the error reply is returned).
  Reply run(const Args& args, bool errors_ok = false) {
    std::vector<const char*> argv;
    std::vector<std::size_t> len;
    for (const std::string& a : args) {
      argv.push_back(a.data());
      len.push_back(a.size());
    }
    auto* r = static_cast<redisReply*>(
        redisCommandArgv(c_, static_cast<int>(args.size()), argv.data(), len.data()));
    return take(r, args, errors_ok);
  }

  // Sends every command, then reads every reply: one round trip.
  std::vector<Reply> pipeline(const std::vector<Args>& commands) {
    for (const Args& args : commands) {
      std::vector<const char*> argv;
      std::vector<std::size_t> len;
      for (const std::string& a : args) {
        argv.push_back(a.data());
        len.push_back(a.size());
      }
      redisAppendCommandArgv(c_, static_cast<int>(args.size()), argv.data(), len.data());
    }
    std::vector<Reply> out;
    for (const Args& args : commands) {
      void* r = nullptr;
      if (redisGetReply(c_, &r) != REDIS_OK) r = nullptr;
      out.push_back(take(static_cast<redisReply*>(r), args, false));
    }
    return out;
  }

  void set_timeout(Millis t) { redisSetTimeout(c_, to_timeval(t)); }

 private:
  Reply take(redisReply* r, const Args& args, bool errors_ok) {
    if (!r) {
      broken_ = true;
      throw StoreUnavailable("redis: " + std::string(c_->errstr[0] ? c_->errstr : "no reply") +
                             " (" + args[0] + ")");
    }
    Reply out = copy_reply(r);
    freeReplyObject(r);
    if (out.error() && !errors_ok) {
      // LOADING (a restart reading its AOF), READONLY, OOM...: the store is not usable now.
      throw StoreUnavailable("redis: " + out.str + " (" + args[0] + ")");
    }
    return out;
  }

  RedisStore::Pool& pool_;
  redisContext* c_;
  bool broken_ = false;
};

// HMGET job:{id} meta scenario result -> the record (scenario and result when asked).
std::optional<JobRecord> decode_job(const Reply& fields) {
  if (fields.elements.empty() || fields[0].nil()) return std::nullopt;
  JobRecord job = record_from_meta(fields[0].str);
  if (fields.elements.size() > 1 && !fields[1].nil())
    job.scenario = std::make_shared<const std::string>(fields[1].str);
  job.result.reset();
  if (fields.elements.size() > 2 && !fields[2].nil())
    job.result = std::make_shared<const std::string>(fields[2].str);
  return job;
}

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
    const auto ends = job.finished_at.value_or(WallClock::now()) + ttl;
    out.push_back({"ZADD", kFinished, std::to_string(to_ms(ends)), job.id});
    out.push_back({"ZREM", kQueued, job.id});
    out.push_back({"PEXPIRE", key, ms});
    out.push_back({"PEXPIRE", events_key(job.id), ms});
    if (!job.idempotency_key.empty())
      out.push_back({"PEXPIRE", idempotency_key(job.idempotency_key), ms});
  }
  return out;
}

std::vector<Reply> transaction(Connection& c, std::vector<Args> commands) {
  commands.insert(commands.begin(), Args{"MULTI"});
  commands.push_back({"EXEC"});
  return c.pipeline(commands);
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

// A stream entry [id, [field, value, ...]] -> the value of `field`.
std::string entry_field(const Reply& entry, const std::string& field) {
  const Reply& fields = entry[1];
  for (std::size_t i = 0; i + 1 < fields.elements.size(); i += 2)
    if (fields[i].str == field) return fields[i + 1].str;
  return {};
}

}  // namespace

// --- the store --------------------------------------------------------------------------

RedisStore::RedisStore(RedisOptions options)
    : options_(std::move(options)), consumer_(consumer_name()), pool_(std::make_unique<Pool>()) {
  pool_->endpoint = parse_url(options_.url);
  pool_->timeout = options_.timeout;
}

RedisStore::~RedisStore() = default;

std::string RedisStore::check_health() {
  try {
    Connection c(*pool_);
    const Reply r = c.run({"PING"});
    return r.str == "PONG" ? std::string() : "redis answered " + r.str;
  } catch (const StoreUnavailable& e) {
    return e.what();
  }
}

JobStore::InsertResult RedisStore::insert(JobRecord job) {
  Connection c(*pool_);
  if (!job.idempotency_key.empty()) {
    const std::string key = idempotency_key(job.idempotency_key);
    const Reply claimed = c.run({"SET", key, job.id, "NX"});
    if (claimed.nil()) {
      const Reply owner = c.run({"GET", key});
      if (!owner.nil())
        if (std::optional<JobRecord> existing = get(owner.str))
          return {InsertStatus::kKeyExists, *existing};
      c.run({"SET", key, job.id});  // its job has expired or never got written: take it over
    }
  }
  const auto refuse = [&](InsertStatus status) {
    if (!job.idempotency_key.empty()) c.run({"DEL", idempotency_key(job.idempotency_key)});
    return InsertResult{status, job};
  };
  if (static_cast<std::size_t>(c.run({"ZCARD", kJobs}).integer) >= options_.capacity &&
      !evict_oldest_finished())
    return refuse(InsertStatus::kFull);
  job.sequence = static_cast<std::uint64_t>(c.run({"INCR", kSequence}).integer);
  job.version = 1;
  std::vector<Args> commands = write_job(job, std::nullopt, options_.ttl);
  if (job.state == JobState::kQueued) {
    commands.push_back({"ZADD", kQueued, std::to_string(job.sequence), job.id});
    commands.push_back({"XADD", kQueue, "*", "id", job.id});
  }
  const auto need = static_cast<long long>(stored_bytes(job));
  append(commands, count_bytes(job.id, need));
  if (job.state == JobState::kQueued && !group_ready_) ensure_group();
  if (options_.max_bytes == 0) {
    transaction(c, commands);
    return {InsertStatus::kInserted, job};
  }
  // The count is read under WATCH: any replica's change of it before EXEC makes this try
  // again, so the sum never passes max_bytes by an insert.
  for (int attempt = 0; attempt < kUpdateRetries; ++attempt) {
    c.run({"WATCH", kBytes});
    const Reply held = c.run({"GET", kBytes});
    if ((held.nil() ? 0 : std::stoll(held.str)) + need >
        static_cast<long long>(options_.max_bytes)) {
      c.run({"UNWATCH"});
      if (!evict_oldest_finished()) return refuse(InsertStatus::kNoBytes);
      continue;
    }
    if (!transaction(c, commands).back().nil()) return {InsertStatus::kInserted, job};
  }
  throw StoreUnavailable("redis: the store's byte count kept changing under this insert");
}

bool RedisStore::evict_oldest_finished() {
  Connection c(*pool_);
  const Reply oldest = c.run({"ZRANGE", kFinished, "0", "0"});
  if (oldest.elements.empty()) return false;
  forget_finished(oldest[0].str);
  return true;
}

void RedisStore::forget_finished(const std::string& id) const {
  Connection c(*pool_);
  // Its keys may have expired already (PEXPIRE): then only the indexes are left.
  const Reply meta = c.run({"HGET", job_key(id), "meta"});
  forget(id, meta.nil() ? std::string() : record_from_meta(meta.str).idempotency_key);
}

std::optional<JobRecord> RedisStore::get(const std::string& id) const {
  Connection c(*pool_);
  return decode_job(c.run({"HMGET", job_key(id), "meta", "scenario", "result"}));
}

std::optional<JobRecord> RedisStore::get_status(const std::string& id) const {
  Connection c(*pool_);
  const Reply meta = c.run({"HGET", job_key(id), "meta"});
  if (meta.nil()) return std::nullopt;
  return record_from_meta(meta.str);
}

std::optional<JobRecord> RedisStore::find_by_idempotency_key(const std::string& key) const {
  Connection c(*pool_);
  const Reply id = c.run({"GET", idempotency_key(key)});
  if (id.nil()) return std::nullopt;
  return get(id.str);
}

std::optional<JobRecord> RedisStore::update(const std::string& id,
                                            const std::function<bool(JobRecord&)>& change) {
  Connection c(*pool_);
  const std::string key = job_key(id);
  for (int attempt = 0; attempt < kUpdateRetries; ++attempt) {
    c.run({"WATCH", key});
    const std::optional<JobRecord> before =
        decode_job(c.run({"HMGET", key, "meta", "scenario", "result"}));
    if (!before) {
      c.run({"UNWATCH"});
      return std::nullopt;
    }
    JobRecord next = *before;
    if (!change(next)) {
      c.run({"UNWATCH"});
      return before;
    }
    next.id = before->id;  // identity and order are the store's
    next.sequence = before->sequence;
    next.version = before->version + 1;
    std::vector<Args> commands = write_job(next, before, options_.ttl);
    append(commands, count_bytes(id, static_cast<long long>(stored_bytes(next)) -
                                         static_cast<long long>(stored_bytes(*before))));
    const std::vector<Reply> replies = transaction(c, commands);
    if (!replies.back().nil()) return next;  // EXEC ran it; nil: another writer came first
  }
  throw StoreUnavailable("redis: job " + id + " kept changing under this update");
}

void RedisStore::forget(const std::string& id, const std::string& key) const {
  Connection c(*pool_);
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
    if (!transaction(c, all).back().nil()) return;
  }
  throw StoreUnavailable("redis: the store's sizes kept changing under forgetting job " + id);
}

std::optional<JobRecord> RedisStore::erase(const std::string& id) {
  std::optional<JobRecord> job = get(id);
  if (job) forget(id, job->idempotency_key);
  return job;
}

JobPage RedisStore::list(std::size_t limit, std::optional<std::uint64_t> before,
                         std::optional<JobState> state) const {
  Connection c(*pool_);
  const std::string index = state ? state_key(*state) : kJobs;
  std::string from = before ? "(" + std::to_string(*before) : "+inf";
  JobPage page;
  // Ids whose job has expired but which the janitor has not removed yet are skipped, and
  // more are read in their place.
  for (;;) {
    const std::size_t want = limit + 1 - page.jobs.size();
    const Reply ids = c.run({"ZREVRANGEBYSCORE", index, from, "-inf", "WITHSCORES", "LIMIT", "0",
                             std::to_string(want)});
    std::vector<Args> reads;
    for (std::size_t i = 0; i < ids.elements.size(); i += 2)
      reads.push_back({"HMGET", job_key(ids[i].str), "meta"});
    if (reads.empty()) return page;
    for (const Reply& m : c.pipeline(reads)) {
      std::optional<JobRecord> job = decode_job(m);
      if (!job || (state && job->state != *state)) continue;
      if (page.jobs.size() == limit) {
        page.next = page.jobs.back().sequence;  // there is at least one more
        return page;
      }
      page.jobs.push_back(std::move(*job));
    }
    if (reads.size() < want) return page;  // the index has no more
    from = "(" + ids.elements.back().str;
  }
}

void RedisStore::remember_result(const JobRecord& succeeded) {
  if (options_.cache_entries == 0) return;
  Connection c(*pool_);
  const std::string hash = std::to_string(succeeded.scenario_hash);
  c.pipeline({{"HSET", kCache, hash, succeeded.id},
              {"ZADD", kCacheOrder, std::to_string(to_ms(WallClock::now())), hash}});
  const long long over =
      c.run({"ZCARD", kCacheOrder}).integer - static_cast<long long>(options_.cache_entries);
  if (over <= 0) return;
  const Reply oldest = c.run({"ZPOPMIN", kCacheOrder, std::to_string(over)});
  for (std::size_t i = 0; i < oldest.elements.size(); i += 2)
    c.run({"HDEL", kCache, oldest[i].str});
}

std::optional<JobRecord> RedisStore::find_result(std::uint64_t scenario_hash,
                                                 const std::string& scenario) const {
  if (options_.cache_entries == 0) return std::nullopt;
  Connection c(*pool_);
  const Reply id = c.run({"HGET", kCache, std::to_string(scenario_hash)});
  if (id.nil()) return std::nullopt;
  const std::optional<JobRecord> job = get(id.str);
  if (!job || job->state != JobState::kSucceeded || !job->result || !job->scenario ||
      *job->scenario != scenario)
    return std::nullopt;
  return job;
}

std::vector<std::string> RedisStore::expire(WallClock::time_point now) {
  Connection c(*pool_);
  const Reply due =
      c.run({"ZRANGEBYSCORE", kFinished, "-inf", std::to_string(to_ms(now)), "LIMIT", "0", "500"});
  std::vector<std::string> expired;
  for (const Reply& id : due.elements) {
    forget_finished(id.str);
    expired.push_back(id.str);
  }
  return expired;
}

StateCounts RedisStore::counts() const {
  Connection c(*pool_);
  std::vector<Args> commands;
  for (JobState s : kAllJobStates) commands.push_back({"ZCARD", state_key(s)});
  const std::vector<Reply> replies = c.pipeline(commands);
  StateCounts out;
  for (std::size_t i = 0; i < replies.size(); ++i)
    out.by_state[i] = static_cast<std::size_t>(replies[i].integer);
  return out;
}

std::vector<JobRecord> RedisStore::changes(const std::string& id, std::uint64_t after_version,
                                           Deadline deadline) const {
  Connection c(*pool_);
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

void RedisStore::ensure_group() const {
  Connection c(*pool_);
  const Reply r = c.run({"XGROUP", "CREATE", kQueue, kGroup, "0", "MKSTREAM"}, true);
  if (r.error() && r.str.rfind("BUSYGROUP", 0) != 0)
    throw StoreUnavailable("redis: " + r.str + " (XGROUP CREATE)");
  group_ready_ = true;
}

void RedisStore::dequeue(const std::string& id) {
  Connection c(*pool_);
  c.run({"ZREM", kQueued, id});
}

std::optional<Lease> RedisStore::take(Deadline deadline) {
  Connection c(*pool_);
  while (!closed_) {
    // First a job whose worker went silent for a whole lease, then a new one.
    Reply claimed = c.run({"XAUTOCLAIM", kQueue, kGroup, consumer_,
                           std::to_string(options_.lease.count()), "0-0", "COUNT", "1"},
                          true);
    if (claimed.error() && claimed.str.rfind("NOGROUP", 0) == 0) {
      ensure_group();  // a Redis that lost its data (no AOF) comes back without the group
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
      ensure_group();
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
  Connection c(*pool_);
  const Reply r =
      c.run({"EVAL", script, "2", kQueue, job_key(lease.job_id), kGroup, consumer_, lease.token,
             std::to_string(options_.lease.count()), std::to_string(lease.attempt)});
  return r.integer == 1;
}

void RedisStore::ack(const Lease& lease) {
  if (lease.token.empty()) return;
  Connection c(*pool_);
  c.pipeline({{"XACK", kQueue, kGroup, lease.token}, {"XDEL", kQueue, lease.token}});
}

std::optional<std::size_t> RedisStore::queue_position(const std::string& id) const {
  Connection c(*pool_);
  const Reply r = c.run({"ZRANK", kQueued, id});
  if (r.nil()) return std::nullopt;
  return static_cast<std::size_t>(r.integer);
}

std::size_t RedisStore::queue_depth() const {
  Connection c(*pool_);
  return static_cast<std::size_t>(c.run({"ZCARD", kQueued}).integer);
}

}  // namespace buoyplan::service
