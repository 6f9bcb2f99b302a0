"""rotbench-tools merge-runs: a baseline merged from several processes keeps every repetition, keeps
each kernel paired with its copy ceiling, and refuses runs that do not belong together."""
from __future__ import annotations

import os
import tempfile
import unittest

import numpy as np

import fixtures as fx

from rotbench_tools import rotbench_json as rj

SPECS = fx.suite(kernels=("mat3", "complex"), families=("gpu",), layouts=("soa",))


class MergeRuns(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)

    def path(self, name):
        return os.path.join(self.tmp.name, name)

    def test_repetitions_of_every_process_are_kept_and_paired(self):
        (doc_a, a), (doc_b, b) = fx.build(SPECS, reps=4, seed=1), fx.build(
            SPECS, reps=4, seed=2, scale=0.7
        )
        paths = [fx.write(self.path("a.json"), doc_a), fx.write(self.path("b.json"), doc_b)]
        result = fx.run_tool("merge-runs", *paths, "--out", self.path("merged.json"))
        self.assertEqual(result.returncode, 0, result.stderr)
        merged = rj.load_run(self.path("merged.json"))
        spec = fx.Spec("gpu", "mat3", "soa", 1 << 20)
        ceiling = fx.Spec("gpu", "copy", "soa", 1 << 20)
        bench = merged.benchmarks[spec.run_name]
        self.assertEqual(len(bench.reps), 8)
        expected = np.concatenate(
            [a[spec.run_name] / a[ceiling.run_name], b[spec.run_name] / b[ceiling.run_name]]
        )
        got = rj.fraction_of_ceiling(bench, merged.benchmarks[ceiling.run_name])
        np.testing.assert_allclose(got, expected, rtol=1e-12)

    def test_each_repetition_names_its_process(self):
        docs = [fx.build(SPECS, reps=3, seed=k)[0] for k in range(3)]
        paths = [fx.write(self.path(f"{k}.json"), doc) for k, doc in enumerate(docs)]
        result = fx.run_tool("merge-runs", *paths[:2], "--out", self.path("ab.json"))
        self.assertEqual(result.returncode, 0, result.stderr)
        # A merged file merged again keeps its processes apart.
        result = fx.run_tool(
            "merge-runs", self.path("ab.json"), paths[2], "--out", self.path("abc.json")
        )
        self.assertEqual(result.returncode, 0, result.stderr)
        bench = rj.load_run(self.path("abc.json")).benchmarks[fx.Spec("gpu", "mat3").run_name]
        self.assertEqual(bench.samples("process_index").tolist(), [0, 0, 0, 1, 1, 1, 2, 2, 2])
        expected = [np.median(fx.build(SPECS, reps=3, seed=k)[1][bench.run_name]) for k in range(3)]
        np.testing.assert_allclose(
            bench.process_medians("points_per_second") * 24, expected, rtol=1e-12
        )

    def test_runs_of_other_benchmarks_are_refused(self):
        doc_a, _ = fx.build(SPECS, seed=1)
        doc_b, _ = fx.build(
            fx.suite(kernels=("mat3",), families=("gpu",), layouts=("soa",)), seed=2
        )
        paths = [fx.write(self.path("a.json"), doc_a), fx.write(self.path("b.json"), doc_b)]
        result = fx.run_tool("merge-runs", *paths, "--out", self.path("merged.json"))
        fx.assert_bad_input(self, result, paths[1])
        self.assertFalse(os.path.exists(self.path("merged.json")))


if __name__ == "__main__":
    unittest.main()
