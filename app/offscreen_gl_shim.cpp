// The GL binding shim of the headless program (see offscreen.h). Debian's
// VTK resolves GL entry points through GLEW, which asks GLX; with no X
// display that fails. This executable therefore exports
//  - glXGetProcAddressARB / glXGetProcAddress, forwarding to OSMesa, so GLEW
//    fills its function table with OSMesa's functions;
//  - glewInit, which calls GLEW's own and accepts its "no GLX display" result:
//    the GL table is complete by then, only GLX extensions are missing.
// Linked with --export-dynamic-symbol (app/CMakeLists.txt) so the shared
// libraries bind to these. tests/scenes/offscreen_shim_test.cpp fails if the
// binding breaks.
#include <dlfcn.h>

#include <GL/osmesa.h>

extern "C" {

using GlFunction = void (*)();

GlFunction glXGetProcAddressARB(const unsigned char* name) {
  return reinterpret_cast<GlFunction>(OSMesaGetProcAddress(reinterpret_cast<const char*>(name)));
}

GlFunction glXGetProcAddress(const unsigned char* name) { return glXGetProcAddressARB(name); }

unsigned int glewInit() {
  constexpr unsigned int glew_ok = 0, glew_error_no_glx_display = 4;  // GL/glew.h
  using GlewInit = unsigned int (*)();
  static const auto real = reinterpret_cast<GlewInit>(dlsym(RTLD_NEXT, "glewInit"));
  if (!real) return 1;
  const unsigned int result = real();
  return result == glew_error_no_glx_display ? glew_ok : result;
}

}  // extern "C"
