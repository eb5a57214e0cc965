#include "service/http/respond.h"

#include "service/app/log.h"
#include "service/http/byte_range.h"

namespace buoyplan::service {

using Json = nlohmann::json;

RequestContext& current_request() {
  thread_local RequestContext request;
  return request;
}

void send_json(httplib::Response& res, int status, const Json& body) {
  res.status = status;
  res.set_content(body.dump(-1, ' ', false, Json::error_handler_t::replace), "application/json");
}

void send_problem(httplib::Response& res, const ProblemError& problem, const std::string& path) {
  const ProblemInfo& info = problem_info(problem.code);
  res.status = info.status;
  if (problem.retry_after_s > 0)
    res.set_header("Retry-After", std::to_string(problem.retry_after_s));
  res.set_content(problem_json(problem, path, current_request().id)
                      .dump(-1, ' ', false, Json::error_handler_t::replace),
                  "application/problem+json");
}

ProblemError store_problem(const StoreUnavailable& e, int retry_after_s) {
  log::warn("store_unavailable", {{"request_id", current_request().id}, {"reason", e.what()}});
  ProblemError problem(ProblemCode::kStoreUnavailable,
                       std::string("the job store cannot be reached: ") + e.what());
  problem.retry_after_s = retry_after_s;
  return problem;
}

// A part goes through a content provider, which httplib neither copies nor compresses (a
// compressed part would not be the bytes Content-Range names).
void send_ranged(const httplib::Request& req, httplib::Response& res, std::string_view body,
                 std::shared_ptr<const std::string> owner, const char* media_type,
                 const std::string& etag) {
  res.set_header("Accept-Ranges", "bytes");
  const RangeAnswer range = answer_range(
      {req.get_header_value("Range"), req.get_header_value("If-Range"), etag}, body.size());
  if (range.kind == RangeAnswer::kWhole) {
    res.status = 200;
    res.set_content(body.data(), body.size(), media_type);
    return;
  }
  res.set_header("Content-Range", content_range(range, body.size()));
  if (range.kind == RangeAnswer::kUnsatisfiable) {
    res.headers.erase("Cache-Control");  // the error is not the representation
    throw ProblemError(ProblemCode::kRangeNotSatisfiable,
                       "Range " + req.get_header_value("Range") + " starts past the end of the " +
                           std::to_string(body.size()) + " bytes");
  }
  res.status = 206;
  const std::string_view part = body.substr(range.first, range.length);
  res.set_content_provider(
      part.size(), media_type,
      [part, owner](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
        return sink.write(part.data() + offset, length);
      });
}

}  // namespace buoyplan::service
