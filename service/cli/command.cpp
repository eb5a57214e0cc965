#include "service/cli/command.h"

#include <cerrno>
#include <cstring>
#include <ostream>

namespace buoyplan::service {

bool is_option(const std::string& arg) { return arg.size() > 1 && arg[0] == '-'; }

bool plan_found(PlanStatus status) {
  return status == PlanStatus::kOptimal || status == PlanStatus::kFeasible ||
         status == PlanStatus::kTimeLimit;
}

void print_input_errors(std::ostream& err, const api::InvalidInput& e, const std::string& label) {
  for (const api::InputError& x : e.errors) {
    err << "error: ";
    if (!label.empty()) err << label << ": ";
    if (!x.pointer.empty()) err << x.pointer << ": ";
    err << x.message << "\n";
  }
}

Output::Output(const std::string& path, std::ostream& standard) : path_(path), standard_(standard) {
  if (path.empty() || path == "-") return;  // "-o -": stdout
  file_.open(path, std::ios::binary | std::ios::trunc);
  if (!file_) throw FileError("cannot write " + path + ": " + std::strerror(errno));
}

void Output::write(const api::Json& j) {
  std::ostream& out = file_.is_open() ? file_ : standard_;
  out << j.dump(2, ' ', false, api::Json::error_handler_t::replace) << "\n";
  out.flush();
  if (!out) throw FileError("cannot write " + (path_.empty() ? "stdout" : path_));
}

}  // namespace buoyplan::service
