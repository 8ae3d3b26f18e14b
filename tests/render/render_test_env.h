// Process settings for the render test binaries; include from exactly one source file each.
#pragma once

#include <cstdlib>

namespace motron::test {

// One llvmpipe rendering thread (read by Mesa when the first context is made), so that the test
// suite does not oversubscribe the machine. An explicit setting in the environment wins.
inline const bool kSingleThreadedLlvmpipe = (setenv("LP_NUM_THREADS", "1", 0), true);

}  // namespace motron::test

// LeakSanitizer: Mesa (libOSMesa, its gallium/llvmpipe driver, glapi) and LLVM's JIT keep some
// allocations until exit. Only those libraries are suppressed, so a leak in motron's code still
// fails a sanitizer run. Unused without the sanitizer.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libOSMesa\nleak:libgallium\nleak:libLLVM\nleak:libglapi\n";
}
