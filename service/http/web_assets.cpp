#include "service/http/web_assets.h"

#include <nlohmann/json.hpp>

#include "api/output_formats.h"

namespace buoyplan::service {
namespace {

const char* media_type_of(std::string_view name) {
  const auto ends_with = [name](std::string_view suffix) {
    return name.size() >= suffix.size() && name.substr(name.size() - suffix.size()) == suffix;
  };
  if (ends_with(".html")) return "text/html; charset=utf-8";
  if (ends_with(".js")) return "text/javascript; charset=utf-8";
  if (ends_with(".css")) return "text/css; charset=utf-8";
  if (ends_with(".json")) return "application/json";
  return "application/octet-stream";
}

WebAsset file_named(std::string_view name) {
  for (const EmbeddedFile& file : embedded_files())
    if (file.name == name) return {file.body, media_type_of(name)};
  return {{}, nullptr};
}

// The names of the examples, for the page's picker: built once from the table.
const std::string& example_index() {
  static const std::string index = [] {
    nlohmann::json names = nlohmann::json::array();
    for (const EmbeddedFile& file : embedded_files())
      if (file.name.rfind("examples/", 0) == 0) names.push_back(file.name.substr(9));
    return names.dump();
  }();
  return index;
}

// The result formats of the registry, for the page's download links: one place to add one.
const std::string& format_index() {
  static const std::string index = [] {
    nlohmann::json formats = nlohmann::json::array();
    for (const api::OutputFormat& f : api::output_formats())
      formats.push_back({{"name", f.name},
                         {"media_type", f.media_type},
                         {"extension", f.extension},
                         {"needs_origin", f.needs_origin}});
    return formats.dump();
  }();
  return index;
}

}  // namespace

WebAsset find_web_asset(std::string_view path) {
  if (path == "/") return file_named("web/index.html");
  if (path == "/docs") return file_named("web/docs.html");
  if (path == "/ui/examples.json") return {example_index(), "application/json"};
  if (path == "/ui/formats.json") return {format_index(), "application/json"};
  constexpr std::string_view kUi = "/ui/", kExamples = "/ui/examples/";
  if (path.rfind(kExamples, 0) == 0)
    return file_named("examples/" + std::string(path.substr(kExamples.size())));
  if (path.rfind(kUi, 0) == 0) return file_named("web/" + std::string(path.substr(kUi.size())));
  return {{}, nullptr};
}

}  // namespace buoyplan::service
