// Every error the HTTP service answers, from one fixed table: an RFC 9457
// application/problem+json document per code. No HTTP library here: the server renders these.
#pragma once

#include <exception>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace buoyplan::api {
struct InputError;  // api/scenario_json.h
}

namespace buoyplan::service {

// The fixed list. openapi.yaml (components/schemas/Problem) lists the same slugs.
enum class ProblemCode {
  kMalformedJson,         // 400 the body is not JSON
  kBadRequest,            // 400 the HTTP framing is wrong (Content-Length, a cut body)
  kUnauthorized,          // 401 (WWW-Authenticate) no API key, or an unknown one
  kForbidden,             // 403 the API key's role does not allow this
  kInvalidParameter,      // 400 a query parameter or header is bad
  kNotFound,              // 404 no such job, or no such route
  kMethodNotAllowed,      // 405 the route exists, the method does not
  kNotAcceptable,         // 406 no representation of the result matches Accept / format
  kJobNotFinished,        // 409 the job has no result yet
  kNoResult,              // 409 the job ended without a plan
  kJobFinished,           // 409 cancel of a job that has already ended
  kJobActive,             // 409 delete of a job that is still queued or running
  kLengthRequired,        // 411 a body without Content-Length
  kPayloadTooLarge,       // 413 a body over the configured limit
  kUriTooLong,            // 414 a request line over the HTTP library's limit
  kRangeNotSatisfiable,   // 416 (Content-Range: bytes */LENGTH) a Range past the end
  kUnsupportedMediaType,  // 415 a body that is not application/json (or is compressed)
  kValidationFailed,      // 422 the document is JSON but wrong: errors lists every field
  kIdempotencyKeyReused,  // 422 an Idempotency-Key sent again with a different body
  kFormatNeedsInput,      // 422 the format needs input the scenario lacks (GeoJSON: /origin)
  kNothingToFly,          // 422 a format of a plan without a trajectory (a failed solve's)
  kHeadersTooLarge,       // 431 a header line over the HTTP library's limit
  kQueueFull,             // 503 (Retry-After) every queue slot is taken
  kShuttingDown,          // 503 (Retry-After) the server is stopping
  kTooManyStreams,        // 503 (Retry-After) every event stream slot is taken
  kStoreUnavailable,      // 503 (Retry-After) the shared job store cannot be reached
  kInsufficientStorage,   // 507 (Retry-After) the store holds --max-store-bytes of jobs
  kInternal,              // 500 a bug
  kNotImplemented,        // 501 a method this server serves on no route (TRACE, PUT, ...)
  kTooManyConnections,    // 503 (Retry-After) every connection slot is taken
  kReplanBusy,            // 503 (Retry-After) --max-replans replans are running
};

struct ProblemInfo {
  ProblemCode code;
  int status;
  const char* slug;   // the last part of the type URI, and the "code" member
  const char* title;  // the same for every occurrence of the code (RFC 9457 3.1.3)
};
const ProblemInfo& problem_info(ProblemCode code);
const std::vector<ProblemInfo>& problem_table();

// One bad thing in a request: a JSON pointer into the body, or the name of a parameter.
struct FieldError {
  std::string pointer;    // RFC 6901 pointer into the body ("" = the whole body)
  std::string parameter;  // or a query parameter / header name; then pointer is unused
  std::string message;
};

// The api's input errors as this service's (prefix put in front of every pointer).
std::vector<FieldError> field_errors(const std::vector<api::InputError>& errors,
                                     const std::string& prefix = "");

// Thrown by the service's request handling; the server answers it as problem+json.
class ProblemError : public std::exception {
 public:
  ProblemError(ProblemCode code, std::string detail, std::vector<FieldError> errors = {});
  const char* what() const noexcept override { return detail.c_str(); }

  ProblemCode code;
  std::string detail;
  std::vector<FieldError> errors;
  int retry_after_s = 0;  // > 0: sent as Retry-After (503s)
};

// The type URI of a code: "urn:buoyplan:problem:<slug>".
std::string problem_type(ProblemCode code);

// The problem document: type, title, status, detail, instance, code, request_id, errors.
nlohmann::json problem_json(const ProblemError& problem, const std::string& instance,
                            const std::string& request_id);
// The problem of a problem_json document (a child's answer), or nullopt for an unknown code.
std::optional<ProblemError> problem_from_json(const nlohmann::json& document);

}  // namespace buoyplan::service
