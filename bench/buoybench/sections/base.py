"""What every section shares: adding runs, finding plans and figures, listing what it shows."""

from ..running import Job


class Section:
    title = ""

    def __init__(self, bench):
        self.bench = bench
        self.reads = {}  # key -> Job: the runs this section's report reads (for --only)

    def add_job(self, key, scenario, est_s=1.0, repeats=1, timeout_s=None):
        return self.reuse(self.bench.results.add(Job(key, scenario, est_s, repeats, timeout_s)))

    def reuse(self, job):
        """Declares a run of another section as read by this one; returns it (None stays)."""
        if job is not None:
            self.reads[job.key] = job
        return job

    def heading(self):
        return ["## " + self.title, ""]

    def section(self, key):
        """Another section, whose runs this one reads."""
        return self.bench.sections[key]

    def data_path(self, name):
        return self.bench.out / name

    @staticmethod
    def link(name):
        """The page's link to a file of its results directory."""
        return "results/" + name

    def plan(self, job, kept_as):
        """The plan of a run the page measures; kept as plans/KEPT_AS.json for a re-render."""
        return self.bench.results.plan_of(job, kept_as)

    def draw(self, job, figure):
        """Draws the run's plan as the figure FIGURE (an SVG file); True if it exists."""
        return self.bench.results.draw(job, self.data_path(figure))

    def show_on_page(self, *jobs):
        """Counts these runs as shown on the page (the page's evaluator and gap summaries)."""
        for job in jobs:
            if job is not None and job.summary:
                self.bench.on_page.append(job.summary)
