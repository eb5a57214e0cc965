// Reading the command line's input files: a path, or "-" for standard input.
#pragma once

#include <iosfwd>
#include <stdexcept>
#include <string>

namespace buoyplan::service {

// A file that cannot be read or written: bad input (exit code 2), but without a JSON pointer.
struct FileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The whole file at path, or all of in for "-". Throws FileError naming the path.
std::string read_input_file(const std::string& path, std::istream& in);

}  // namespace buoyplan::service
