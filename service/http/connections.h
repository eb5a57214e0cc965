// The door's plain structs: what the connection guard (service/http/http_limits.h) is set to,
// and what it has counted, as /metrics shows it. Apart from http_limits.h, so that the wiring,
// metrics and the job code need no HTTP library.
#pragma once

#include <cstddef>
#include <cstdint>

namespace buoyplan::service {

struct ConnectionLimits {
  int max_connections = 512;     // open at once; beyond, idle keep-alives are closed, then 503
  double header_timeout_s = 10;  // from accept (or the end of the last answer) to the headers
  double body_timeout_s = 30;    // from the headers to the end of the body
  double keep_alive_s = 10;      // httplib's own idle limit, before the next request's headers
  int retry_after_s = 2;         // of the 503 to a connection over the cap
};

struct ConnectionCounts {
  std::uint64_t accepted = 0;
  std::uint64_t refused = 0;      // over the cap with no idle connection to close: 503
  std::uint64_t timed_out = 0;    // cut by the header or body deadline
  std::uint64_t idle_closed = 0;  // idle keep-alives closed to make room
  std::size_t open = 0;
};

}  // namespace buoyplan::service
