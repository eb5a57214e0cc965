#include "service/cli/input_file.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <istream>
#include <iterator>

namespace buoyplan::service {

std::string read_input_file(const std::string& path, std::istream& in) {
  std::ifstream file;
  if (path != "-") {
    file.open(path, std::ios::binary);
    if (!file) throw FileError("cannot read " + path + ": " + std::strerror(errno));
  }
  std::istream& source = path == "-" ? in : file;
  std::string text{std::istreambuf_iterator<char>(source), std::istreambuf_iterator<char>()};
  if (source.bad()) throw FileError("cannot read " + path);
  return text;
}

}  // namespace buoyplan::service
