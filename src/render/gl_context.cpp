// Headless GL contexts: EGL (Mesa's surfaceless platform, else an EGL device) or OSMesa.
#include "render/gl_context.h"

#include "util/error.h"

#if defined(PACO_RENDER_EGL)
#include <EGL/egl.h>
#include <EGL/eglext.h>
#elif defined(PACO_RENDER_OSMESA)
#include <GL/osmesa.h>
#endif

#include <vector>

namespace render {

namespace {
// GL_RENDERER, so no GL header or libGL is needed
constexpr unsigned kGlRenderer = 0x1F01;
typedef const unsigned char* (*GetStringFn)(unsigned);
}  // namespace

#if defined(PACO_RENDER_EGL)

bool available() { return true; }
const char* backend_name() { return "EGL (surfaceless)"; }
std::string missing_reason() { return ""; }

struct GlContext::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  EGLSurface surface = EGL_NO_SURFACE;
};

namespace {

// an initialised display: Mesa's surfaceless platform first (software rendering needs no device
// node), then every EGL device the driver lists (a GPU's render node, Mesa's software device)
EGLDisplay open_display(std::string* why) {
  auto get_display = (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
  if (!get_display) {
    *why = "EGL has no eglGetPlatformDisplayEXT (EGL_EXT_platform_base)";
    return EGL_NO_DISPLAY;
  }
  EGLint major = 0, minor = 0;
  EGLDisplay d = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) return d;
  *why = "no EGL surfaceless display (Mesa's libegl-mesa0)";
  auto query_devices = (PFNEGLQUERYDEVICESEXTPROC)eglGetProcAddress("eglQueryDevicesEXT");
  if (!query_devices) return EGL_NO_DISPLAY;
  EGLint n = 0;
  if (!query_devices(0, nullptr, &n) || n <= 0) return EGL_NO_DISPLAY;
  std::vector<EGLDeviceEXT> devices(n);
  query_devices(n, devices.data(), &n);
  for (EGLint i = 0; i < n; ++i) {
    d = get_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
    if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) return d;
  }
  *why += " and no usable EGL device";
  return EGL_NO_DISPLAY;
}

}  // namespace

std::unique_ptr<GlContext> GlContext::create() {
  std::unique_ptr<GlContext> g(new GlContext());
  g->impl_ = std::make_unique<Impl>();
  Impl& c = *g->impl_;
  std::string why;
  c.display = open_display(&why);
  if (c.display == EGL_NO_DISPLAY)
    util::fail("render: cannot open a headless GL display: %s", why.c_str());
  // RGBA8 + depth 24 + stencil 8; MuJoCo renders into its own framebuffer object
  // clang-format off
  const EGLint attribs[] = {EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8,
                            EGL_ALPHA_SIZE, 8, EGL_DEPTH_SIZE, 24, EGL_STENCIL_SIZE, 8,
                            EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
                            EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  // clang-format on
  EGLConfig config;
  EGLint count = 0;
  if (!eglChooseConfig(c.display, attribs, &config, 1, &count) || count < 1)
    util::fail("render: EGL has no RGBA8/depth24 OpenGL config (error 0x%x)", eglGetError());
  if (!eglBindAPI(EGL_OPENGL_API)) util::fail("render: EGL cannot bind the desktop OpenGL API");
  // a compatibility-profile context (MuJoCo 2.2 draws with OpenGL 1.5 calls)
  c.context = eglCreateContext(c.display, config, EGL_NO_CONTEXT, nullptr);
  if (c.context == EGL_NO_CONTEXT)
    util::fail("render: eglCreateContext failed (error 0x%x)", eglGetError());
  // no surface where EGL_KHR_surfaceless_context allows it, else a 1x1 pbuffer
  if (!eglMakeCurrent(c.display, EGL_NO_SURFACE, EGL_NO_SURFACE, c.context)) {
    const EGLint pb[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
    c.surface = eglCreatePbufferSurface(c.display, config, pb);
    if (c.surface == EGL_NO_SURFACE || !eglMakeCurrent(c.display, c.surface, c.surface, c.context))
      util::fail("render: eglMakeCurrent failed (error 0x%x)", eglGetError());
  }
  return g;
}

GlContext::~GlContext() {
  if (!impl_) return;
  Impl& c = *impl_;
  eglMakeCurrent(c.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (c.surface != EGL_NO_SURFACE) eglDestroySurface(c.display, c.surface);
  if (c.context != EGL_NO_CONTEXT) eglDestroyContext(c.display, c.context);
  eglTerminate(c.display);
}

std::string GlContext::renderer() const {
  auto get = (GetStringFn)eglGetProcAddress("glGetString");
  const unsigned char* s = get ? get(kGlRenderer) : nullptr;
  return s ? std::string((const char*)s) : std::string("?");
}

#elif defined(PACO_RENDER_OSMESA)

bool available() { return true; }
const char* backend_name() { return "OSMesa"; }
std::string missing_reason() { return ""; }

struct GlContext::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;  // (1, 1, 4) the default framebuffer (MuJoCo draws in an FBO)
};

std::unique_ptr<GlContext> GlContext::create() {
  std::unique_ptr<GlContext> g(new GlContext());
  g->impl_ = std::make_unique<Impl>();
  Impl& c = *g->impl_;
  c.context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!c.context) util::fail("render: OSMesaCreateContextExt failed");
  c.buffer.assign(4, 0);
  if (!OSMesaMakeCurrent(c.context, c.buffer.data(), 0x1401 /* GL_UNSIGNED_BYTE */, 1, 1))
    util::fail("render: OSMesaMakeCurrent failed");
  return g;
}

GlContext::~GlContext() {
  if (impl_ && impl_->context) OSMesaDestroyContext(impl_->context);
}

std::string GlContext::renderer() const {
  auto get = (GetStringFn)OSMesaGetProcAddress("glGetString");
  const unsigned char* s = get ? get(kGlRenderer) : nullptr;
  return s ? std::string((const char*)s) : std::string("?");
}

#else

bool available() { return false; }
const char* backend_name() { return "none"; }
std::string missing_reason() {
  return "this build has no headless OpenGL: install libegl-dev and libgl1-mesa-dri (or "
         "libosmesa6-dev), e.g. bash run/install_deps.sh, then rebuild";
}

struct GlContext::Impl {};

std::unique_ptr<GlContext> GlContext::create() {
  util::fail("render: %s", missing_reason().c_str());
}
GlContext::~GlContext() = default;
std::string GlContext::renderer() const { return "none"; }

#endif

}  // namespace render
