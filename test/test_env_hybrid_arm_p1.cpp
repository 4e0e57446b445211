// The hybrid-arm check (test/hybrid_arm_util.h) on the MT50 tasks of the spec's part 1 (the
// tasks 1-10 of the forty beyond MT10, in MT50 order), with the goals of MT50(seed=0). Skipped
// without ../shared/metaworld_v2_assets.
#include <doctest/doctest.h>

#include "hybrid_arm_util.h"

TEST_CASE(
    "MT50 part 1: our scenes with the genuine arm keep the hand within 5 mm of the genuine "
    "scenes'") {
  hybrid_arm::check_mt50_part(1);
}
