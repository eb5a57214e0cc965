// The HTTP/JSON API (openapi.yaml): routes only, each parse -> validate -> call -> render.
// cpp-httplib stays behind this header (it breaks Eigen), in server.cpp and events.cpp.
#pragma once

#include <memory>

#include "service/auth.h"
#include "service/config.h"
#include "service/jobs.h"
#include "service/metrics.h"
#include "service/workers.h"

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

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace buoyplan::service
