// What every program of the sanitized build (the debug preset: AddressSanitizer with
// LeakSanitizer, and UndefinedBehaviorSanitizer) links, and no other build: the one place that
// says which leaks LeakSanitizer does not report, and why. src/CMakeLists.txt links it.
//
// Why the drivers' modules stay loaded. The Vulkan loader dlclose()s an ICD at vkDestroyInstance
// and a layer with its instance. Memory a driver keeps for the life of its module (lavapipe's
// pthread_once initialisation: 128 bytes) is reachable from that module's globals only: once the
// module is unmapped it counts as leaked, and its allocation frames can no longer be named
// ("<unknown module>"), so no suppression could tell the driver's memory from rotbench's. Here
// dlclose() keeps every module mapped to the exit: the drivers' memory stays reachable, and any
// leak still left names the module that allocated it. A program maps each driver once either
// way; rotbench never unloads a module of its own.
//
// What is suppressed, by module name only: allocations made from inside the Khronos validation
// layer, which keeps state it never frees (about 11 kB in a run of one case). A suppression
// hides a leak when any frame of the allocation's
// stack lies in the named module, so rotbench's own code is hidden only if the layer called it
// (the debug messenger's callback, which allocates nothing that outlives its call).
// tests/cli/test_sanitizers.py proves both ways: a leak in rotbench's own code, made on request
// by ROTBENCH_TEST_LEAK_BYTES in a run with the layer on, is reported; and no suppression names
// a symbol or a module of rotbench's programs.
#include <cstdlib>
#include <string>

// NOLINTBEGIN(bugprone-reserved-identifier,readability-identifier-naming): names the runtime calls

// What makes the linker take this file from the static library into every program
// (src/CMakeLists.txt: --undefined): nothing calls it.
extern "C" const int rotbench_sanitizer_runtime = 1;

// Interposes libc's dlclose() for the whole process (this program's definition comes first in
// the lookup order, and src/CMakeLists.txt exports it): the module stays mapped.
extern "C" int dlclose(void* /*handle*/) { return 0; }

// LeakSanitizer's built-in suppressions (the format of a suppressions file: `leak:PATTERN`, one
// a line, PATTERN matched against each frame's function, file and module).
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libVkLayer_khronos_validation.so\n";
}

// NOLINTEND(bugprone-reserved-identifier,readability-identifier-naming)

namespace {

// Test hook of the sanitized build only: ROTBENCH_TEST_LEAK_BYTES=N leaks N bytes from rotbench's
// own code, for the test that the suppressions above leave rotbench's leaks reported.
void* leak_on_request() {
  const char* bytes = std::getenv("ROTBENCH_TEST_LEAK_BYTES");
  if (bytes == nullptr) return nullptr;
  // NOLINTNEXTLINE(cppcoreguidelines-owning-memory): the leak is the point
  return new char[std::stoul(bytes)];
}

// Kept only in a local of a static initializer, then dropped: unreachable at the exit.
[[maybe_unused]] const bool kLeaked = [] {
  void* volatile leaked = leak_on_request();
  return leaked != nullptr;
}();

}  // namespace
