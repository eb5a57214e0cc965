#include "api/json_scan.h"

#include <exception>
#include <unordered_set>
#include <vector>

#include <nlohmann/json.hpp>

namespace buoyplan::api {
namespace {

using Json = nlohmann::json;

// nlohmann::json's SAX interface: every value and key counted, no value kept (but each
// object's keys, to find one given twice).
class ShapeCounter {
 public:
  explicit ShapeCounter(const JsonScanLimits& limits) : limits_(limits) {}

  bool null() { return value(); }
  bool boolean(bool) { return value(); }
  bool number_integer(Json::number_integer_t) { return value(); }
  bool number_unsigned(Json::number_unsigned_t) { return value(); }
  bool number_float(Json::number_float_t, const Json::string_t&) { return value(); }
  bool string(Json::string_t&) { return value(); }
  bool binary(Json::binary_t&) { return value(); }
  bool start_object(std::size_t) { return open(false); }
  bool start_array(std::size_t) { return open(true); }
  bool end_object() { return close(); }
  bool end_array() {
    const Frame& array = path_.back();
    if (array.items > limits_.max_items && !scan_.long_array) {
      std::string at = pointer();
      if (array.items > most_items_at(at)) scan_.long_array = LongArray{std::move(at), array.items};
    }
    return close();
  }
  bool key(Json::string_t& name) {
    Frame& object = path_.back();
    object.key = name;
    // Keys are kept only while the count is within its limit: a body past it is refused
    // anyway, and the gate's memory stays bounded by the limit, not by the body.
    if (!scan_.values_passed_at && !object.keys.insert(name).second &&
        scan_.duplicate_keys.size() < JsonScan::kMaxDuplicateKeys)
      scan_.duplicate_keys.push_back((Json::json_pointer(pointer()) / name).to_string());
    count();
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) {
    scan_.malformed = malformed_json_message(e);
    return false;
  }

  JsonScan result() && { return std::move(scan_); }

 private:
  struct Frame {
    std::string token;  // its name in its parent: a key or an index
    bool array = false;
    std::size_t items = 0;                 // entries so far (of an array)
    std::string key;                       // the key read last (of an object)
    std::unordered_set<std::string> keys;  // every key read so far (of an object)
  };

  std::size_t most_items_at(const std::string& pointer) const {
    for (const LongArray& allowed : limits_.longer_arrays)
      if (allowed.pointer == pointer) return allowed.items;
    return limits_.max_items;
  }

  // One more value or key, in the container at the end of the path.
  void count() {
    if (++scan_.values > limits_.max_values && !scan_.values_passed_at)
      scan_.values_passed_at = pointer();
  }

  bool value() {
    if (!path_.empty() && path_.back().array) ++path_.back().items;
    count();
    return true;
  }

  bool open(bool array) {
    value();
    Frame frame;
    frame.array = array;
    if (!path_.empty())
      frame.token = path_.back().array ? std::to_string(path_.back().items - 1) : path_.back().key;
    path_.push_back(std::move(frame));
    return true;
  }

  bool close() {
    path_.pop_back();
    return true;
  }

  std::string pointer() const {
    Json::json_pointer at;
    for (std::size_t i = 1; i < path_.size(); ++i) at /= path_[i].token;
    return at.to_string();
  }

  const JsonScanLimits& limits_;
  std::vector<Frame> path_;
  JsonScan scan_;
};

}  // namespace

JsonScan scan_json(const std::string& text, const JsonScanLimits& limits) {
  ShapeCounter counter(limits);
  Json::sax_parse(text, &counter);
  return std::move(counter).result();
}

std::string malformed_json_message(const std::exception& e) {
  std::string what = e.what();
  if (const auto end = what.find("] "); what.rfind('[', 0) == 0 && end != std::string::npos)
    what.erase(0, end + 2);
  return "malformed JSON: " + what;
}

}  // namespace buoyplan::api
