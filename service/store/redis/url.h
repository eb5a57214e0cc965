// Where a Redis server is: redis://HOST:PORT[/DB] or unix:///PATH[?db=DB].
#pragma once

#include <string>

namespace buoyplan::service::redis {

struct Endpoint {
  std::string host, path;  // path: a unix socket's (then host is empty)
  int port = 6379;
  int db = 0;
};

// Throws std::invalid_argument (naming what is wrong) for a URL of neither form.
Endpoint parse_url(const std::string& url);

}  // namespace buoyplan::service::redis
