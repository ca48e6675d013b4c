// The scenes tests render with no X display, as on a server.
#include <cstdlib>

#include <gtest/gtest.h>

int main(int argc, char** argv) {
  unsetenv("DISPLAY");
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
