// api/json_scan: the streaming count that gates a body before its document is built.
#include <doctest/doctest.h>

#include <string>
#include <vector>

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

TEST_CASE("scan_json lets an array it names hold more, up to its own limit, and no other") {
  const JsonScanLimits limits{1000, 2, {{"/wind/samples", 5}}};
  const auto at = [](const std::string& text, const JsonScanLimits& l) {
    return scan_json(text, l).long_array;
  };
  CHECK(!at(R"({"wind": {"samples": [1, 2, 3, 4, 5]}})", limits));
  const auto six = at(R"({"wind": {"samples": [1, 2, 3, 4, 5, 6]}})", limits);
  REQUIRE(six);
  CHECK(six->pointer == "/wind/samples");
  CHECK(six->items == 6);
  // The same length elsewhere, even under the named array, is held to max_items.
  CHECK(at(R"({"wind": {"others": [1, 2, 3]}})", limits)->pointer == "/wind/others");
  CHECK(at(R"({"wind": {"samples": [[1, 2, 3]]}})", limits)->pointer == "/wind/samples/0");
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

TEST_CASE("scan_json names each key given again in one object, by its pointer") {
  CHECK(scan_json(R"({"a": 1, "b": {"a": 2}, "c": [{"a": 3}, {"a": 4}]})", kRoomy)
            .duplicate_keys.empty());  // one key in different objects is no repeat
  const JsonScan scan = scan_json(
      R"({"a": 1, "b": {"x/y": 2, "x/y": 3}, "c": [{}, {"k": 1, "k": 2}], "a": 5})", kRoomy);
  CHECK(scan.duplicate_keys == std::vector<std::string>{"/b/x~1y", "/c/1/k", "/a"});
  const JsonScan many = scan_json("{" + repeated(R"("k": 0)", 30) + "}", kRoomy);
  CHECK(many.duplicate_keys.size() == JsonScan::kMaxDuplicateKeys);
  // Past its limit the body is refused anyway: the gate keeps no more keys.
  CHECK(scan_json(R"({"a": 1, "b": 2, "a": 3})", {3, 1000}).duplicate_keys.empty());
  CHECK(scan_json(R"({"a": 1, "b": 2, "a": 3})", {7, 1000}).duplicate_keys.size() == 1);
}

TEST_CASE("parse_json_text refuses a key given twice, and malformed text, as different errors") {
  try {
    buoyplan::api::parse_json_text(R"({"buoys": [{"id": "a", "id": "b"}]})");
    FAIL("a key given twice was taken");
  } catch (const buoyplan::api::MalformedJson&) {
    FAIL("a key given twice is JSON, not malformed text");
  } catch (const InvalidInput& e) {
    REQUIRE(e.errors.size() == 1);
    CHECK(e.errors[0].pointer == "/buoys/0/id");
  }
  CHECK_THROWS_AS(buoyplan::api::parse_json_text(R"({"a": })"), buoyplan::api::MalformedJson);
  CHECK_THROWS_AS(buoyplan::api::parse_json_text("[1e400]"), buoyplan::api::MalformedJson);
  CHECK(buoyplan::api::parse_json_text(R"({"a": {"a": 1}})")["a"]["a"] == 1);
}
