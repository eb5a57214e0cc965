// API keys and who may do what (--api-keys FILE). No HTTP here: the server asks.
//
// The file holds one key a line as "NAME ROLE SHA256HEX" (blank lines and # comments are
// skipped): the key itself is never stored, only its SHA-256, and a presented key is
// hashed and compared with every stored hash in constant time. `buoyplan hash-key NAME
// ROLE` makes a line (docs/service.md). Logs name the key's NAME, never the key.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace buoyplan::service {

// submit: create jobs, and read, cancel or delete its own; read: read any job;
// admin: everything.
enum class ClientRole { kSubmit, kRead, kAdmin };
const char* to_string(ClientRole role);
std::optional<ClientRole> client_role_from_string(const std::string& name);

// Who sent a request: the name and role of its key ("" and admin when keys are off).
struct Client {
  std::string name;
  ClientRole role = ClientRole::kAdmin;
};

// What a request does with jobs.
enum class JobAction {
  kCreate,    // POST /v1/jobs
  kEvaluate,  // POST /v1/evaluate (costs CPU like a job)
  kRead,      // GET a job, its result, its events; list jobs
  kChange,    // cancel or delete a job
};
// Whether the role may do the action at all (else 403).
bool role_allows(ClientRole role, JobAction action);
// Whether the client may see (and act on) a job owned by owner ("" = made with keys off).
// A job it may not see is answered 404, as if it did not exist.
bool may_see_job(const Client& client, JobAction action, const std::string& owner);

class ApiKeys {
 public:
  ApiKeys() = default;  // none: every request is an admin's
  // Throws std::runtime_error naming the file and line of what is wrong.
  static ApiKeys load(const std::string& path);
  static ApiKeys parse(const std::string& text, const std::string& source);

  bool enabled() const { return !keys_.empty(); }
  // The client of a presented key, or nullopt; time does not depend on which key matches.
  std::optional<Client> find(const std::string& key) const;

 private:
  struct Entry {
    Client client;
    std::array<unsigned char, 32> hash;
  };
  std::vector<Entry> keys_;
};

// The KEY of "Bearer KEY" (scheme case-insensitive), or "" when there is none.
std::string bearer_token(const std::string& authorization);

// A key is 16 to 256 visible ASCII characters; "" or why not.
std::string key_problem(const std::string& key);
// The file line of a key: "NAME ROLE SHA256HEX".
std::string api_key_line(const std::string& name, ClientRole role, const std::string& key);
// A new key: 32 random bytes from the OS, as 64 hex digits.
std::string generate_api_key();

}  // namespace buoyplan::service
