#include "service/store/redis/url.h"

#include "solver/number_text.h"

#include <stdexcept>

namespace buoyplan::service::redis {
namespace {

int parse_int(const std::string& text, const std::string& what) {
  const std::optional<long long> x = integer_from_text(text);
  if (!x || *x < 0 || *x > 65535)
    throw std::invalid_argument("store URL: bad " + what + " \"" + text + "\"");
  return static_cast<int>(*x);
}

Endpoint parse_unix_url(const std::string& url) {
  Endpoint e;
  e.path = url.substr(7);
  if (const auto q = e.path.find("?db="); q != std::string::npos) {
    e.db = parse_int(e.path.substr(q + 4), "db");
    e.path.resize(q);
  }
  if (e.path.empty() || e.path[0] != '/')
    throw std::invalid_argument("store URL: unix:// needs an absolute path");
  return e;
}

Endpoint parse_tcp_url(const std::string& url) {
  Endpoint e;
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

}  // namespace

Endpoint parse_url(const std::string& url) {
  if (url.rfind("unix://", 0) == 0) return parse_unix_url(url);
  if (url.rfind("redis://", 0) == 0) return parse_tcp_url(url);
  throw std::invalid_argument("store URL must start with redis:// or unix://");
}

}  // namespace buoyplan::service::redis
