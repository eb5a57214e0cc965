#include "service/http/problem.h"

#include <stdexcept>
#include <utility>

#include "api/scenario_json.h"

namespace buoyplan::service {

const std::vector<ProblemInfo>& problem_table() {
  using C = ProblemCode;
  static const std::vector<ProblemInfo> table = {
      {C::kMalformedJson, 400, "malformed-json", "The body is not valid JSON"},
      {C::kBadRequest, 400, "bad-request", "The HTTP request is malformed"},
      {C::kUnauthorized, 401, "unauthorized", "An API key is required"},
      {C::kForbidden, 403, "forbidden", "The API key's role does not allow this"},
      {C::kInvalidParameter, 400, "invalid-parameter", "A parameter of the request is invalid"},
      {C::kNotFound, 404, "not-found", "No such resource"},
      {C::kMethodNotAllowed, 405, "method-not-allowed", "Method not allowed on this resource"},
      {C::kNotAcceptable, 406, "not-acceptable", "No acceptable representation"},
      {C::kJobNotFinished, 409, "job-not-finished", "The job has not finished yet"},
      {C::kNoResult, 409, "no-result", "The job ended without a plan"},
      {C::kJobFinished, 409, "job-finished", "The job has already ended"},
      {C::kJobActive, 409, "job-active", "The job is still queued or running"},
      {C::kLengthRequired, 411, "length-required", "Content-Length is required"},
      {C::kPayloadTooLarge, 413, "payload-too-large", "The body is too large"},
      {C::kUriTooLong, 414, "uri-too-long", "The request line is too long"},
      {C::kRangeNotSatisfiable, 416, "range-not-satisfiable",
       "The range starts past the end of the representation"},
      {C::kUnsupportedMediaType, 415, "unsupported-media-type",
       "The body must be uncompressed application/json"},
      {C::kValidationFailed, 422, "validation-failed", "The request document is invalid"},
      {C::kIdempotencyKeyReused, 422, "idempotency-key-reused",
       "The Idempotency-Key was used with a different body"},
      {C::kFormatNeedsInput, 422, "format-needs-input",
       "The requested format needs input the scenario does not give"},
      {C::kNothingToFly, 422, "nothing-to-fly",
       "The plan has no trajectory: no format but the plan document shows it"},
      {C::kHeadersTooLarge, 431, "headers-too-large", "A request header is too large"},
      {C::kQueueFull, 503, "queue-full", "The job queue is full"},
      {C::kShuttingDown, 503, "shutting-down", "The server is shutting down"},
      {C::kTooManyStreams, 503, "too-many-streams", "Too many open event streams"},
      {C::kStoreUnavailable, 503, "store-unavailable", "The job store cannot be reached"},
      {C::kInsufficientStorage, 507, "insufficient-storage", "The job store is full"},
      {C::kInternal, 500, "internal", "Internal server error"},
      {C::kNotImplemented, 501, "not-implemented", "The method is not implemented"},
      {C::kTooManyConnections, 503, "too-many-connections", "Too many open connections"},
      {C::kReplanBusy, 503, "replan-busy", "Every replan slot is taken"},
  };
  return table;
}

const ProblemInfo& problem_info(ProblemCode code) {
  for (const ProblemInfo& info : problem_table())
    if (info.code == code) return info;
  throw std::logic_error("problem code missing from the table");
}

std::vector<FieldError> field_errors(const std::vector<api::InputError>& errors,
                                     const std::string& prefix) {
  std::vector<FieldError> out;
  for (const api::InputError& e : errors) out.push_back({prefix + e.pointer, "", e.message});
  return out;
}

ProblemError::ProblemError(ProblemCode c, std::string d, std::vector<FieldError> e)
    : code(c), detail(std::move(d)), errors(std::move(e)) {}

std::string problem_type(ProblemCode code) {
  return std::string("urn:buoyplan:problem:") + problem_info(code).slug;
}

nlohmann::json problem_json(const ProblemError& problem, const std::string& instance,
                            const std::string& request_id) {
  const ProblemInfo& info = problem_info(problem.code);
  nlohmann::json out = {{"type", problem_type(problem.code)},
                        {"title", info.title},
                        {"status", info.status},
                        {"detail", problem.detail.empty() ? info.title : problem.detail},
                        {"instance", instance},
                        {"code", info.slug},
                        {"request_id", request_id}};
  if (!problem.errors.empty()) {
    nlohmann::json errors = nlohmann::json::array();
    for (const FieldError& e : problem.errors) {
      nlohmann::json item = {{"message", e.message}};
      if (!e.parameter.empty())
        item["parameter"] = e.parameter;
      else
        item["pointer"] = e.pointer;
      errors.push_back(std::move(item));
    }
    out["errors"] = std::move(errors);
  }
  return out;
}

std::optional<ProblemError> problem_from_json(const nlohmann::json& document) {
  const std::string slug = document.value("code", "");
  for (const ProblemInfo& info : problem_table()) {
    if (slug != info.slug) continue;
    ProblemError problem(info.code, document.value("detail", ""));
    for (const nlohmann::json& e : document.value("errors", nlohmann::json::array()))
      problem.errors.push_back(
          {e.value("pointer", ""), e.value("parameter", ""), e.value("message", "")});
    return problem;
  }
  return std::nullopt;
}

}  // namespace buoyplan::service
