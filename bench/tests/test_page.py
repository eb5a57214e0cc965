"""The page's prose is wrapped at 100 columns; what Markdown would read differently is not."""

import unittest

from buoybench.page import PAGE_WIDTH, reflow


class Reflow(unittest.TestCase):
    def test_long_prose_wraps_and_keeps_its_words(self):
        line = " ".join("word%d" % i for i in range(60))
        wrapped = reflow(line).split("\n")
        self.assertGreater(len(wrapped), 1)
        self.assertTrue(all(len(x) <= PAGE_WIDTH for x in wrapped))
        self.assertEqual(" ".join(wrapped), line)

    def test_list_items_get_a_hanging_indent(self):
        wrapped = reflow("- " + "x " * 80).split("\n")
        self.assertTrue(wrapped[0].startswith("- "))
        self.assertTrue(all(x.startswith("  x") for x in wrapped[1:]))

    def test_tables_headings_and_code_stay(self):
        for text in ["| " + "a | " * 40, "## " + "h " * 60, "```\n" + "c " * 60 + "\n```",
                     "![" + "alt " * 30 + "](fig.svg)"]:
            self.assertEqual(reflow(text), text)


if __name__ == "__main__":
    unittest.main()
