"""Every relative link of every tracked Markdown page leads to a file or folder of the checkout,
so that moving a report or a doc cannot leave a reader at a dead link (code spans and fenced
blocks are text, not links)."""
from __future__ import annotations

import os
import re
import subprocess
import unittest

import fixtures as fx

LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
FENCE = re.compile(r"^```.*?^```", re.MULTILINE | re.DOTALL)
CODE = re.compile(r"`[^`\n]*`")


def relative_links(text: str) -> list:
    text = CODE.sub("", FENCE.sub("", text))
    return [t for t in LINK.findall(text) if not re.match(r"^[a-z][a-z0-9+.-]*:|^#", t)]


class DocLinks(unittest.TestCase):
    def test_reads_links_not_code(self):
        text = "[a](docs/a.md#x) `[b](b.md)` [c](https://x.org)\n```\n[d](d.md)\n```\n[e](#top)"
        self.assertEqual(relative_links(text), ["docs/a.md#x"])

    def test_every_relative_link_resolves(self):
        pages = subprocess.run(
            ["git", "-C", fx.REPO, "ls-files", "*.md"], capture_output=True, text=True, check=True
        ).stdout.split()
        self.assertGreater(len(pages), 20)
        dead = []
        for page in pages:
            with open(os.path.join(fx.REPO, page), encoding="utf-8") as handle:
                links = relative_links(handle.read())
            for link in links:
                target = os.path.join(fx.REPO, os.path.dirname(page), link.split("#")[0])
                if not os.path.exists(target):
                    dead.append(f"{page}: {link}")
        self.assertEqual(dead, [])


if __name__ == "__main__":
    unittest.main()
