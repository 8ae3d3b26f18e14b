// Process settings for the render test binaries; include from exactly one source file each.
#pragma once

#include <cstdlib>

namespace motron::test {

// One llvmpipe rendering thread (read by Mesa when the first context is made), so that the test
// suite does not oversubscribe the machine. An explicit setting in the environment wins.
inline const bool kSingleThreadedLlvmpipe = (setenv("LP_NUM_THREADS", "1", 0), true);

}  // namespace motron::test

// LeakSanitizer suppressions for Mesa and LLVM live in render/src/gl_context.cc.
