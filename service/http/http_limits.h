// Connections at the door: a thread for each connection up to a cap, deadlines for reading
// a request's headers and body, and room for new clients when idle keep-alives fill the cap.
//
// Why not httplib's ThreadPool: its threads are fixed and each connection holds one for as
// long as it lives, so 64 slow or idle connections starve every other client, and
// set_read_timeout bounds one recv, not a request (a header line every 5 s never trips a
// 10 s timeout). httplib 0.11.4 hands a task queue no socket: the accept() of
// httplib_compat.cpp remembers it for ConnectionGuard::enqueue, which httplib calls next on
// the same thread.
// The guard keeps a dup() of each socket, so that a watchdog can shutdown() one whose
// deadline passed (the dup's number is never reused while the guard holds it).
//
// This translation unit includes httplib.h: never include an Eigen or solver header with it.
#pragma once

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <list>
#include <mutex>
#include <string>
#include <thread>

#include "service/http/connections.h"

namespace buoyplan::service {

// httplib's task queue (Server::new_task_queue): one thread per connection.
class ConnectionGuard : public httplib::TaskQueue {
 public:
  explicit ConnectionGuard(const ConnectionLimits& limits);
  ~ConnectionGuard() override;
  void enqueue(std::function<void()> serve) override;
  // Waits for every connection to end (httplib calls it when listening stops).
  void shutdown() override;
  ConnectionCounts counts() const;

  // One open connection; its thread keeps a pointer to it (connection::*).
  struct Connection {
    int fd = -1;  // a dup() of the socket, closed when the connection ends
    std::atomic<std::int64_t> deadline_ns{kNoDeadline};  // steady clock
    std::atomic<bool> idle{false};  // between an answer and the next request's headers
    bool cut = false;               // shut down by the watchdog (guarded by mutex_)
    static constexpr std::int64_t kNoDeadline = INT64_MAX;
  };

 private:
  void serve_connection(std::list<Connection>::iterator connection, std::function<void()> serve);
  bool close_an_idle_connection();  // with mutex_ held
  void refuse(int socket);
  void watch();

  const ConnectionLimits limits_;
  mutable std::mutex mutex_;
  std::condition_variable ended_;
  std::list<Connection> open_;
  ConnectionCounts counts_;
  bool stopping_ = false;
  std::thread watchdog_;
};

// Calls on the thread that serves a connection (no-ops on any other thread).
namespace connection {
// The headers are read; a body follows (its deadline starts) or not (no deadline: the
// handler may long-poll or stream).
void headers_read(bool body_follows);
void body_read();
// The answer was written: the connection is idle until the next request.
void answered();
// False when the client has closed its side (or reset): a long-poll or stream can end.
bool client_connected();
// Writes text to the client past httplib, which writes nothing once the client has
// half-closed (its is_writable() peeks for the FIN); false when it could not.
bool send_past_httplib(const std::string& text);
}  // namespace connection

}  // namespace buoyplan::service
