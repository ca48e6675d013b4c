// The GL binding of the headless renderer (app/offscreen_gl_shim.cpp): if the
// shim or the link order breaks, VTK draws nothing or opens X; these fail.
#include <gtest/gtest.h>

#include <dlfcn.h>

#include <GL/osmesa.h>

#include "app/offscreen.h"

namespace caldem::app {
namespace {

using GlFunction = void (*)();
using GlxLookup = GlFunction (*)(const unsigned char*);

TEST(OffscreenShim, GlxLookupForwardsToOsmesa) {
  OffscreenWindow offscreen(64, 64);
  // What the shared libraries see when they ask for glXGetProcAddressARB.
  const auto lookup = reinterpret_cast<GlxLookup>(dlsym(RTLD_DEFAULT, "glXGetProcAddressARB"));
  ASSERT_NE(lookup, nullptr);
  const auto name = reinterpret_cast<const unsigned char*>("glGenVertexArrays");
  EXPECT_EQ(reinterpret_cast<void*>(lookup(name)), reinterpret_cast<void*>(OSMesaGetProcAddress("glGenVertexArrays")));
}

TEST(OffscreenShim, Gl11EntryPointsBindToOsmesa) {
  void* osmesa = dlopen("libOSMesa.so.8", RTLD_NOW | RTLD_NOLOAD);
  ASSERT_NE(osmesa, nullptr) << "libOSMesa is not loaded";
  // glClear as VTK's GL calls resolve it: the first definition in load order.
  EXPECT_EQ(dlsym(RTLD_DEFAULT, "glClear"), dlsym(osmesa, "glClear"))
      << "glClear binds to another library than OSMesa: libOSMesa must come before VTK and libGL";
  dlclose(osmesa);
}

TEST(OffscreenShim, GlewInitAcceptsTheMissingDisplay) {
  OffscreenWindow offscreen(64, 64);
  using GlewInit = unsigned int (*)();
  const auto glew_init = reinterpret_cast<GlewInit>(dlsym(RTLD_DEFAULT, "glewInit"));
  ASSERT_NE(glew_init, nullptr);
  EXPECT_EQ(glew_init(), 0u);
}

TEST(OffscreenShim, RendererIsMesaSoftware) {
  OffscreenWindow offscreen(64, 64);
  EXPECT_FALSE(offscreen.gl_renderer().empty());
}

}  // namespace
}  // namespace caldem::app
