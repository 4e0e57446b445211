// The tile kernels compiled for a fallback instruction set (see CMakeLists.txt): the same cases
// as in test_nn, plus a check that the build really took the fallback path.
#include <cstring>

#include "bf16_gemm_cases.h"
#include "tile_gemm_cases.h"

TEST_CASE("the kernels were built for the expected instruction set") {
  CHECK(std::strcmp(nn::tile_gemm_isa(), PACO_EXPECT_ISA) == 0);
}
