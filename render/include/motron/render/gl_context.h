// A headless OpenGL context through OSMesa (Mesa's software rasteriser, llvmpipe).
//
// MuJoCo's GL loader asks for eglGetProcAddress first, then glXGetProcAddress, and only then
// OSMesaGetProcAddress, all through the process's global symbol table. motron_render therefore
// links libOSMesa ONLY: if libEGL or libGLX is ever loaded into the process, MuJoCo picks up
// their (unbound) function pointers and every GL call fails. `ldd motron-sim` must show neither.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace motron::render {

class OsMesaContext {
 public:
  // Creates an RGBA context with a 24-bit depth and 8-bit stencil buffer and a window-buffer of
  // the given size (MuJoCo renders into its own off-screen framebuffer, so this one only needs
  // to exist). Throws motron::Error if OSMesa cannot create the context.
  OsMesaContext(int width, int height);
  ~OsMesaContext();
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  // Binds this context to the calling thread; throws motron::Error on failure.
  void make_current();

  // GL_RENDERER and GL_VERSION of the current context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  static std::string renderer_string();

 private:
  void* ctx_ = nullptr;  // OSMesaContext, kept opaque so the GL headers stay out of ours
  int width_, height_;
  std::vector<unsigned char> buffer_;
};

}  // namespace motron::render
