// httplib's request and response, declared: a header that only passes them on needs not
// include httplib.h (which breaks Eigen, and is slow to compile).
#pragma once

namespace httplib {
struct Request;
struct Response;
}  // namespace httplib
