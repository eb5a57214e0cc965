// Unit tests of service/store/redis/client: the connection pool's bound, on a real
// redis-server (redis_server.h).
#include <doctest/doctest.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "service/store/redis/client.h"
#include "service/store/redis/url.h"
#include "tests/service/store/redis_server.h"

using namespace buoyplan::service;
using namespace std::chrono_literals;

TEST_CASE("the Redis pool opens at most its connections; a caller waits for a free one") {
  auto& server = testing::RedisServerProcess::instance();
  redis::Pool pool(redis::parse_url(server.url_of_new_database()), 2000ms, 2);
  auto first = std::make_unique<redis::Connection>(pool);
  auto second = std::make_unique<redis::Connection>(pool);
  CHECK(pool.open_connections() == 2);
  // None comes back within the timeout: the store is unavailable (503), not a third opened.
  CHECK_THROWS_AS(redis::Connection{pool}, StoreUnavailable);
  CHECK(pool.open_connections() == 2);

  // One comes back while a caller waits: the caller gets that one.
  std::string answer;
  std::thread waiting([&] {
    redis::Connection third(pool);
    answer = third.run({"PING"}).str;
  });
  std::this_thread::sleep_for(50ms);
  second.reset();
  waiting.join();
  CHECK(answer == "PONG");
  CHECK(pool.open_connections() == 2);
  CHECK(first->run({"PING"}).str == "PONG");
}
