"""rotbench-tools codegen's reading of a GALLIVM_DEBUG=asm dump: which function it counts and how
it classifies instructions, on a hand-written dump in the disassembler's format."""
from __future__ import annotations

import unittest


from rotbench_tools import codegen

# Two compute functions (the copy ceiling, then the kernel), with a sampler function between
# them whose instructions must not be counted.
DUMP = """\
cs_co_variant:
     0:\tvpgatherqd\t(%r10,%zmm3), %ymm4 {%k2}
     9:\tvpscatterqd\t%ymm4, (%r11,%zmm3) {%k2}
sample:
     0:\tvmulps\t%ymm1, %ymm2, %ymm3
cs_co_variant:
     0:\tvpgatherqd\t(%r10,%zmm3), %ymm4 {%k2}
     9:\tvmulps\t%ymm5, %ymm7, %ymm8
    12:\tvfmadd231ps\t%ymm1, %ymm2, %ymm3
    17:\tvmovd\t(%rax,%rcx,4), %xmm4
    1c:\tvmovd\t%xmm4, 8(%rsp)
    22:\tvmovups\t(%rax), %ymm0
    26:\tvmovups\t%ymm1, %ymm0
    2a:\tvpscatterqd\t%ymm4, (%r11,%zmm3) {%k2}
    33:\tdivl\t%r15d
    36:\tjae\t-54
    38:\tjmp\t30
"""


class Functions(unittest.TestCase):
    def test_reads_every_compute_function_and_nothing_else(self):
        bodies = codegen.functions(DUMP)
        self.assertEqual(len(bodies), 2)
        self.assertEqual([m for m, _ in bodies[0]], ["vpgatherqd", "vpscatterqd"])
        self.assertEqual(len(bodies[1]), 11)

    def test_classes(self):
        classes = [codegen.classify(m, ops) for m, ops in codegen.functions(DUMP)[1]]
        self.assertEqual(
            classes,
            [
                "gather",
                "FP arithmetic",
                "FMA",
                "scalar load/store",
                "other",  # a stack spill is not data
                "vector load/store",
                "other",  # register move
                "scatter",
                "other",
                "other",
                "other",
            ],
        )

    def test_backward_jumps_are_the_loops(self):
        jumps = [codegen.is_backward_jump(m, ops) for m, ops in codegen.functions(DUMP)[1]]
        self.assertEqual(jumps, [False] * 9 + [True, False])


# A run's stderr with GALLIVM_DEBUG=asm: rotbench names each pipeline before llvmpipe prints
# its functions; the second case's kernel compiles twice (a pipeline made again), and a progress
# line falls between.
RUN_DUMP = """\
rotbench: pipeline gpu/copy/soa/64
cs_variant:
     0:\tmovl\t%eax, %ebx
cs_co_variant:
     0:\tvpgatherqd\t(%r10,%zmm3), %ymm4 {%k2}
     9:\tvpscatterqd\t%ymm4, (%r11,%zmm3) {%k2}
cs_co_variant.resume:
     0:\tretq
[1/2] gpu/copy/soa/64: 0.1 ms
rotbench: pipeline gpu/mat3/soa/64
cs_co_variant:
     0:\tvmulps\t%ymm5, %ymm7, %ymm8
     5:\tvaddps\t%ymm5, %ymm7, %ymm8
     a:\tvpscatterqd\t%ymm4, (%r11,%zmm3) {%k2}
cs_co_variant:
     0:\tvmulps\t%ymm5, %ymm7, %ymm8
"""


class FunctionsByCase(unittest.TestCase):
    def test_each_case_gets_the_first_compute_function_after_its_line(self):
        bodies = codegen.functions_by_case(RUN_DUMP)
        self.assertEqual(sorted(bodies), ["gpu/copy/soa/64", "gpu/mat3/soa/64"])
        self.assertEqual([m for m, _ in bodies["gpu/copy/soa/64"]], ["vpgatherqd", "vpscatterqd"])
        counts = codegen.count(bodies["gpu/mat3/soa/64"])
        self.assertEqual((counts["total"], counts["FP arithmetic"], counts["scatter"]), (3, 2, 1))


# Mesa 26: a compute shader without barriers is one function, cs_variant, with no coroutine.
PLAIN_DUMP = """\
rotbench: pipeline gpu/copy/soa/64
cs_variant:
     0:\tvpgatherqd\t(%r10,%zmm3), %ymm4 {%k2}
     9:\tvpscatterqd\t%ymm4, (%r11,%zmm3) {%k2}
    12:\tjb\t-18
"""


class PlainFunction(unittest.TestCase):
    def test_a_case_without_a_coroutine_is_counted_from_its_cs_variant(self):
        bodies = codegen.functions_by_case(PLAIN_DUMP)
        counts = codegen.count(bodies["gpu/copy/soa/64"])
        self.assertEqual((counts["gather"], counts["scatter"], counts["backward jumps"]), (1, 1, 1))

    def test_the_coroutine_is_preferred_where_both_are_compiled(self):
        bodies = codegen.functions_by_case(RUN_DUMP)
        self.assertEqual([m for m, _ in bodies["gpu/copy/soa/64"]], ["vpgatherqd", "vpscatterqd"])


class Float16(unittest.TestCase):
    def test_16_bit_lane_accesses_are_scalar_memory_and_conversions_their_own_class(self):
        self.assertEqual(
            codegen.classify("vpinsrw", "$3, (%rax,%rcx,2), %xmm4, %xmm4"), "scalar load/store"
        )
        self.assertEqual(codegen.classify("vpextrw", "$1, %xmm4, 6(%r11)"), "scalar load/store")
        self.assertEqual(codegen.classify("vpextrw", "$1, %xmm4, %eax"), "other")
        self.assertEqual(codegen.classify("vcvtph2ps", "%xmm4, %ymm4"), "float16 conversion")

    def test_the_builds_asked_for_are_those_the_table_has(self):
        built = [
            ("device-address", "float32"),
            ("descriptors", "float32"),
            ("subgroup-uniform", "float32"),
            ("device-address", "float16"),
        ]
        self.assertEqual(
            codegen.builds(built, "device-address,descriptors", "float32,float16"),
            [
                ("device-address", "float32"),
                ("descriptors", "float32"),
                ("device-address", "float16"),
            ],
        )
        with self.assertRaises(codegen.rj.BadInput):
            codegen.builds(built, "device-address", "float8")


if __name__ == "__main__":
    unittest.main()
