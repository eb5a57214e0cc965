// Unit tests of service/http/params: counts and parameter errors (numbers: tests/unit/number_text_test.cpp).
#include "service/http/params.h"
#include "tests/service/helpers.h"

#include <httplib.h>

TEST_CASE("Params: counts are read whole, or not at all") {
  CHECK(parse_digits("18446744073709551615") == UINT64_MAX);
  CHECK(!parse_digits("18446744073709551616"));
  for (const char* not_a_count : {"", "-1", "+1", " 1", "1 ", "0x1"}) {
    CAPTURE(not_a_count);
    CHECK(!parse_digits(not_a_count));
  }
  CHECK(bad_parameter("limit", "must be 1").code == ProblemCode::kInvalidParameter);
}

namespace {
httplib::Request with_name(const std::string& name) {
  httplib::Request req;
  req.params.emplace("name", name);
  return req;
}
}  // namespace

TEST_CASE("Params: a job's name is printable UTF-8 within its bytes, or a problem naming it") {
  CHECK(job_name_query(httplib::Request(), 100).empty());  // none given: no name
  CHECK(job_name_query(with_name("North survey #2"), 100) == "North survey #2");
  CHECK(job_name_query(with_name("Bou\xc3\xa9\xe2\x82\xac \xf0\x9f\x9b\xa9"), 100) ==
        "Bou\xc3\xa9\xe2\x82\xac \xf0\x9f\x9b\xa9");  // 2-, 3- and 4-byte characters
  CHECK(job_name_query(with_name(std::string(100, 'x')), 100).size() == 100);
  for (const std::string bad : {std::string(), std::string(101, 'x'), std::string("tab\there"),
                                std::string("new\nline"), std::string("del\x7f"),
                                std::string("c1 \xc2\x85"), std::string("cut \xc3"),
                                std::string("overlong \xc0\xaf"),
                                std::string("surrogate \xed\xa0\x80"),
                                std::string("lone \x80"), std::string("past \xf4\x90\x80\x80")}) {
    CAPTURE(bad);
    try {
      job_name_query(with_name(bad), 100);
      FAIL("accepted");
    } catch (const ProblemError& e) {
      CHECK(e.code == ProblemCode::kInvalidParameter);
      CHECK(std::string(e.what()).rfind("name ", 0) == 0);
    }
  }
}
