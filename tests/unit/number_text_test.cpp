// Unit tests of solver/number_text.h: numbers read back from text, whole or not at all (the
// command line, queries and store URLs of every layer read them here).
#include <doctest/doctest.h>

#include "solver/number_text.h"

using buoyplan::integer_from_text;
using buoyplan::number_from_text;

TEST_CASE("numbers and integers are read whole, or not at all") {
  CHECK(number_from_text("2.5") == 2.5);
  CHECK(number_from_text("1e3") == 1000);
  CHECK(!number_from_text(""));
  CHECK(!number_from_text("2s"));
  CHECK(!number_from_text("1e999"));  // past a double: refused, not infinity
  CHECK(integer_from_text("-7") == -7);
  CHECK(!integer_from_text("7.0"));
  CHECK(!integer_from_text("99999999999999999999"));  // out of range, not saturated
}
