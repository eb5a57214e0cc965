// What the connection guard (service/http/http_limits.h) has counted, as /metrics shows it.
// A plain struct of its own, so that metrics and the job code need no HTTP library.
#pragma once

#include <cstddef>
#include <cstdint>

namespace buoyplan::service {

struct ConnectionCounts {
  std::uint64_t accepted = 0;
  std::uint64_t refused = 0;      // over the cap with no idle connection to close: 503
  std::uint64_t timed_out = 0;    // cut by the header or body deadline
  std::uint64_t idle_closed = 0;  // idle keep-alives closed to make room
  std::size_t open = 0;
};

}  // namespace buoyplan::service
