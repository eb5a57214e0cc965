#include "service/http/http_limits.h"

#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <string_view>
#include <system_error>

#include "service/app/log.h"
#include "service/http/httplib_compat.h"
#include "service/http/problem.h"

namespace buoyplan::service {
namespace {

// The connection this thread serves, and its guard's limits.
thread_local ConnectionGuard::Connection* tl_connection = nullptr;
thread_local const ConnectionLimits* tl_limits = nullptr;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
std::int64_t after_s(double seconds) { return now_ns() + static_cast<std::int64_t>(seconds * 1e9); }

// Sends all of text without blocking the accept loop; a client too slow to take a few
// hundred bytes at once loses them.
void send_now(int socket, const std::string& text) {
  (void)!::send(socket, text.data(), text.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
}

}  // namespace

ConnectionGuard::ConnectionGuard(const ConnectionLimits& limits)
    : limits_(limits), watchdog_([this] { watch(); }) {}

ConnectionGuard::~ConnectionGuard() { shutdown(); }

void ConnectionGuard::enqueue(std::function<void()> serve) {
  const int socket = take_accepted_socket();
  std::unique_lock<std::mutex> lock(mutex_);
  ++counts_.accepted;
  if (socket >= 0 && static_cast<int>(open_.size()) >= limits_.max_connections &&
      !close_an_idle_connection()) {
    ++counts_.refused;
    lock.unlock();
    refuse(socket);  // serve is dropped: it would only have served and closed this socket
    return;
  }
  open_.emplace_back();
  const auto connection = std::prev(open_.end());
  connection->fd = socket >= 0 ? ::dup(socket) : -1;
  connection->deadline_ns = after_s(limits_.header_timeout_s);
  lock.unlock();
  try {
    std::thread([this, connection, serve = std::move(serve)]() mutable {
      serve_connection(connection, std::move(serve));
    }).detach();
  } catch (const std::system_error&) {  // no thread to be had: as over the cap
    lock.lock();
    if (connection->fd >= 0) ::close(connection->fd);
    open_.erase(connection);
    ++counts_.refused;
    lock.unlock();
    if (socket >= 0) refuse(socket);
  }
}

void ConnectionGuard::serve_connection(std::list<Connection>::iterator connection,
                                       std::function<void()> serve) {
  tl_connection = &*connection;
  tl_limits = &limits_;
  serve();  // httplib reads and answers requests until the connection closes
  serve = nullptr;
  tl_connection = nullptr;
  tl_limits = nullptr;
  std::lock_guard<std::mutex> lock(mutex_);
  if (connection->fd >= 0) ::close(connection->fd);
  open_.erase(connection);
  ended_.notify_all();  // under the lock: shutdown() cannot return (and free this) before
}

// The idle keep-alive that has been idle longest is not known; any idle one will do: each
// was idle at least since its last answer, and a client reconnects when it needs to.
bool ConnectionGuard::close_an_idle_connection() {
  for (Connection& c : open_) {
    if (c.cut || !c.idle || c.fd < 0) continue;
    ::shutdown(c.fd, SHUT_RDWR);
    c.cut = true;
    ++counts_.idle_closed;
    return true;
  }
  return false;
}

void ConnectionGuard::refuse(int socket) {
  ProblemError problem(
      ProblemCode::kTooManyConnections,
      "all " + std::to_string(limits_.max_connections) + " connections are in use; retry later");
  const std::string body = problem_json(problem, "", "").dump();
  send_now(socket, "HTTP/1.1 503 Service Unavailable\r\nConnection: close\r\nRetry-After: " +
                       std::to_string(limits_.retry_after_s) +
                       "\r\nContent-Type: application/problem+json\r\nContent-Length: " +
                       std::to_string(body.size()) + "\r\n\r\n" + body);
  ::shutdown(socket, SHUT_RDWR);
  ::close(socket);
  log::warn("connection_refused", {{"open", limits_.max_connections}});
}

void ConnectionGuard::watch() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_ || !open_.empty()) {
    ended_.wait_for(lock, std::chrono::milliseconds(200));
    const std::int64_t now = now_ns();
    for (Connection& c : open_) {
      if (c.cut || c.fd < 0 || c.deadline_ns.load() > now) continue;
      // httplib's thread sees the end of the stream at once and closes the connection.
      ::shutdown(c.fd, SHUT_RDWR);
      c.cut = true;
      ++counts_.timed_out;
      log::warn("connection_timeout", {{"idle", c.idle.load()}});
    }
  }
}

void ConnectionGuard::shutdown() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    stopping_ = true;
    ended_.wait(lock, [this] { return open_.empty(); });
  }
  if (watchdog_.joinable()) watchdog_.join();
}

ConnectionCounts ConnectionGuard::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  ConnectionCounts out = counts_;
  out.open = open_.size();
  return out;
}

namespace connection {

void headers_read(bool body_follows) {
  if (!tl_connection) return;
  tl_connection->idle = false;
  tl_connection->deadline_ns =
      body_follows ? after_s(tl_limits->body_timeout_s) : ConnectionGuard::Connection::kNoDeadline;
}

void body_read() {
  if (tl_connection) tl_connection->deadline_ns = ConnectionGuard::Connection::kNoDeadline;
}

// httplib closes a keep-alive after keep_alive_s of silence; the deadline also bounds the
// next request's headers, which may start at any time in that window.
void answered() {
  if (!tl_connection) return;
  tl_connection->idle = true;
  tl_connection->deadline_ns = after_s(tl_limits->keep_alive_s + tl_limits->header_timeout_s);
}

bool client_connected() {
  if (!tl_connection || tl_connection->fd < 0) return true;
  char byte;
  const ssize_t n = ::recv(tl_connection->fd, &byte, 1, MSG_PEEK | MSG_DONTWAIT);
  if (n == 0) return false;  // the client's FIN
  return n > 0 || errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR;
}

bool send_past_httplib(const std::string& text) {
  if (!tl_connection || tl_connection->fd < 0) return false;
  return ::send(tl_connection->fd, text.data(), text.size(), MSG_NOSIGNAL) ==
         static_cast<ssize_t>(text.size());
}

}  // namespace connection

}  // namespace buoyplan::service
