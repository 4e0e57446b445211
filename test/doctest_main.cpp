// doctest entry point shared by every test binary: installs the MuJoCo handlers first.
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include "util/mujoco_handlers.h"

int main(int argc, char** argv) {
  util::install_mujoco_handlers();
  doctest::Context ctx(argc, argv);
  return ctx.run();
}
