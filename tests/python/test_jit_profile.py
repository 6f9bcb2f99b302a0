"""rotbench-tools jit-profile on a hand-written objdump listing: it picks the function the
samples fall in, counts its instructions and its lane loops, and places the samples inside or
outside them."""
from __future__ import annotations

import os
import tempfile
import unittest

import fixtures as fx

from rotbench_tools import jit_profile

# Two functions: a driver loop, then the kernel with one 3-instruction lane loop (0x110-0x118,
# closed by the backward jae) among 6 instructions.
LISTING = """\

page.bin:     file format binary

Disassembly of section .data:

0000000000000100 <.data>:
     100:	55                   	push   %rbp
     101:	ff d0                	call   *%rax
     103:	c3                   	ret
     104:	31 c9                	xor    %ecx,%ecx
     106:	c5 f9 6e c1          	vmovd  %ecx,%xmm0
     110:	8b 04 8e             	mov    (%rsi,%rcx,4),%eax
     113:	ff c1                	inc    %ecx
     118:	73 f6                	jae    0x110
     11a:	c3                   	ret
"""


class JitProfile(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)
        self.dis = os.path.join(self.tmp.name, "k.dis")
        with open(self.dis, "w", encoding="utf-8") as handle:
            handle.write(LISTING)

    def samples(self, ips):
        path = os.path.join(self.tmp.name, "k.ips")
        with open(path, "w", encoding="utf-8") as handle:
            handle.write("".join(f"    {ip:x}\n" for ip in ips))
        return path

    def test_the_kernel_its_loops_and_where_the_samples_fall(self):
        # 6 samples in the loop (one on the instruction after its jump), 2 outside it, 1 in the
        # driver function.
        ips = [0x113] * 3 + [0x118, 0x11A, 0x110] + [0x104, 0x106] + [0x101]
        p = jit_profile.profile(self.dis, self.samples(ips))
        self.assertEqual(p["instructions"], 6)
        self.assertEqual(p["loops"], 1)
        self.assertEqual(p["run"], 6 + 7 * 3)  # the loop's 3 instructions run once per lane
        self.assertAlmostEqual(p["share"], 8 / 9)
        self.assertAlmostEqual(p["in_loops"], 6 / 8)
        self.assertEqual(p["top"][0], (3, "mov (%rsi,%rcx,4),%eax"))  # the sample names 0x113

    def test_the_kernel_counted_by_class(self):
        # A gather, a spill and its reload, and an FMA, in a kernel of its own.
        with open(self.dis, "w", encoding="utf-8") as handle:
            handle.write(
                LISTING.split("0000000000000100")[0]
                + "0000000000000200 <.data>:\n"
                + "     200:	c4 e2 7d 92 04 8e    	vgatherdps %ymm1,(%rsi,%ymm2,4),%ymm0\n"
                + "     206:	c5 fc 11 44 24 20    	vmovups %ymm0,0x20(%rsp)\n"
                + "     20c:	c4 e2 75 a8 c2       	vfmadd213ps %ymm2,%ymm1,%ymm0\n"
                + "     211:	c5 fc 10 44 24 20    	vmovups 0x20(%rsp),%ymm0\n"
                + "     217:	c3                   	ret\n"
            )
        p = jit_profile.profile(self.dis, self.samples([0x206, 0x20C]))
        self.assertEqual(p["instructions"], 5)
        c = p["classes"]
        self.assertEqual((c["gather"], c["scatter"], c["FMA"], c["stack"]), (1, 0, 1, 2))

    def test_samples_outside_the_code_are_bad_input(self):
        doc, _ = fx.build([fx.Spec("gpu", "copy")])
        run = fx.write(os.path.join(self.tmp.name, "run.json"), doc)
        result = fx.run_tool(
            "jit-profile",
            "--build",
            "x",
            self.dis,
            self.samples([0x9999]),
            run,
            "--out",
            os.path.join(self.tmp.name, "out.md"),
        )
        fx.assert_bad_input(self, result, os.path.join(self.tmp.name, "k.ips"))


if __name__ == "__main__":
    unittest.main()
