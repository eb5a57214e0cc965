#include "service/exec/child_side.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <ostream>

#include "service/exec/child_protocol.h"

namespace buoyplan::service {
namespace {

std::atomic<bool> g_stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");

extern "C" void request_stop(int) { g_stop_requested.store(true); }

double seconds(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

}  // namespace

StopOnSignal::StopOnSignal() {
  g_stop_requested.store(false);
  struct sigaction action {};
  action.sa_handler = request_stop;
  sigemptyset(&action.sa_mask);
  sigaction(kStopSignal, &action, &previous_);
}

StopOnSignal::~StopOnSignal() { sigaction(kStopSignal, &previous_, nullptr); }

bool StopOnSignal::requested() { return g_stop_requested.load(); }

SolveWatch::SolveWatch(std::ostream& err, bool print, std::function<void()> write_cancelled)
    : err_(err),
      print_(print),
      write_cancelled_(std::move(write_cancelled)),
      thread_([this] { watch(); }) {}

SolveWatch::~SolveWatch() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

IterationCallback SolveWatch::callback() {
  return [this](const IterationSummary& p) {
    std::lock_guard<std::mutex> lock(mutex_);
    last_ = p;
    last_at_ = Clock::now();
    print(p);
    return !StopOnSignal::requested();
  };
}

void SolveWatch::solved() {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ = true;
}

void SolveWatch::print(IterationSummary p) {
  // A report timed just before a heartbeat may arrive just after it.
  p.elapsed_s = printed_elapsed_s_ = std::max(p.elapsed_s, printed_elapsed_s_);
  if (print_) err_ << progress_line(p) << std::endl;  // flushed: the parent reads it live
}

void SolveWatch::watch() {
  std::optional<Clock::time_point> stop_seen;
  std::unique_lock<std::mutex> lock(mutex_);
  while (!done_) {
    wake_.wait_for(lock, std::chrono::milliseconds(50));
    if (done_) break;
    const Clock::time_point now = Clock::now();
    if (!stop_seen && StopOnSignal::requested()) stop_seen = now;
    if (stop_seen && seconds(now - *stop_seen) >= kChildStopGraceS) {
      write_cancelled_();
      std::_Exit(kExitInfeasible);
    }
    if (last_ && seconds(now - last_at_) >= kChildHeartbeatS) {
      last_->elapsed_s += seconds(now - last_at_);
      last_at_ = now;
      print(*last_);
    }
  }
}

}  // namespace buoyplan::service
