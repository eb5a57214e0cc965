// api/json_scan: the streaming count that gates a body before its document is built.
#include <doctest/doctest.h>

#include <string>

#include "api/json_scan.h"
#include "api/scenario_json.h"

using buoyplan::api::InvalidInput;
using buoyplan::api::JsonScan;
using buoyplan::api::JsonScanLimits;
using buoyplan::api::scan_json;

namespace {

const JsonScanLimits kRoomy{1000, 1000};

std::string repeated(const std::string& item, int times) {
  std::string out;
  for (int i = 0; i < times; ++i) out += (i ? "," : "") + item;
  return out;
}

}  // namespace

TEST_CASE("scan_json counts every value and key, and passes what is within its limits") {
  const JsonScan scan =
      scan_json(R"({"buoys": [{"position": [0, 1], "data_bits": 5}], "x": null})", kRoomy);
  // root, 2 keys, buoys, buoy, 2 keys, position, 0, 1, 5, null
  CHECK(scan.values == 12);
  CHECK(scan.malformed.empty());
  CHECK(!scan.long_array);
  CHECK(!scan.values_passed_at);
}

TEST_CASE("scan_json names the first long array, with all its entries, at its pointer") {
  const std::string text =
      R"({"a/b": [{"c~": [)" + repeated("[]", 5) + "]}], \"buoys\": [" + repeated("{}", 7) + "]}";
  const JsonScan scan = scan_json(text, {1000, 4});
  REQUIRE(scan.long_array);
  CHECK(scan.long_array->pointer == "/a~1b/0/c~0");
  CHECK(scan.long_array->items == 5);
  CHECK(!scan.values_passed_at);
  // Arrays of 4 entries are within the limit; the longer /buoys ends later.
  CHECK(!scan_json(R"({"buoys": [1, 2, 3, 4]})", {1000, 4}).long_array);
  CHECK(scan_json("[" + repeated("1", 9) + "]", {1000, 4}).long_array->pointer.empty());
}

TEST_CASE("scan_json says where the count passed its limit, and counts on to the end") {
  const std::string text = R"({"buoys": [], "notes": {"a": 1, "b": [)" + repeated("{}", 50) + "]}}";
  const JsonScan scan = scan_json(text, {10, 1000});
  REQUIRE(scan.values_passed_at);
  CHECK(*scan.values_passed_at == "/notes/b");
  CHECK(scan.values == 59);
  CHECK(!scan_json(text, {59, 1000}).values_passed_at);
  CHECK(scan_json(text, {58, 1000}).values_passed_at);
  // A key counts: the tenth value is the key k4.
  CHECK(*scan_json(R"({"a":{"k1":1,"k2":2,"k3":3,"k4":4,"k5":5,"k6":6}})", {9, 1000})
             .values_passed_at == "/a");
}

TEST_CASE("scan_json reports malformed text as parse_json_text does, past any limit") {
  for (const std::string& text : {"[" + repeated("{}", 100), std::string("{\"a\": 1e400}"),
                                  std::string("[1] 2"), std::string("")}) {
    const JsonScan scan = scan_json(text, {10, 10});
    CAPTURE(text);
    REQUIRE(!scan.malformed.empty());
    try {
      buoyplan::api::parse_json_text(text);
      FAIL("parsed");
    } catch (const InvalidInput& e) {
      REQUIRE(e.errors.size() == 1);
      CHECK(e.errors[0].message == scan.malformed);
    }
  }
}
