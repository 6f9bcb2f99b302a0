"""rotbench-tools devices: one spelling per device from what `rotbench devices --json` reports, as
every script names it in --device and in paths; hand-derived cases of each driver kind."""
from __future__ import annotations

import unittest

from rotbench_tools import devices


class Spelling(unittest.TestCase):
    def test_mesa_is_its_upstream_version_which_device_matches(self):
        self.assertEqual(devices.spelling("Mesa 26.2.6-1 (LLVM 22.1.8)", "llvmpipe"), "Mesa 26.2.6")
        self.assertEqual(
            devices.spelling("Mesa 25.0.7-2~bpo12+1 (LLVM 15.0.6)", "llvmpipe"), "Mesa 25.0.7"
        )
        self.assertEqual(devices.spelling("Mesa 22.3.6 (LLVM 15.0.6)", "llvmpipe"), "Mesa 22.3.6")

    def test_another_driver_is_its_first_word_and_version(self):
        self.assertEqual(devices.spelling("", "SwiftShader driver"), "SwiftShader")
        self.assertEqual(devices.spelling("580.95.05", "NVIDIA"), "NVIDIA 580.95.05")

    def test_paths_spell_it_with_dashes_only(self):
        self.assertEqual(devices.path_spelling("Mesa 26.2.6"), "Mesa-26.2.6")
        self.assertEqual(devices.path_spelling("NVIDIA 580.95.05"), "NVIDIA-580.95.05")
        self.assertEqual(devices.path_spelling("a/b c"), "a-b-c")
        self.assertEqual(devices.path_spelling(".."), "unknown")


if __name__ == "__main__":
    unittest.main()
