// A headless OpenGL context for MuJoCo's renderer (no display, no GPU needed): EGL on Mesa's
// surfaceless platform (llvmpipe) or OSMesa, whichever the build found (PACO_HAVE_RENDER and
// PACO_RENDER_EGL / PACO_RENDER_OSMESA, see CMakeLists.txt). MuJoCo 2.2 loads its GL functions
// through eglGetProcAddress / OSMesaGetProcAddress found in the process, so the program links
// exactly one of the two libraries.
#pragma once
#include <memory>
#include <string>

namespace render {

// whether this build can render at all
bool available();
// "EGL (surfaceless)", "OSMesa" or "none"
const char* backend_name();
// one line: what a build without rendering is missing ("" when it has it)
std::string missing_reason();

class GlContext {
 public:
  // create the context and make it current on this thread; one-line util::Error when it
  // cannot be made (built without rendering, no EGL display, ...)
  static std::unique_ptr<GlContext> create();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;
  // the GL renderer string (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)")
  std::string renderer() const;

 private:
  GlContext() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace render
