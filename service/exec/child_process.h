// One child process run to its end: posix_spawn (never fork from the threaded server), the
// input on its stdin, its stdout collected, its stderr handed over line by line, and a stop
// request turned into SIGTERM, then SIGKILL after a grace period. All over pipes.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace buoyplan::service {

struct ChildSpec {
  std::string path;                           // the executable
  std::vector<std::string> argv;              // argv[0] included
  std::string input;                          // written to stdin, which is then closed
  std::size_t max_output_bytes = 256u << 20;  // more stdout is read and dropped
  double kill_grace_s = 2;                    // SIGTERM, then SIGKILL this much later
  // The child's address space (RLIMIT_AS), set before it runs a line of its own; 0 = none.
  // Past it allocations fail: `buoyplan solve` then exits kExitOutOfMemory
  // (child_protocol.h).
  std::size_t memory_limit_bytes = 0;
};

struct ChildHooks {
  std::function<void(pid_t)> started;                 // right after the spawn
  std::function<void(std::string_view)> stderr_line;  // each line, without its '\n'
  std::function<bool()> should_stop;                  // polled every ~20 ms
};

struct ChildExit {
  bool spawned = false;
  std::string spawn_error;  // when !spawned
  pid_t pid = -1;
  bool exited = false;  // exit_code is valid
  int exit_code = -1;
  bool signaled = false;  // signal is valid
  int signal = 0;
  bool terminated = false;  // we sent SIGTERM
  bool killed = false;      // we sent SIGKILL
  bool output_truncated = false;
  std::string output;  // stdout
  double wall_s = 0;
};

// Blocks until the child has exited and been reaped. Never throws for the child's sake.
ChildExit run_child(const ChildSpec& spec, const ChildHooks& hooks);

}  // namespace buoyplan::service
