// The hiredis client: replies copied out of hiredis's tree, a bounded pool of connections,
// and a connection borrowed from it for a sequence of commands (a transaction needs one).
// A caller holds one connection at a time: with a bounded pool, a caller that waits for a
// second while holding a first can wait for itself.
#pragma once

#include <hiredis.h>

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <string>
#include <vector>

#include "service/store/redis/url.h"

namespace buoyplan::service::redis {

using Args = std::vector<std::string>;
using Millis = std::chrono::milliseconds;

struct Reply {
  int type = REDIS_REPLY_NIL;
  long long integer = 0;
  std::string str;
  std::vector<Reply> elements;

  bool nil() const { return type == REDIS_REPLY_NIL; }
  bool error() const { return type == REDIS_REPLY_ERROR; }
  const Reply& operator[](std::size_t i) const { return elements.at(i); }
};

// A stream entry [id, [field, value, ...]] -> the value of `field` ("" when it has none).
std::string entry_field(const Reply& entry, const std::string& field);

// At most max_connections open at once, idle ones reused; one that failed is dropped, and
// the next use connects anew: that is the whole reconnect logic, and it makes a Redis
// restart invisible but for the requests during the outage (StoreUnavailable: 503).
class Pool {
 public:
  // Does not connect yet: a store that is down at start is a store that is down.
  Pool(Endpoint endpoint, Millis timeout, std::size_t max_connections);
  ~Pool();
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;

  // An idle connection, or a new one while fewer than max_connections are open; else
  // waits up to the timeout for one to come back (StoreUnavailable when none does).
  redisContext* acquire();
  void release(redisContext* c);  // it worked: idle again
  void drop(redisContext* c);     // it failed: closed, its place free

  std::size_t open_connections() const;  // lent and idle
  Millis timeout() const { return timeout_; }

 private:
  redisContext* connect() const;

  const Endpoint endpoint_;
  const Millis timeout_;
  const std::size_t max_connections_;
  mutable std::mutex mutex_;
  std::condition_variable returned_;  // a connection came back (or its place is free)
  std::vector<redisContext*> idle_;
  std::size_t lent_ = 0;
};

// One connection of the pool, returned to it when it worked, dropped when it failed.
class Connection {
 public:
  explicit Connection(Pool& pool) : pool_(pool), c_(pool.acquire()) {}
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // Throws StoreUnavailable when the connection fails or Redis answers an error (unless
  // errors_ok: then the error reply is returned).
  Reply run(const Args& args, bool errors_ok = false);
  // Sends every command, then reads every reply: one round trip.
  std::vector<Reply> pipeline(const std::vector<Args>& commands);
  // MULTI, the commands, EXEC in one round trip; the last reply is EXEC's (nil: a WATCHed
  // key changed, and nothing ran).
  std::vector<Reply> transaction(std::vector<Args> commands);
  void set_timeout(Millis t);

 private:
  Reply take(redisReply* r, const Args& args, bool errors_ok);

  Pool& pool_;
  redisContext* c_;
  bool broken_ = false;
};

}  // namespace buoyplan::service::redis
