// Every place this server works around cpp-httplib 0.11.4 (Debian 12's), and why. Most are
// here; the rest sit where they act, and are listed so that an upgrade of httplib can
// revisit each one:
//
// Here (httplib_compat.cpp):
// - accept(): 0.11.4 hands a task queue no socket; this accept() remembers it for the
//   ConnectionGuard (http_limits.h), which httplib calls next on the same thread.
// - read_headers: 0.11.4 percent-decodes every header value; ours keeps them as sent.
// - parse_range_header: 0.11.4 answers and cuts Range itself (every part of a multipart
//   answer in memory, JSON routes too); ours reports none, the server answers (byte_range.h).
//   These three replace httplib's functions at link time: the library calls them through
//   its PLT, so the dynamic linker binds the calls to the definitions of the executable.
// - reuse_address_only: 0.11.4's default socket options add SO_REUSEPORT.
// - set_listen_backlog: 0.11.4 listens with a backlog of 5.
// - request_line_fault: why 0.11.4 refused a request line (it answers a bare 400).
// - answer_past_httplib: 0.11.4 writes nothing once the client half-closed.
// Elsewhere:
// - http_limits.h, ConnectionGuard: 0.11.4's thread pool is fixed and a read timeout
//   bounds one recv, not a request.
// - middleware.cpp, before_routing: a bodyless POST is answered before httplib would wait
//   for a body; Transfer-Encoding and a missing Content-Length are refused before the body
//   is read (0.11.4 bounds only a Content-Length); HEAD says Accept-Ranges: none where no
//   range is served (0.11.4 says bytes on every HEAD).
//
// This header includes httplib.h: never include an Eigen or solver header with it.
#pragma once

#include <httplib.h>

#include <string>

namespace buoyplan::service {

// The socket the last accept() on this thread returned, once (-1 after).
int take_accepted_socket();

// Socket options with SO_REUSEADDR only (a restart may bind over TIME_WAIT sockets), not
// SO_REUSEPORT, which lets a second server share a port already served. The listening
// socket is stored in *listen_socket (bind() then widens its backlog).
void reuse_address_only(httplib::Server& server, int* listen_socket);

// The backlog of a listening socket.
bool set_listen_backlog(int listening_socket, int backlog);

// What 0.11.4's parse_request_line refused, or "" if it accepted the line.
std::string request_line_fault(const httplib::Request& req);

// Writes res (status 400, Connection: close) to the client past httplib, for a client that
// half-closed after sending a body short of its Content-Length: it still reads.
void answer_past_httplib(const httplib::Response& res);

}  // namespace buoyplan::service
