#include "service/http/auth.h"

#include <openssl/crypto.h>
#include <openssl/sha.h>
#include <sys/random.h>

#include <cctype>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace buoyplan::service {
namespace {

std::array<unsigned char, 32> sha256(const std::string& text) {
  std::array<unsigned char, 32> out{};
  SHA256(reinterpret_cast<const unsigned char*>(text.data()), text.size(), out.data());
  return out;
}

std::string hex(const unsigned char* bytes, std::size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < n; ++i) {
    out += digits[bytes[i] >> 4];
    out += digits[bytes[i] & 15];
  }
  return out;
}

std::optional<std::array<unsigned char, 32>> from_hex(const std::string& text) {
  if (text.size() != 64) return std::nullopt;
  std::array<unsigned char, 32> out{};
  for (std::size_t i = 0; i < 64; ++i) {
    const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(text[i])));
    const int v = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
    if (v < 0) return std::nullopt;
    out[i / 2] = static_cast<unsigned char>(out[i / 2] * 16 + v);
  }
  return out;
}

bool good_name(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'))
      return false;
  return true;
}

}  // namespace

const char* to_string(ClientRole role) {
  switch (role) {
    case ClientRole::kSubmit: return "submit";
    case ClientRole::kRead: return "read";
    case ClientRole::kAdmin: return "admin";
  }
  return "admin";
}

std::optional<ClientRole> client_role_from_string(const std::string& name) {
  for (ClientRole r : {ClientRole::kSubmit, ClientRole::kRead, ClientRole::kAdmin})
    if (name == to_string(r)) return r;
  return std::nullopt;
}

bool role_allows(ClientRole role, JobAction action) {
  switch (role) {
    case ClientRole::kAdmin: return true;
    case ClientRole::kSubmit: return true;  // its own jobs only: may_see_job
    case ClientRole::kRead: return action == JobAction::kRead;
  }
  return false;
}

bool may_see_job(const Client& client, JobAction action, const std::string& owner) {
  if (!role_allows(client.role, action)) return false;
  return client.role != ClientRole::kSubmit || owner == client.name;
}

ApiKeys ApiKeys::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("api-keys: cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), path);
}

ApiKeys ApiKeys::parse(const std::string& text, const std::string& source) {
  ApiKeys keys;
  std::istringstream lines(text);
  int number = 0;
  for (std::string line; std::getline(lines, line);) {
    ++number;
    const std::string where = source + ":" + std::to_string(number) + ": ";
    std::istringstream words(line);
    std::string name, role, digest, extra;
    words >> name;
    if (name.empty() || name[0] == '#') continue;
    words >> role >> digest >> extra;
    if (!extra.empty() || digest.empty())
      throw std::runtime_error(where + "expected NAME ROLE SHA256HEX");
    if (!good_name(name))
      throw std::runtime_error(where + "NAME must be 1 to 64 of A-Z a-z 0-9 - _ .");
    const std::optional<ClientRole> r = client_role_from_string(role);
    if (!r) throw std::runtime_error(where + "ROLE must be submit, read or admin");
    const auto hash = from_hex(digest);
    if (!hash) throw std::runtime_error(where + "SHA256HEX must be 64 hex digits");
    for (const Entry& e : keys.keys_)
      if (e.client.name == name) throw std::runtime_error(where + "NAME " + name + " repeats");
    keys.keys_.push_back({{name, *r}, *hash});
  }
  if (keys.keys_.empty()) throw std::runtime_error("api-keys: " + source + " holds no key");
  return keys;
}

std::optional<Client> ApiKeys::find(const std::string& key) const {
  const auto hash = sha256(key);
  const Entry* match = nullptr;
  for (const Entry& e : keys_)  // every entry, whatever matched before
    if (CRYPTO_memcmp(e.hash.data(), hash.data(), hash.size()) == 0) match = &e;
  if (!match) return std::nullopt;
  return match->client;
}

std::string bearer_token(const std::string& authorization) {
  const std::string scheme = "bearer ";
  if (authorization.size() <= scheme.size()) return {};
  for (std::size_t i = 0; i < scheme.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(authorization[i])) != scheme[i]) return {};
  const std::size_t begin = authorization.find_first_not_of(' ', scheme.size());
  if (begin == std::string::npos) return {};
  return authorization.substr(begin, authorization.find_last_not_of(' ') + 1 - begin);
}

std::string key_problem(const std::string& key) {
  if (key.size() < 16 || key.size() > 256) return "a key must have 16 to 256 characters";
  for (char c : key)
    if (c <= ' ' || c >= 127) return "a key must be visible ASCII characters";
  return {};
}

std::string api_key_line(const std::string& name, ClientRole role, const std::string& key) {
  if (!good_name(name)) throw std::invalid_argument("NAME must be 1 to 64 of A-Z a-z 0-9 - _ .");
  if (const std::string problem = key_problem(key); !problem.empty())
    throw std::invalid_argument(problem);
  const auto hash = sha256(key);
  return name + " " + to_string(role) + " " + hex(hash.data(), hash.size());
}

std::string generate_api_key() {
  unsigned char bytes[32];
  for (std::size_t got = 0; got < sizeof bytes;) {
    const ssize_t n = getrandom(bytes + got, sizeof bytes - got, 0);
    if (n < 0) throw std::runtime_error("getrandom failed");
    got += static_cast<std::size_t>(n);
  }
  return hex(bytes, sizeof bytes);
}

}  // namespace buoyplan::service
