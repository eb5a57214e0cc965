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

TEST_CASE("the registry says which --store URLs a backend takes, and names every form") {
  CHECK(takes_store_url("memory"));
  CHECK(takes_store_url("redis://127.0.0.1:6379"));
  CHECK(takes_store_url("unix:///run/redis.sock"));
  // A scheme without its address, or a bare name with one, is no backend's URL.
  CHECK(!takes_store_url("redis"));
  CHECK(!takes_store_url("memory://"));
  CHECK(!takes_store_url("rediss://127.0.0.1"));
  CHECK_THROWS_AS(make_store("redis", StoreOptions{}), std::invalid_argument);
  CHECK(store_url_forms() == "memory, redis://HOST:PORT[/DB] or unix:///PATH[?db=DB]");
}
