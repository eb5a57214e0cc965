#include "service/http/httplib_compat.h"

#include <sys/socket.h>

#include <set>
#include <utility>
#include <string_view>

#include "service/http/http_limits.h"

namespace buoyplan::service {
namespace {

// The socket the last accept() on this thread returned (httplib's accept loop).
thread_local int tl_accepted_socket = -1;

int query_parts(const std::string& target) {
  int parts = 0;
  for (std::size_t begin = 0; begin <= target.size();) {
    const std::size_t end = std::min(target.find('?', begin), target.size());
    if (end > begin) ++parts;
    begin = end + 1;
  }
  return parts;
}

}  // namespace

int take_accepted_socket() { return std::exchange(tl_accepted_socket, -1); }

void reuse_address_only(httplib::Server& server, int* listen_socket) {
  server.set_socket_options([listen_socket](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
    *listen_socket = sock;
  });
}

bool set_listen_backlog(int listening_socket, int backlog) {
  return ::listen(listening_socket, backlog) == 0;
}

// 0.11.4 fills method, target and version from the first three words, then checks the method
// (case-sensitive) and the version, and sets path only after both passed; last it refuses a
// target of more than two '?'-separated parts (empty parts skipped).
std::string request_line_fault(const httplib::Request& req) {
  static const std::set<std::string> methods{"GET",     "HEAD",    "POST",  "PUT",   "DELETE",
                                             "CONNECT", "OPTIONS", "TRACE", "PATCH", "PRI"};
  if (req.version.empty()) return "it is not METHOD TARGET VERSION";
  if (!methods.count(req.method))
    return "unknown method \"" + req.method + "\" (methods are upper case)";
  if (req.version != "HTTP/1.1" && req.version != "HTTP/1.0")
    return "version " + req.version + " is not served; this server speaks HTTP/1.1";
  if (req.path.empty()) return "it is not METHOD TARGET VERSION, with a path";
  if (query_parts(req.target) > 2) return "the target has more than one '?'";
  return "";
}

void answer_past_httplib(const httplib::Response& res) {
  std::string text = "HTTP/1.1 400 Bad Request\r\nConnection: close\r\n";
  for (const auto& [name, value] : res.headers) text += name + ": " + value + "\r\n";
  text += "Content-Length: " + std::to_string(res.body.size()) + "\r\n\r\n" + res.body;
  connection::send_past_httplib(text);
}

}  // namespace buoyplan::service

// httplib's accept loop calls accept(); this one remembers the socket for the enqueue that
// follows on the same thread. It is the only accept() in the process.
extern "C" int accept(int listening, sockaddr* __restrict address, socklen_t* __restrict length) {
  const int socket = ::accept4(listening, address, length, 0);
  buoyplan::service::tl_accepted_socket = socket;
  return socket;
}

// httplib 0.11.4 percent-decodes every header value (parse_header calls decode_url), so that
// `X-Request-Id: my%2Did` read as my-id and the Idempotency-Keys k%41 and kA as one key. This
// is its read_headers with the value kept as sent. Header values are opaque bytes.
namespace httplib::detail {
bool read_headers(Stream& strm, Headers& headers) {
  char buffer[2048];
  stream_line_reader line_reader(strm, buffer, sizeof buffer);
  for (;;) {
    if (!line_reader.getline()) return false;
    if (!line_reader.end_with_crlf()) continue;  // as httplib: a line without CRLF is skipped
    if (line_reader.size() == 2) return true;    // the blank line ends the headers
    if (line_reader.size() > CPPHTTPLIB_HEADER_MAX_LENGTH) return false;
    const std::string_view line(line_reader.ptr(), line_reader.size() - 2);
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos) continue;
    const std::size_t begin = line.find_first_not_of(" \t", colon + 1);
    const std::size_t end = line.find_last_not_of(" \t");
    if (begin == std::string_view::npos) continue;  // as httplib: an empty value is dropped
    headers.emplace(std::string(line.substr(0, colon)),
                    std::string(line.substr(begin, end + 1 - begin)));
  }
}

// Ranges are the server's to answer (byte_range.h) where they help: httplib is told there
// are none.
bool parse_range_header(const std::string&, Ranges& ranges) {
  ranges.clear();
  return true;
}
}  // namespace httplib::detail
