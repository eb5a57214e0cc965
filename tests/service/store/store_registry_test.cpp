// Unit tests of service/store/store_registry: a store by URL scheme, one row per backend.
#include <doctest/doctest.h>

#include <stdexcept>

#include "service/store/store_registry.h"

using namespace buoyplan::service;

TEST_CASE("make_store builds the backend its URL's scheme names, and refuses the others") {
  CHECK(!make_store("memory", StoreOptions{})->shared());
  // Redis stores connect only when used: building one needs no server.
  CHECK(make_store("redis://127.0.0.1:6379/3", StoreOptions{})->shared());
  CHECK(make_store("unix:///run/redis.sock", StoreOptions{})->shared());
  CHECK_THROWS_AS(make_store("postgres://x", StoreOptions{}), std::invalid_argument);
  CHECK_THROWS_AS(make_store("memoryless", StoreOptions{}), std::invalid_argument);
  CHECK_THROWS_AS(make_store("", StoreOptions{}), std::invalid_argument);
}
