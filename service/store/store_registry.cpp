#include "service/store/store_registry.h"

#include <stdexcept>

#include "service/store/memory_store.h"
#include "service/store/redis/redis_store.h"

namespace buoyplan::service {
namespace {

using Factory = std::unique_ptr<JobStore> (*)(const std::string& url, const StoreOptions&);

std::unique_ptr<JobStore> memory_store(const std::string&, const StoreOptions& options) {
  return std::make_unique<MemoryStore>(options);
}
std::unique_ptr<JobStore> redis_store(const std::string& url, const StoreOptions& options) {
  return std::make_unique<RedisStore>(url, options);
}

struct Backend {
  const char* scheme;  // of the URLs it takes
  Factory make;
};
const Backend kBackends[] = {
    {"memory", memory_store},
    {"redis", redis_store},
    {"unix", redis_store},  // Redis on a unix socket
};

// "redis" of redis://HOST; a URL without "://" is all scheme ("memory").
std::string scheme_of(const std::string& url) { return url.substr(0, url.find("://")); }

}  // namespace

std::unique_ptr<JobStore> make_store(const std::string& url, const StoreOptions& options) {
  for (const Backend& backend : kBackends)
    if (scheme_of(url) == backend.scheme) return backend.make(url, options);
  throw std::invalid_argument("store URL must be memory, redis://HOST:PORT[/DB] or unix:///PATH");
}

}  // namespace buoyplan::service
