// The dispatcher page and the API reference, served by `buoyplan serve` from the binary (no
// source tree, no network at run time): the files of web/ and examples/*.json, embedded at
// build time by web/embed.cmake. No HTTP here: the route table (routes.cpp) maps URL paths
// to these.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace buoyplan::service {

struct EmbeddedFile {
  std::string_view name;  // relative to the source tree: "web/index.html", "examples/x.json"
  std::string_view body;
};

// Every embedded file, in the generated table's order (web_assets_data.cpp).
const std::vector<EmbeddedFile>& embedded_files();

struct WebAsset {
  std::string_view body;
  const char* media_type;
};

// What GET of a URL path answers: "/" the page, "/docs" the API reference, "/ui/NAME" a file of
// web/, "/ui/examples/NAME.json" an example, "/ui/examples.json" the examples' names (a JSON
// array of strings), "/ui/formats.json" the result formats of api/output_formats.h (name,
// media_type, extension, needs_origin). media_type is nullptr when the path names none of them.
WebAsset find_web_asset(std::string_view url_path);

}  // namespace buoyplan::service
