#include "motron/render/gl_context.h"

#include <GL/osmesa.h>

#include "motron/error.h"

namespace motron::render {

OsMesaContext::OsMesaContext(int width, int height)
    : width_(width), height_(height), buffer_(size_t(width) * height * 4) {
  if (width <= 0 || height <= 0) throw Error("OSMesa: context size must be positive");
  // Compatibility profile: MuJoCo 2.2.2 renders with the fixed-function pipeline.
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         8,
                         OSMESA_PROFILE,
                         OSMESA_COMPAT_PROFILE,
                         0};
  ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!ctx_) ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!ctx_) throw Error("OSMesa: cannot create an off-screen OpenGL context");
  make_current();
}

OsMesaContext::~OsMesaContext() {
  if (ctx_) OSMesaDestroyContext(static_cast<OSMesaContext>(ctx_));
}

void OsMesaContext::make_current() {
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(ctx_), buffer_.data(), GL_UNSIGNED_BYTE, width_,
                         height_)) {
    throw Error("OSMesa: cannot make the off-screen context current");
  }
}

std::string OsMesaContext::renderer_string() {
  const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(r ? r : "?") + " / OpenGL " + (v ? v : "?");
}

}  // namespace motron::render

// LeakSanitizer: Mesa (libOSMesa, its gallium/llvmpipe driver, glapi) and LLVM's JIT keep some
// allocations until exit. Every program that renders links this file, so sanitizer builds of the
// tests and of motron-sim suppress those libraries (and only those: a leak in motron's own code
// is still reported). Unused without the sanitizer.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libOSMesa\nleak:libgallium\nleak:libLLVM\nleak:libglapi\n";
}
