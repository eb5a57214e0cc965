// POST /v1/evaluate: the evaluator, in a child process of its own (evaluate_child.h).
#include <httplib.h>

#include "service/exec/evaluate_child.h"
#include "service/http/handlers/handlers.h"
#include "service/http/respond.h"

namespace buoyplan::service {

void evaluate(HandlerContext& context, const httplib::Request& req, httplib::Response& res,
              const PathParams&) {
  send_json(res, 200, evaluate_in_child(req.body, context.limits, evaluate_child(context.config)));
}

}  // namespace buoyplan::service
