#include "service/store/redis/client.h"

#include <utility>

#include "service/store/job_store.h"

namespace buoyplan::service::redis {
namespace {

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

// hiredis's argv form of one command.
struct Argv {
  explicit Argv(const Args& args) {
    for (const std::string& a : args) {
      pointers.push_back(a.data());
      lengths.push_back(a.size());
    }
  }
  int count() const { return static_cast<int>(pointers.size()); }
  std::vector<const char*> pointers;
  std::vector<std::size_t> lengths;
};

}  // namespace

std::string entry_field(const Reply& entry, const std::string& field) {
  const Reply& fields = entry[1];
  for (std::size_t i = 0; i + 1 < fields.elements.size(); i += 2)
    if (fields[i].str == field) return fields[i + 1].str;
  return {};
}

// --- the pool ---------------------------------------------------------------------------

Pool::Pool(Endpoint endpoint, Millis timeout, std::size_t max_connections)
    : endpoint_(std::move(endpoint)), timeout_(timeout), max_connections_(max_connections) {}

Pool::~Pool() {
  for (redisContext* c : idle_) redisFree(c);
}

redisContext* Pool::connect() const {
  const timeval tv = to_timeval(timeout_);
  redisContext* c = endpoint_.path.empty()
                        ? redisConnectWithTimeout(endpoint_.host.c_str(), endpoint_.port, tv)
                        : redisConnectUnixWithTimeout(endpoint_.path.c_str(), tv);
  if (!c) throw StoreUnavailable("redis: cannot allocate a connection");
  if (c->err) {
    const std::string why = c->errstr;
    redisFree(c);
    throw StoreUnavailable("redis unreachable: " + why);
  }
  redisSetTimeout(c, tv);
  if (endpoint_.db != 0) {
    const std::string db = std::to_string(endpoint_.db);
    Argv argv({"SELECT", db});
    auto* r = static_cast<redisReply*>(
        redisCommandArgv(c, argv.count(), argv.pointers.data(), argv.lengths.data()));
    const bool ok = r && r->type != REDIS_REPLY_ERROR;
    if (r) freeReplyObject(r);
    if (!ok) {
      redisFree(c);
      throw StoreUnavailable("redis: SELECT " + db + " failed");
    }
  }
  return c;
}

redisContext* Pool::acquire() {
  std::unique_lock<std::mutex> lock(mutex_);
  const bool free = returned_.wait_for(lock, timeout_,
                                       [&] { return !idle_.empty() || lent_ < max_connections_; });
  if (!free)
    throw StoreUnavailable("redis: all " + std::to_string(max_connections_) +
                           " connections stayed busy for " + std::to_string(timeout_.count()) +
                           " ms");
  ++lent_;
  if (!idle_.empty()) {
    redisContext* c = idle_.back();
    idle_.pop_back();
    return c;
  }
  lock.unlock();  // connecting takes a round trip: others may use the pool meanwhile
  try {
    return connect();
  } catch (...) {
    lock.lock();
    --lent_;
    returned_.notify_one();
    throw;
  }
}

void Pool::release(redisContext* c) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    --lent_;
    idle_.push_back(c);
  }
  returned_.notify_one();
}

void Pool::drop(redisContext* c) {
  redisFree(c);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    --lent_;
  }
  returned_.notify_one();
}

std::size_t Pool::open_connections() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return lent_ + idle_.size();
}

// --- one connection ---------------------------------------------------------------------

Connection::~Connection() {
  if (broken_)
    pool_.drop(c_);
  else
    pool_.release(c_);
}

Reply Connection::run(const Args& args, bool errors_ok) {
  Argv argv(args);
  auto* r = static_cast<redisReply*>(
      redisCommandArgv(c_, argv.count(), argv.pointers.data(), argv.lengths.data()));
  return take(r, args, errors_ok);
}

std::vector<Reply> Connection::pipeline(const std::vector<Args>& commands) {
  for (const Args& args : commands) {
    Argv argv(args);
    redisAppendCommandArgv(c_, argv.count(), argv.pointers.data(), argv.lengths.data());
  }
  std::vector<Reply> out;
  for (const Args& args : commands) {
    void* r = nullptr;
    if (redisGetReply(c_, &r) != REDIS_OK) r = nullptr;
    out.push_back(take(static_cast<redisReply*>(r), args, false));
  }
  return out;
}

std::vector<Reply> Connection::transaction(std::vector<Args> commands) {
  commands.insert(commands.begin(), Args{"MULTI"});
  commands.push_back({"EXEC"});
  return pipeline(commands);
}

void Connection::set_timeout(Millis t) { redisSetTimeout(c_, to_timeval(t)); }

Reply Connection::take(redisReply* r, const Args& args, bool errors_ok) {
  if (!r) {
    broken_ = true;
    throw StoreUnavailable("redis: " + std::string(c_->errstr[0] ? c_->errstr : "no reply") + " (" +
                           args[0] + ")");
  }
  Reply out = copy_reply(r);
  freeReplyObject(r);
  if (out.error() && !errors_ok) {
    // LOADING (a restart reading its AOF), READONLY, OOM...: the store is not usable now.
    throw StoreUnavailable("redis: " + out.str + " (" + args[0] + ")");
  }
  return out;
}

}  // namespace buoyplan::service::redis
