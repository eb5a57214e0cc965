// Every route of the server, in one table: method, path template, who may call it, whether it
// takes a body, and its handler. The pre-routing checks (middleware.h: 404/405/501, Allow,
// the key's role, the body's framing) and httplib's regex registration (server.cpp) both read
// this table, so the two routers cannot disagree; tests/service/http/routes_test.cpp holds
// it to openapi.yaml's paths, methods and security.
//
// A path template is a path whose parts may hold a parameter: `{name}` is one non-empty path
// segment (or the rest of one, as in `result.{format}`); `{+name}` (RFC 6570 reserved
// expansion) is the rest of the path, one or more non-empty segments.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "service/http/auth.h"
#include "service/http/httplib_fwd.h"

namespace buoyplan::service {

struct HandlerContext;  // handlers/handlers.h

// The values of a path's parameters, by name.
class PathParams {
 public:
  void add(std::string_view name, std::string_view value) { values_.emplace_back(name, value); }
  // "" when the template has no such parameter.
  const std::string& operator[](std::string_view name) const;

 private:
  std::vector<std::pair<std::string, std::string>> values_;
};

using Handler = void (*)(HandlerContext& context, const httplib::Request& req,
                         httplib::Response& res, const PathParams& params);

enum class Body {
  kNone,  // no body: a POST without Content-Length is answered before httplib reads one
  kJson,  // a JSON body, with a Content-Length (middleware.h checks it before it is read)
};

// What the route's Accept-Ranges says.
enum class AcceptRanges {
  kNone,   // it ignores Range
  kBytes,  // it answers Range (send_ranged, byte_range.h)
};

struct Route {
  const char* method;  // GET also answers HEAD (RFC 9110 9.3.2)
  const char* path;    // the template; also the route's metrics label
  // What the request does with jobs: an API key's role must allow it (auth.h); nullopt: open.
  std::optional<JobAction> action;
  Body body;
  AcceptRanges ranges;
  Handler handler;
};

const std::vector<Route>& routes();

// The template of the first route whose template matches path, and its parameters; nullopt
// when none does (std::regex is not used: this runs twice per request).
struct PathMatch {
  std::string_view path_template;
  PathParams params;
};
std::optional<PathMatch> match_path(std::string_view path);
// The route of a template and a method (HEAD: GET's), or nullptr.
const Route* find_route(std::string_view path_template, std::string_view method);
// "GET, HEAD, POST, OPTIONS": the Allow header of a template.
std::string allowed_methods(std::string_view path_template);

// What httplib matches a template with (the same language as match_path), and the names
// of its parameters, in the order of the regex's groups.
std::string path_regex(std::string_view path_template);
std::vector<std::string> path_parameters(std::string_view path_template);

}  // namespace buoyplan::service
