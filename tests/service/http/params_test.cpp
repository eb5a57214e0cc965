// Unit tests of service/http/params: counts and parameter errors (numbers: tests/unit/number_text_test.cpp).
#include "service/http/params.h"
#include "tests/service/helpers.h"

TEST_CASE("Params: counts are read whole, or not at all") {
  CHECK(parse_digits("18446744073709551615") == UINT64_MAX);
  CHECK(!parse_digits("18446744073709551616"));
  for (const char* not_a_count : {"", "-1", "+1", " 1", "1 ", "0x1"}) {
    CAPTURE(not_a_count);
    CHECK(!parse_digits(not_a_count));
  }
  CHECK(bad_parameter("limit", "must be 1").code == ProblemCode::kInvalidParameter);
}
