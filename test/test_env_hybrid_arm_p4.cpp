// The hybrid-arm check (test/hybrid_arm_util.h) on the MT50 tasks of the spec's part 4 (the
// tasks 31-40 of the forty beyond MT10, in MT50 order), with the goals of MT50(seed=0). Skipped
// without ../shared/metaworld_v2_assets.
#include <doctest/doctest.h>

#include "hybrid_arm_util.h"

TEST_CASE(
    "MT50 part 4: our scenes with the genuine arm keep the hand within 5 mm of the genuine "
    "scenes'") {
  hybrid_arm::check_mt50_part(4);
}
