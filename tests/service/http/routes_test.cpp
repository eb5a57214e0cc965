// Unit tests of service/http/routes: the route table against openapi.yaml (its paths,
// methods and security roles), and its two routers (the middleware's matcher and httplib's
// regexes) against each other.
#include <regex>

#include "service/http/routes.h"
#include "tests/service/helpers.h"

namespace {

// "open" for an operation anyone may call, else its roles, sorted: "admin,read,submit".
using Operations = std::map<std::pair<std::string, std::string>, std::string>;

std::string roles_text(std::set<std::string> roles) {
  std::string out;
  for (const std::string& r : roles) out += (out.empty() ? "" : ",") + r;
  return out;
}
const std::set<std::string> kEveryRole = {"admin", "read", "submit"};

std::string trimmed(const std::string& s) {
  const std::size_t begin = s.find_first_not_of(' ');
  return begin == std::string::npos ? "" : s.substr(begin);
}
int indent_of(const std::string& line) { return static_cast<int>(line.find_first_not_of(' ')); }

// The roles of one `security` list item: "- bearerAuth: [a, b]" (an empty list: every
// role); "- {}" (no key when --api-keys is off) adds none.
void add_roles(const std::string& item, std::set<std::string>& roles) {
  const std::size_t open = item.find("bearerAuth: [");
  if (open == std::string::npos) return;
  const std::size_t begin = open + 13, end = item.find(']', begin);
  std::stringstream list(item.substr(begin, end - begin));
  bool any = false;
  for (std::string role; std::getline(list, role, ',');)
    if (!trimmed(role).empty()) roles.insert(trimmed(role)), any = true;
  if (!any) roles.insert(kEveryRole.begin(), kEveryRole.end());
}

// The operations of openapi.yaml's `paths:`, read by indentation (paths at 2 spaces,
// methods at 4, an operation's `security:` at 6 and its items at 8). An operation without
// `security` has the document's (every role).
Operations spec_operations(const std::string& yaml) {
  Operations out;
  std::istringstream in(yaml);
  bool in_paths = false;
  std::string path, method, line;
  std::set<std::string> roles;
  bool open = false, in_security = false;
  const auto finish = [&] {
    if (!method.empty())
      out[{method, path}] = open ? "open" : roles_text(roles.empty() ? kEveryRole : roles);
    method.clear();
  };
  while (std::getline(in, line)) {
    if (trimmed(line).empty() || trimmed(line)[0] == '#') continue;
    const int indent = indent_of(line);
    const std::string text = trimmed(line);
    if (indent == 0) {
      if (in_paths) finish();
      in_paths = text == "paths:";
      continue;
    }
    if (!in_paths) continue;
    if (indent == 2) {
      finish();
      path = text.substr(0, text.size() - 1);
    } else if (indent == 4) {
      finish();
      const std::string key = text.substr(0, text.find(':'));
      if (key == "get" || key == "post" || key == "put" || key == "delete" || key == "patch") {
        method = key;
        for (char& c : method) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        roles.clear();
        open = in_security = false;
      }
    } else if (!method.empty() && indent == 6) {
      in_security = text.rfind("security:", 0) == 0;
      if (text == "security: []") open = true, in_security = false;
    } else if (!method.empty() && in_security && indent == 8 && text.rfind("- ", 0) == 0) {
      add_roles(text, roles);
    }
  }
  finish();
  return out;
}

// The table's rows, with /result.{format} one row per format of the registry but the plan
// document (the spec gives each its own operation).
Operations table_operations() {
  Operations out;
  for (const Route& route : routes()) {
    std::string roles = "open";
    if (route.action) {
      std::set<std::string> allowed;
      for (ClientRole role : {ClientRole::kSubmit, ClientRole::kRead, ClientRole::kAdmin})
        if (role_allows(role, *route.action)) allowed.insert(to_string(role));
      roles = roles_text(allowed);
    }
    const std::string path = route.path;
    const std::size_t format = path.find("{format}");
    if (format == std::string::npos) {
      out[{route.method, path}] = roles;
      continue;
    }
    for (const buoyplan::api::OutputFormat& f : buoyplan::api::output_formats())
      if (!ResultFormat(f).is_plan_document())
        out[{route.method, path.substr(0, format) + f.name + path.substr(format + 8)}] = roles;
  }
  return out;
}

std::string read_text(const std::string& file) {
  std::ifstream in(file);
  REQUIRE(in);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string describe(const Operations& operations) {
  std::string out;
  for (const auto& [key, roles] : operations)
    out += key.first + " " + key.second + " " + roles + "\n";
  return out;
}

}  // namespace

TEST_CASE("Routes: the table is openapi.yaml's paths, methods and security roles") {
  const Operations spec =
      spec_operations(read_text(std::string(BUOYPLAN_SOURCE_DIR) + "/openapi.yaml"));
  REQUIRE(spec.size() > 10);  // the reader found the operations
  Operations table = table_operations();
  // Served, not in the spec: the dispatcher page, the reference and their files.
  for (const char* page : {"/", "/docs", "/ui/{+file}"}) {
    CHECK(table.count({"GET", page}) == 1);
    table.erase({"GET", page});
  }
  CHECK(describe(table) == describe(spec));
}

TEST_CASE("Routes: the middleware's matcher and httplib's regexes agree on every path") {
  const std::vector<std::string> paths = {
      "/", "/docs", "/healthz", "/readyz", "/metrics", "/openapi.yaml", "/v1/jobs", "/v1/evaluate",
      "/v1/jobs/j1", "/v1/jobs/j1/result", "/v1/jobs/j1/result.csv", "/v1/jobs/j1/result.FOO",
      "/v1/jobs/j1/events", "/v1/jobs/j1/cancel", "/ui/app.js", "/ui/examples/a.json",
      // none of these is a route
      "", "//", "/v1", "/v1/", "/v1/jobs/", "/v1/jobs//result", "/v1/jobs/j1/result.",
      "/v1/jobs/j1/nothing", "/v1/jobs/j1/result/x", "/ui/", "/ui//a", "/ui/a/", "/docs/",
      "/healthz/x", "/nowhere"};
  for (const std::string& path : paths) {
    CAPTURE(path);
    std::string by_regex;  // the first template whose regex matches, as httplib tries them
    std::vector<std::string> values;
    for (const Route& route : routes()) {
      std::smatch m;
      if (std::regex_match(path, m, std::regex(path_regex(route.path)))) {
        by_regex = route.path;
        for (std::size_t i = 1; i < m.size(); ++i) values.push_back(m[i].str());
        break;
      }
    }
    const std::optional<PathMatch> match = match_path(path);
    CHECK((match ? std::string(match->path_template) : "") == by_regex);
    if (!match) continue;
    const std::vector<std::string> names = path_parameters(match->path_template);
    REQUIRE(names.size() == values.size());
    for (std::size_t i = 0; i < names.size(); ++i) CHECK(match->params[names[i]] == values[i]);
  }
  CHECK(match_path("/v1/jobs/j1/result.csv")->params["format"] == "csv");
  CHECK(match_path("/ui/examples/a.json")->params["file"] == "examples/a.json");
}

TEST_CASE("Routes: Allow lists a path's methods, HEAD beside GET") {
  CHECK(allowed_methods("/v1/jobs") == "GET, HEAD, POST, OPTIONS");
  CHECK(allowed_methods("/v1/jobs/{id}") == "GET, HEAD, DELETE, OPTIONS");
  CHECK(allowed_methods("/v1/evaluate") == "POST, OPTIONS");
  CHECK(find_route("/v1/jobs", "HEAD") == find_route("/v1/jobs", "GET"));
  CHECK(find_route("/v1/evaluate", "GET") == nullptr);
}
