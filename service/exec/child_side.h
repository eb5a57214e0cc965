// The solve child's side of the stop rules and the progress line (child_protocol.h): what
// `buoyplan solve` does while it solves, so that the parent can watch and stop it.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <iosfwd>
#include <mutex>
#include <optional>
#include <thread>

#include <signal.h>

#include "solver/options.h"

namespace buoyplan::service {

// kStopSignal asks a solve to stop: the progress callback then returns false, and the
// solver returns its best plan so far with status "cancelled" within about one iteration.
// Installs the handler for the lifetime of one solve and restores the old one after.
class StopOnSignal {
 public:
  StopOnSignal();
  ~StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

  static bool requested();

 private:
  struct sigaction previous_ {};
};

// A thread beside one solve, for the phases that report nothing for long: Ipopt's first
// factorization, or one iteration of a fine grid, holds the solving thread for seconds
// (3150 slots: 1-2 s of CPU before the first nlp iteration; 20000 slots: several times
// that). Issue 12 asks every phase to report at least every 2 s and to honour SIGTERM
// within 1 s:
// - after kChildHeartbeatS without a report it repeats the last one, its elapsed_s brought
//   up to date on the solve's clock (the phase and iteration say where the solve is); no
//   line says less time than the one before it, whichever thread wrote it;
// - kChildStopGraceS after the stop signal, if the solve has not returned, it calls
//   write_cancelled (a cancelled plan without a trajectory) and ends the process
//   (kExitInfeasible: no plan), the solving thread still inside Ipopt. Most cancels return
//   a best plan before then.
class SolveWatch {
 public:
  // print: write progress lines to err (--progress).
  SolveWatch(std::ostream& err, bool print, std::function<void()> write_cancelled);
  ~SolveWatch();
  SolveWatch(const SolveWatch&) = delete;
  SolveWatch& operator=(const SolveWatch&) = delete;

  // The solve's callback: reports progress (when asked to), false once a stop was asked.
  IterationCallback callback();
  // The solve has returned: the caller writes its plan, and the watch writes nothing.
  void solved();

 private:
  using Clock = std::chrono::steady_clock;

  void print(IterationSummary p);  // with mutex_ held
  void watch();

  std::ostream& err_;
  const bool print_;
  const std::function<void()> write_cancelled_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::optional<IterationSummary> last_;
  Clock::time_point last_at_{};
  double printed_elapsed_s_ = 0;
  std::thread thread_;
};

}  // namespace buoyplan::service
