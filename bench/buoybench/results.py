"""Where the sections' runs come from: solved now (`SolvedResults`), or read back from the
results directory of an earlier bench (`RecordedResults`, for re-rendering the page without
solving). Both keep, under plans/, every plan the page measures, so that a re-render has them."""

import json
import shutil

from .files import dump_json, load_json


class SolvedResults:
    """The runs of this bench, solved by `runner`; measured plans copied to OUT/plans/."""

    def __init__(self, runner, out):
        self.runner, self.out = runner, out
        self.kept = set()

    @property
    def jobs(self):
        return self.runner.jobs

    def add(self, job):
        return self.runner.add(job)

    def keep_only(self, keys):
        """Solves only the runs with these keys (bench/run.py --only)."""
        self.runner.jobs = {k: j for k, j in self.runner.jobs.items() if k in keys}

    def plan_of(self, job, kept_as):
        if kept_as not in self.kept:
            self._keep(job, kept_as)
        return job.plan

    def draw(self, job, svg):
        return self.runner.render(job, svg)

    def measured(self, name, measure):
        """What a section measures after the solves with processes of its own (`buoyplan
        check` on fresh draws, searches of solves): MEASURE(runner) now, kept as
        plans/NAME.json for a re-render."""
        data = measure(self.runner)
        plans = self.out / "plans"
        plans.mkdir(exist_ok=True)
        dump_json(plans / (name + ".json"), data)
        return data

    def _keep(self, job, name):
        """Copies the plan and its scenario to plans/NAME.json (`buoyplan check` takes both)."""
        plans = self.out / "plans"
        plans.mkdir(exist_ok=True)
        src = self.runner.plan_path(job)
        if not src.exists():
            return
        plan = load_json(src)
        plan.pop("_bench_rc", None)
        with open(plans / (name + ".json"), "w") as f:
            json.dump(plan, f, separators=(",", ":"))
            f.write("\n")
        shutil.copy(self.runner.scenario_path(job), plans / (name + ".scenario.json"))
        self.kept.add(name)


class RecordedResults:
    """The runs of an earlier bench, read from its results directory SOURCE: runs.json (every
    run's summary), bench.json (the machine and timings), plans/ (the plans the page measures)
    and the drawn plans (fig_*.svg). Nothing is solved or drawn."""

    def __init__(self, source, out):
        self.source, self.out = source, out
        self.records = {r["key"]: r for r in load_json(source / "runs.json")}
        self.info = load_json(source / "bench.json")
        self.jobs = {}

    def add(self, job):
        if job.key in self.jobs:
            return self.jobs[job.key]
        record = self.records.get(job.key)
        if record is None and self.info.get("only"):
            job.summary = {}  # a run of a section that --only left out
            self.jobs[job.key] = job
            return job
        if record is None:
            raise SystemExit("%s has no run %s: a re-render needs the configuration that made "
                             "the results" % (self.source / "runs.json", job.key))
        job.summary = {k: v for k, v in record.items() if k not in ("scenario", "process")}
        job.runs = [dict(process, repeat=i) for i, process in enumerate(record["process"])]
        self.jobs[job.key] = job
        return job

    def keep_only(self, keys):
        """The runs of a page made with --only: the others were not recorded."""
        self.jobs = {k: j for k, j in self.jobs.items() if k in keys}

    def plan_of(self, job, kept_as):
        path = self.source / "plans" / (kept_as + ".json")
        if job.plan is None and path.exists():
            job.plan = load_json(path)
        return job.plan

    def measured(self, name, measure):
        """A section's own measurements, as the earlier bench kept them (None if it did not)."""
        path = self.source / "plans" / (name + ".json")
        return load_json(path) if path.exists() else None

    def draw(self, job, svg):
        recorded = self.source / svg.name
        if recorded.resolve() != svg.resolve() and recorded.exists():
            shutil.copyfile(recorded, svg)
        return svg.exists()

    def copy_inputs(self):
        """Copies the scenarios and plans next to a page written to another directory."""
        if self.source.resolve() == self.out.resolve():
            return
        for name in ("scenarios", "plans"):
            if (self.source / name).is_dir():
                shutil.copytree(self.source / name, self.out / name, dirs_exist_ok=True)
