// Unit tests of service/http/params: the number parsing of the HTTP layer.
#include "service/http/params.h"
#include "tests/service/helpers.h"

TEST_CASE("Params: numbers, integers and counts are read whole, or not at all") {
  CHECK(parse_number("2.5") == 2.5);
  CHECK(parse_number("1e3") == 1000);
  CHECK(!parse_number(""));
  CHECK(!parse_number("2s"));
  CHECK(parse_integer("-7") == -7);
  CHECK(!parse_integer("7.0"));
  CHECK(!parse_integer("99999999999999999999"));  // out of range, not saturated
  CHECK(parse_digits("18446744073709551615") == UINT64_MAX);
  CHECK(!parse_digits("18446744073709551616"));
  for (const char* not_a_count : {"", "-1", "+1", " 1", "1 ", "0x1"}) {
    CAPTURE(not_a_count);
    CHECK(!parse_digits(not_a_count));
  }
  CHECK(bad_parameter("limit", "must be 1").code == ProblemCode::kInvalidParameter);
}
