"""docs/results.md is what the bench's code writes from the raw results committed next to it
(docs/results/: runs.json, bench.json, plans/): re-rendered without solving, the page, the
CSVs, runs.json, bench.json and the charts come out byte for byte the same. Fails when the
report code changed and the page was not written again (`python3 bench/run.py --rerender`)."""

import contextlib
import io
import sys
import tempfile
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from buoybench.bench import rerender  # noqa: E402
from buoybench.scenarios import ROOT  # noqa: E402

RESULTS = ROOT / "docs" / "results"


class CommittedPageIsCurrent(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.out = Path(cls.tmp.name) / "results"
        with contextlib.redirect_stdout(io.StringIO()):
            rerender(RESULTS, cls.out)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def assertSameFile(self, written, committed):
        self.assertTrue(committed.exists(), "%s is written but not committed" % committed.name)
        self.assertEqual(written.read_bytes(), committed.read_bytes(),
                         "%s differs from the committed one: run `python3 bench/run.py "
                         "--rerender` and commit docs/results*" % committed.name)

    def test_page(self):
        self.assertSameFile(self.out.parent / "results.md", ROOT / "docs" / "results.md")

    def test_data_and_charts(self):
        written = sorted(p for p in self.out.iterdir() if p.is_file())
        self.assertIn(self.out / "runs.json", written)
        self.assertIn(self.out / "fig_qve.svg", written)
        for path in written:
            with self.subTest(path.name):
                self.assertSameFile(path, RESULTS / path.name)

    def test_every_committed_file_is_written(self):
        committed = {p.name for p in RESULTS.iterdir() if p.is_file()}
        written = {p.name for p in self.out.iterdir() if p.is_file()}
        self.assertEqual(committed - written, set())


if __name__ == "__main__":
    unittest.main()
