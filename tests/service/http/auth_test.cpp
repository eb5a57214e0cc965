// Unit tests of service/http/auth: API keys.
#include "tests/service/helpers.h"

TEST_CASE("API keys: a file of hashed keys, found by the key, roles and ownership") {
  const std::string file = "# keys\n\n" +
                           api_key_line("alice", ClientRole::kSubmit, "alice-0123456789") + "\n" +
                           api_key_line("ops", ClientRole::kAdmin, "ops-key-0123456789") + "\n";
  CHECK(file.find("alice-0123456789") == std::string::npos);  // only the hash is stored
  const ApiKeys keys = ApiKeys::parse(file, "keys.txt");
  CHECK(keys.enabled());
  CHECK(keys.find("alice-0123456789")->name == "alice");
  CHECK(keys.find("ops-key-0123456789")->role == ClientRole::kAdmin);
  CHECK(!keys.find("alice-012345678"));
  CHECK(!keys.find(""));
  CHECK_THROWS_WITH_AS(ApiKeys::parse("alice submit abc\n", "k"),
                       "k:1: SHA256HEX must be 64 hex digits", std::runtime_error);
  CHECK_THROWS_WITH_AS(ApiKeys::parse("# only\n", "k"), "api-keys: k holds no key",
                       std::runtime_error);
  const std::string line = api_key_line("a", ClientRole::kRead, "0123456789abcdef");
  CHECK_THROWS_AS(ApiKeys::parse(line + "\n" + line, "k"), std::runtime_error);  // repeats
  CHECK_THROWS_AS(api_key_line("a", ClientRole::kRead, "short"), std::invalid_argument);

  CHECK(bearer_token("Bearer abc") == "abc");
  CHECK(bearer_token("bearer   abc ") == "abc");
  CHECK(bearer_token("Basic abc").empty());
  CHECK(bearer_token("Bearer ").empty());

  const Client alice{"alice", ClientRole::kSubmit}, reader{"r", ClientRole::kRead};
  CHECK(may_see_job(alice, JobAction::kChange, "alice"));
  CHECK(!may_see_job(alice, JobAction::kRead, "bob"));
  CHECK(may_see_job(reader, JobAction::kRead, "bob"));
  CHECK(!role_allows(ClientRole::kRead, JobAction::kCreate));
  CHECK(!role_allows(ClientRole::kRead, JobAction::kChange));
  CHECK(may_see_job(Client{}, JobAction::kChange, "anyone"));  // keys off: an admin
}
