"""The Python tools write their outputs where the user points them (rotbench_json.write_atomic,
the rules of src/report/output.hpp): a FIFO gets the bytes and stays a FIFO, `-` and /dev/stdout
send the data alone to stdout (what the tool prints goes to stderr), a file keeps its mode, a
symlink to a file stays a link, and a folder is refused in one line. Through a real tool,
rotbench-tools merge-runs, and rotbench-tools compare for a Markdown page (--markdown)."""
from __future__ import annotations

import json
import os
import stat
import tempfile
import threading
import unittest

import fixtures as fx


class Outputs(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)
        self.run_path = fx.write(self.path("one.json"), fx.build(fx.suite(kernels=("mat3",)))[0])

    def path(self, name):
        return os.path.join(self.tmp.name, name)

    def merge(self, out):
        return fx.run_tool("merge-runs", self.run_path, self.run_path, "--out", out)

    def assert_merged(self, text):
        names = {e["run_name"] for e in json.loads(text)["benchmarks"]}
        self.assertIn("gpu/mat3/soa/1048576", {n.rsplit("/", 1)[0] for n in names})

    def test_a_fifo_gets_the_bytes_and_stays_a_fifo(self):
        fifo = self.path("fifo")
        os.mkfifo(fifo)
        got = {}

        def read():
            with open(fifo, "rb") as f:
                got["data"] = f.read()

        reader = threading.Thread(target=read, daemon=True)
        reader.start()
        result = self.merge(fifo)
        reader.join(60)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assert_merged(got["data"])
        self.assertTrue(stat.S_ISFIFO(os.stat(fifo).st_mode))

    def test_stdout_gets_the_data_alone(self):
        for out in ("-", "/dev/stdout"):
            result = self.merge(out)
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assert_merged(result.stdout)
        self.assertTrue(os.path.islink("/dev/stdout"))

    def test_a_file_keeps_its_mode_and_a_link_stays_a_link(self):
        out = self.path("merged.json")
        open(out, "w").close()
        os.chmod(out, 0o640)
        result = self.merge(out)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(stat.S_IMODE(os.stat(out).st_mode), 0o640)
        os.symlink("merged.json", self.path("link.json"))
        result = self.merge(self.path("link.json"))
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertTrue(os.path.islink(self.path("link.json")))
        with open(out) as f:
            self.assert_merged(f.read())

    def test_a_markdown_page_to_stdout(self):
        result = fx.run_tool("compare", self.run_path, self.run_path, "--markdown", "-")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertTrue(result.stdout.startswith("### "), result.stdout[:80])
        self.assertIn("gpu/mat3/soa", result.stderr)  # what it prints, out of the page

    def test_a_folder_is_refused_in_one_line(self):
        result = self.merge(self.tmp.name)
        fx.assert_bad_input(self, result, self.tmp.name)
        self.assertIn("is a folder, not a file", result.stderr)


if __name__ == "__main__":
    unittest.main()
