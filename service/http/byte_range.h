// Range requests (RFC 9110 14): which part of a representation a GET asks for. No HTTP
// library here: send_ranged (respond.h) answers what this decides, for the representations
// that are worth fetching in parts (the static files, /openapi.yaml, job results).
//
// One range at most. A Range of several ranges is answered with the whole representation
// (RFC 9110 14.2 lets a server ignore Range), so that an answer is never larger than the
// representation: httplib 0.11.4 built every part of a multipart/byteranges answer (2 600
// ranges of a 7.9 KB header made 216 MB).
#pragma once

#include <cstddef>
#include <string>

namespace buoyplan::service {

struct RangeRequest {
  std::string range;     // the Range header ("" when none)
  std::string if_range;  // the If-Range header ("" when none)
  std::string etag;      // the representation's strong ETag ("" when it has none)
};

struct RangeAnswer {
  enum Kind { kWhole, kPart, kUnsatisfiable } kind = kWhole;
  std::size_t first = 0, length = 0;  // of a kPart: bytes [first, first + length)
};

// kWhole for no Range, a unit other than bytes, a malformed or multiple range, or an
// If-Range that does not name the representation's ETag (a date never does: there is no
// Last-Modified); kUnsatisfiable for one range that starts past the end (or a suffix of 0).
RangeAnswer answer_range(const RangeRequest& request, std::size_t length);

// "bytes FIRST-LAST/LENGTH" of a part, or "bytes */LENGTH" for kUnsatisfiable.
std::string content_range(const RangeAnswer& answer, std::size_t length);

}  // namespace buoyplan::service
