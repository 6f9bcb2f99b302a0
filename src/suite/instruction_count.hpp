// Exact cost counts of a case's work on a CPU Vulkan driver: instructions and estimated cycles
// counted by callgrind, not timed.
//
// `rotbench run --count-instructions ...` starts the same command under
// `valgrind --tool=callgrind --instr-atstart=no` (bench/cli/counting.hpp). In that process every
// case counts one run of its work (count_instructions): callgrind's statistics are zeroed before
// it and dumped after (callgrind.h), and the dump is read back. What is counted is everything
// that executes in between on every thread: the host's submission and fence wait, the driver,
// and the JIT code on each lavapipe worker thread. Shader compiles, input generation and the
// host's oracle run with the instrumentation off (set_instrumentation) and are not counted.
//
// valgrind emulates the CPU it reports through cpuid: valgrind 3.19 has no AVX-512, so under it
// llvmpipe compiles AVX2 code, and the CPU references take their AVX2 clones. The counts are
// exact for that code, and the context names the instruction set (instruction_set()).
#pragma once

#include <array>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace rotbench {

// The directory the callgrind process dumps into: set for it by the process that starts it.
inline constexpr const char* kCallgrindDirVariable = "ROTBENCH_CALLGRIND_DIR";

// A fixed cache model, so that the estimate depends on the code and not on the cache sizes
// valgrind would read from this machine's cpuid: 32 KiB 8-way L1s and an 8 MiB 16-way last
// level, 64-byte lines. The last level is well below every working set at 2^20 points (16-32
// MiB: each line streams in once) and far above those at 2^10. At 32 MiB it held the padded
// copy's 32 MiB exactly, and its hits then depended on where the buffers landed: estimated
// cycles 96.77-97.51 per point over six processes, where 8 MiB gives 110.31-110.32.
inline constexpr std::array kCallgrindCacheModel{"--I1=32768,8,64", "--D1=32768,8,64",
                                                 "--LL=8388608,16,64"};

struct InstructionCount {
  double instructions = 0;  // callgrind's Ir
  // iai-callgrind's estimate from callgrind's cache simulation: L1 hits + 5 LL hits + 35 RAM
  // accesses, over every instruction fetch and data access.
  double estimated_cycles = 0;
};

// True inside the callgrind process that `rotbench run --count-instructions` started.
bool counting_instructions();

// Switches callgrind's instrumentation on or off for the whole process (it starts off). Every
// switch discards valgrind's translations, so a count run switches once per set of cases.
void set_instrumentation(bool on);

// Counts what `work` executes (see above), with the instrumentation on. Only inside
// counting_instructions().
InstructionCount count_instructions(std::string_view label, const std::function<void()>& work);

// How the counts were made, for the JSON context: the tool, its version and cache model, the
// cycle estimate's formula.
std::string instruction_counter();

// The vector instruction set this process sees through cpuid, which is what llvmpipe compiles
// for and which CPU-reference clone runs: "avx512f", "avx2" or "sse4.2".
std::string instruction_set();

}  // namespace rotbench
