// Unit tests of service/http/byte_range: Range headers.
#include "tests/service/helpers.h"

TEST_CASE("a Range is one byte range, or the whole representation, or past its end") {
  const auto part = [](const std::string& range, std::size_t length) {
    const RangeAnswer a = answer_range({range, "", ""}, length);
    return a.kind == RangeAnswer::kPart    ? content_range(a, length)
           : a.kind == RangeAnswer::kWhole ? std::string("whole")
                                           : std::string("416 ") + content_range(a, length);
  };
  CHECK(part("bytes=0-9", 100) == "bytes 0-9/100");
  CHECK(part("bytes=90-", 100) == "bytes 90-99/100");
  CHECK(part("bytes=-10", 100) == "bytes 90-99/100");
  CHECK(part("bytes=-1000", 100) == "bytes 0-99/100");
  CHECK(part("bytes=50-99999999999999999999999", 100) == "bytes 50-99/100");
  CHECK(part("Bytes = 5-5 ,", 100) == "bytes 5-5/100");  // unit case, spaces, empty element
  CHECK(part("bytes=100-", 100) == "416 bytes */100");
  CHECK(part("bytes=99999999999999999999999-", 100) == "416 bytes */100");
  CHECK(part("bytes=-0", 100) == "416 bytes */100");
  CHECK(part("bytes=0-", 0) == "416 bytes */0");
  for (const char* ignored : {"", "bytes=0-1,5-6", "bytes=0-,0-", "items=0-5", "bytes=5-2",
                              "bytes=a-b", "bytes=", "bytes 0-5", "bytes=-", "bytes=1-2-3"})
    CHECK_MESSAGE(part(ignored, 100) == "whole", ignored);
  // If-Range: the part only while the representation is the one named.
  CHECK(answer_range({"bytes=0-9", "\"e1\"", "\"e1\""}, 100).kind == RangeAnswer::kPart);
  CHECK(answer_range({"bytes=0-9", "\"e2\"", "\"e1\""}, 100).kind == RangeAnswer::kWhole);
  CHECK(answer_range({"bytes=0-9", "Tue, 22 Dec 2026 10:00:00 GMT", ""}, 100).kind ==
        RangeAnswer::kWhole);
}
