// The HTTP/JSON API (openapi.yaml): routes only, each parse -> validate -> call -> render.
// cpp-httplib stays behind this header (it breaks Eigen): only service/http/*.cpp include it.
#pragma once

#include <memory>

#include "service/http/auth.h"
#include "service/app/config.h"
#include "service/jobs/job_manager.h"
#include "service/app/metrics.h"
#include "service/exec/worker_pool.h"

namespace buoyplan::service {

class HttpServer {
 public:
  // keys: --api-keys (none: /v1 is open).
  HttpServer(const Config& config, JobManager& jobs, WorkerPool& workers, Metrics& metrics,
             ApiKeys keys = {});
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Binds config.host:config.port (port 0: a free one). Returns the port, or -1.
  int bind();
  // Serves until stop(); returns false when listening failed.
  bool run();
  // Stops accepting connections and returns once the server threads have ended.
  void stop();
  // The keys every request from now on is checked against (SIGHUP reloads --api-keys): a
  // key no longer in the set is refused at once. A request already past its check (an open
  // event stream, a long-poll) runs to its end.
  void replace_api_keys(ApiKeys keys);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace buoyplan::service
