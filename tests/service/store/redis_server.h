// A real redis-server for the store tests: Debian's, started on first use on a free
// loopback port in its own temporary folder, stopped when the test binary exits.
#pragma once

#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>

#include "service/store/redis/redis_store.h"

namespace buoyplan::service::testing {

inline int free_loopback_port() {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof address;
  if (s < 0 || bind(s, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
      getsockname(s, reinterpret_cast<sockaddr*>(&address), &length) != 0)
    throw std::runtime_error("no free loopback port");
  close(s);
  return ntohs(address.sin_port);
}

// Debian's redis-server, started on first use and stopped when the test binary exits (or
// killed with it: PR_SET_PDEATHSIG). No persistence; each backend gets a database of its own.
class RedisServerProcess {
 public:
  static RedisServerProcess& instance() {
    static RedisServerProcess server;
    return server;
  }

  std::string url_of_new_database() {
    if (next_database_ >= kDatabases) throw std::runtime_error("out of Redis databases");
    return base_url() + "/" + std::to_string(next_database_++);
  }
  int port() const { return port_; }

  ~RedisServerProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
    }
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }

 private:
  static constexpr int kDatabases = 1000;

  RedisServerProcess() {
    char folder[] = "/tmp/buoyplan-conformance-redis-XXXXXX";
    if (!mkdtemp(folder)) throw std::runtime_error("mkdtemp failed");
    dir_ = folder;
    port_ = free_loopback_port();
    const std::string port = std::to_string(port_), databases = std::to_string(kDatabases),
                      log = dir_ + "/redis.log";
    pid_ = fork();
    if (pid_ == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      execlp("redis-server", "redis-server", "--bind", "127.0.0.1", "--port", port.c_str(), "--dir",
             dir_.c_str(), "--logfile", log.c_str(), "--appendonly", "no", "--save", "",
             "--protected-mode", "yes", "--databases", databases.c_str(),
             static_cast<char*>(nullptr));
      _exit(127);
    }
    RedisStore probe(base_url(), StoreOptions{});
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!probe.check_health().empty()) {
      if (waitpid(pid_, nullptr, WNOHANG) == pid_ || std::chrono::steady_clock::now() > deadline) {
        pid_ = -1;
        throw std::runtime_error(
            "redis-server did not start (is Debian's redis-server "
            "installed? see deps.txt); its log: " +
            log);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  std::string base_url() const { return "redis://127.0.0.1:" + std::to_string(port_); }

  std::string dir_;
  int port_ = 0;
  pid_t pid_ = -1;
  int next_database_ = 1;
};

}  // namespace buoyplan::service::testing
