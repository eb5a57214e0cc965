"""The runner's process handling and --only, without the solver: a child's exit code and CPU
time through os.wait4, its timeout, and the runs a section declares it reads."""

import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

from buoybench.bench import Bench
from buoybench.results import SolvedResults
from buoybench.running import Runner, longest_iteration_s, wait_with_cpu_time


def python(code):
    return subprocess.Popen([sys.executable, "-c", code], start_new_session=True)


class WaitWithCpuTime(unittest.TestCase):
    def test_exit_code_and_cpu_time(self):
        proc = python("import sys; sum(range(10**5)); sys.exit(3)")
        cpu = wait_with_cpu_time(proc, 60)
        self.assertEqual(proc.returncode, 3)
        self.assertIsInstance(cpu, float)
        self.assertGreater(cpu, 0.0)

    def test_timeout_raises_and_the_child_can_still_be_reaped(self):
        proc = python("import time; time.sleep(60)")
        with self.assertRaises(subprocess.TimeoutExpired):
            wait_with_cpu_time(proc, 0.05)
        proc.kill()
        wait_with_cpu_time(proc, None)
        self.assertLess(proc.returncode, 0)  # ended by a signal


def record(iteration, elapsed_s):
    return {"iteration": iteration, "elapsed_s": elapsed_s}


class LongestIteration(unittest.TestCase):
    def test_between_records_of_one_run_only(self):
        # Two Ipopt runs: the time from the first run's last record to the second run's
        # iteration 0 is setup, not an iteration.
        solver = {"termination": "converged", "wall_s": 9.0,
                  "records": [record(0, 0.5), record(1, 0.9), record(2, 1.0), record(0, 4.0),
                              record(1, 4.7)]}
        self.assertAlmostEqual(longest_iteration_s(solver), 0.7)

    def test_a_time_limited_solve_counts_its_unrecorded_last_iteration(self):
        solver = {"termination": "time_limit", "wall_s": 62.0,
                  "records": [record(0, 0.5), record(1, 1.0)]}
        self.assertAlmostEqual(longest_iteration_s(solver), 61.0)

    def test_no_records(self):
        self.assertIsNone(longest_iteration_s({"termination": "converged", "records": []}))


class OnlySomeSections(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        tmp = Path(self.tmp.name)
        self.runner = Runner(tmp / "buoyplan", tmp / "work", tmp / "scenarios", 1)
        self.results = SolvedResults(self.runner, tmp / "out")

    def tearDown(self):
        self.tmp.cleanup()

    def test_every_section_and_run_without_only(self):
        bench = Bench(self.results.out, False, self.results)
        self.assertIn("goals", bench.sections)
        self.assertTrue(any(k.startswith("mb_") for k in self.runner.jobs))

    def test_only_the_runs_the_goals_read_are_kept(self):
        bench = Bench(self.results.out, False, self.results, ["goals"])
        kept = set(self.runner.jobs)
        self.assertEqual(list(bench.sections), ["goals"])
        self.assertEqual(kept, set(bench.sections["goals"].reads))
        self.assertIn("qve_calm_600M_sca", kept)  # another section's run, reused
        self.assertIn("goal_legs_1200m_nlp", kept)  # one of its own
        self.assertFalse(any(k.startswith("mb_") for k in kept), kept)


if __name__ == "__main__":
    unittest.main()
