// The progress a job's callback hears. A solve is made of parts that each count on their
// own: every optimiser run (an Ipopt solve, an SCA subproblem, a regrid) numbers its
// iterations from 0, a tour solves each leg as a transit or a cyclical mission with its own
// clock, and a leg's or a lap's energy is not the mission's. The relay is the one place that
// turns these into the job's reports (issue 21):
// - iteration counts the optimiser's iterations over the whole job: a report numbered below
//   the one before it starts a new run, which is counted on from where the last one ended;
// - elapsed_s is the job's clock, from the start of the solve;
// - best_energy_J is the least energy so far of a whole plan that passed the evaluator, as
//   the parts report it; the last report, of the plan the solve returns, adds its energy.
#pragma once

#include <string>

#include "solver/internal/clock.h"
#include "solver/options.h"
#include "solver/plan.h"

namespace buoyplan {

class ProgressRelay {
 public:
  // Reports go on to `to` (none when it is empty); it must outlive the relay.
  explicit ProgressRelay(const IterationCallback& to);
  ProgressRelay(const ProgressRelay&) = delete;
  ProgressRelay& operator=(const ProgressRelay&) = delete;

  // The callback for the solve; it refers to the relay, which must outlive the solve.
  IterationCallback callback();
  // The last report, phase "done": the job's iterations and time, and the best energy with
  // the returned plan's (when the evaluator passed it).
  void finish(const Plan& plan);

 private:
  bool relay(IterationSummary it);

  const IterationCallback& to_;
  const internal::Clock::time_point start_;
  int last_run_iteration_ = 0;  // as the run being relayed numbered its last report
  int earlier_runs_ = 0;        // iterations of the runs before it
  double best_energy_J_ = IterationSummary::kUnknown;
};

// The callback for one part of a job whose plan is not the job's (a tour's leg): its
// reports go on to `to` with the phase named after the part ("leg 3/7 nlp") and without
// a best energy.
IterationCallback part_of(const IterationCallback& to, std::string name);

}  // namespace buoyplan
