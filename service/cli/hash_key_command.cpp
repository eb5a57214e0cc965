// `buoyplan hash-key NAME ROLE [--generate]`: a line of the --api-keys file.
#include <istream>
#include <ostream>

#include "service/cli/command.h"
#include "service/http/auth.h"

namespace buoyplan::service {

// The key is read from stdin, not from the command line (which other users can see).
int hash_key_command(const std::vector<std::string>& args, const Io& io) {
  const bool generate = args.size() == 3 && args[2] == "--generate";
  if (args.size() != 2 && !generate) throw UsageError("hash-key needs NAME ROLE [--generate]");
  const std::optional<ClientRole> role = client_role_from_string(args[1]);
  if (!role) throw UsageError("ROLE must be submit, read or admin");
  std::string key;
  if (generate) {
    key = generate_api_key();
    io.err << "key: " << key << "\n";
  } else {
    std::getline(io.in, key);
    if (!key.empty() && key.back() == '\r') key.pop_back();
  }
  try {
    io.out << api_key_line(args[0], *role, key) << "\n";
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return kExitOk;
}

}  // namespace buoyplan::service
