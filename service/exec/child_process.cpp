#include "service/exec/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

#include "service/exec/child_protocol.h"

extern char** environ;

namespace buoyplan::service {
namespace {

using Clock = std::chrono::steady_clock;

// A file descriptor closed when it goes out of scope.
class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() { close(); }
  int get() const { return fd_; }
  bool open() const { return fd_ >= 0; }
  void reset(int fd) {
    close();
    fd_ = fd;
  }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
};

// Both ends close on exec: a child spawned by another worker thread must not inherit them
// (it would hold this child's pipes open, and EOF would never come).
bool make_pipe(Fd& read_end, Fd& write_end) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) return false;
  read_end.reset(fds[0]);
  write_end.reset(fds[1]);
  return true;
}

void set_nonblocking(int fd) { fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK); }

std::string errno_text(const char* what, int error) {
  return std::string(what) + ": " + std::strerror(error);
}

// posix_spawn with the child's stdio on pipes, every other descriptor closed, signals at
// their defaults and unblocked (the server blocks SIGTERM/SIGINT and ignores SIGPIPE), and
// its own process group (a terminal's Ctrl-C reaches the server, which decides).
int spawn(const ChildSpec& spec, int in, int out, int err, pid_t* pid) {
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attr;
  posix_spawn_file_actions_init(&actions);
  posix_spawnattr_init(&attr);
  posix_spawn_file_actions_adddup2(&actions, in, 0);
  posix_spawn_file_actions_adddup2(&actions, out, 1);
  posix_spawn_file_actions_adddup2(&actions, err, 2);
  posix_spawn_file_actions_addclosefrom_np(&actions, 3);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  for (int s : {SIGPIPE, SIGTERM, SIGINT, SIGHUP, SIGQUIT}) sigaddset(&defaults, s);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr,
                           POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);
  std::vector<char*> argv;
  for (const std::string& a : spec.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const int rc = posix_spawn(pid, spec.path.c_str(), &actions, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  return rc;
}

}  // namespace

ChildExit run_child(const ChildSpec& spec, const ChildHooks& hooks) {
  ChildExit result;
  const Clock::time_point start = Clock::now();
  Fd in_read, in_write, out_read, out_write, err_read, err_write;
  if (!make_pipe(in_read, in_write) || !make_pipe(out_read, out_write) ||
      !make_pipe(err_read, err_write)) {
    result.spawn_error = errno_text("pipe", errno);
    return result;
  }
  pid_t pid = -1;
  if (const int rc = spawn(spec, in_read.get(), out_write.get(), err_write.get(), &pid); rc != 0) {
    result.spawn_error = errno_text("posix_spawn", rc);
    return result;
  }
  result.spawned = true;
  result.pid = pid;
  if (spec.memory_limit_bytes > 0) {
    // glibc's posix_spawn returns once the child has exec'd (CLONE_VFORK): the limit
    // applies to the new program from (almost) its first allocation.
    const rlimit limit{spec.memory_limit_bytes, spec.memory_limit_bytes};
    if (prlimit(pid, RLIMIT_AS, &limit, nullptr) != 0) {
      result.spawn_error = errno_text("prlimit", errno);
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
      result.spawned = false;
      return result;
    }
  }
  in_read.close();
  out_write.close();
  err_write.close();
  set_nonblocking(in_write.get());
  set_nonblocking(out_read.get());
  set_nonblocking(err_read.get());
  if (hooks.started) hooks.started(pid);

  Clock::time_point terminated_at{};
  // Asks the child to stop when the caller wants it, and insists after the grace period.
  auto enforce_stop = [&] {
    if (!result.terminated && hooks.should_stop && hooks.should_stop()) {
      kill(pid, kStopSignal);
      result.terminated = true;
      terminated_at = Clock::now();
    }
    if (result.terminated && !result.killed &&
        Clock::now() - terminated_at > std::chrono::duration<double>(spec.kill_grace_s)) {
      kill(pid, SIGKILL);
      result.killed = true;
    }
  };

  std::size_t written = 0;
  std::string err_buffer;
  char chunk[65536];
  while (out_read.open() || err_read.open()) {
    pollfd fds[3];
    int n = 0;
    int in_index = -1, out_index = -1, err_index = -1;
    if (in_write.open()) {
      in_index = n;
      fds[n++] = {in_write.get(), POLLOUT, 0};
    }
    if (out_read.open()) {
      out_index = n;
      fds[n++] = {out_read.get(), POLLIN, 0};
    }
    if (err_read.open()) {
      err_index = n;
      fds[n++] = {err_read.get(), POLLIN, 0};
    }
    const int ready = poll(fds, static_cast<nfds_t>(n), 20);
    if (ready < 0 && errno != EINTR) break;
    if (in_index >= 0 && fds[in_index].revents) {
      if (fds[in_index].revents & (POLLERR | POLLHUP)) {
        in_write.close();  // the child stopped reading: it will say why
      } else {
        const ssize_t w =
            write(in_write.get(), spec.input.data() + written, spec.input.size() - written);
        if (w > 0) written += static_cast<std::size_t>(w);
        if ((w < 0 && errno != EAGAIN && errno != EINTR) || written == spec.input.size())
          in_write.close();
      }
    } else if (in_write.open() && written == spec.input.size()) {
      in_write.close();
    }
    if (out_index >= 0 && fds[out_index].revents) {
      const ssize_t r = read(out_read.get(), chunk, sizeof chunk);
      if (r > 0) {
        const std::size_t room = spec.max_output_bytes - result.output.size();
        const std::size_t take = std::min(room, static_cast<std::size_t>(r));
        result.output.append(chunk, take);
        if (take < static_cast<std::size_t>(r)) result.output_truncated = true;
      } else if (r == 0 || (errno != EAGAIN && errno != EINTR)) {
        out_read.close();
      }
    }
    if (err_index >= 0 && fds[err_index].revents) {
      const ssize_t r = read(err_read.get(), chunk, sizeof chunk);
      if (r > 0) {
        err_buffer.append(chunk, static_cast<std::size_t>(r));
        std::size_t begin = 0;
        for (std::size_t nl; (nl = err_buffer.find('\n', begin)) != std::string::npos;
             begin = nl + 1)
          if (hooks.stderr_line)
            hooks.stderr_line(std::string_view(err_buffer).substr(begin, nl - begin));
        err_buffer.erase(0, begin);
        if (err_buffer.size() > 65536) err_buffer.erase(0, err_buffer.size() - 65536);
      } else if (r == 0 || (errno != EAGAIN && errno != EINTR)) {
        err_read.close();
      }
    }
    enforce_stop();
  }
  if (!err_buffer.empty() && hooks.stderr_line) hooks.stderr_line(err_buffer);
  in_write.close();

  // The pipes are closed: the child is exiting. Reap it, still enforcing a stop.
  int status = 0;
  for (;;) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) {
      status = 0;
      break;
    }
    enforce_stop();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (WIFEXITED(status)) {
    result.exited = true;
    result.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    result.signaled = true;
    result.signal = WTERMSIG(status);
  }
  result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace buoyplan::service
