#include "service/store/store_registry.h"

#include <iterator>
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
  const char* scheme;  // of the URLs it takes: SCHEME://..., or the bare name when form is it
  const char* form;    // the URLs it takes, as messages and --help show them
  Factory make;
};
const Backend kBackends[] = {
    {"memory", "memory", memory_store},
    {"redis", "redis://HOST:PORT[/DB]", redis_store},
    {"unix", "unix:///PATH[?db=DB]", redis_store},  // Redis on a unix socket
};

bool takes(const Backend& backend, const std::string& url) {
  const std::string scheme = backend.scheme;
  if (scheme == backend.form) return url == scheme;
  return url.rfind(scheme + "://", 0) == 0;
}

const Backend* backend_of(const std::string& url) {
  for (const Backend& backend : kBackends)
    if (takes(backend, url)) return &backend;
  return nullptr;
}

}  // namespace

bool takes_store_url(const std::string& url) { return backend_of(url) != nullptr; }

const std::string& store_url_forms() {
  static const std::string forms = [] {
    std::string out;
    const std::size_t n = std::size(kBackends);
    for (std::size_t i = 0; i < n; ++i)
      out += (i == 0 ? "" : i + 1 == n ? " or " : ", ") + std::string(kBackends[i].form);
    return out;
  }();
  return forms;
}

std::unique_ptr<JobStore> make_store(const std::string& url, const StoreOptions& options) {
  if (const Backend* backend = backend_of(url)) return backend->make(url, options);
  throw std::invalid_argument("store URL must be " + store_url_forms());
}

}  // namespace buoyplan::service
