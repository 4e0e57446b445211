// The tolerance-"gripping" caging reward C'(p; r, gamma, xi) of soccer, sweep-into and sweep
// (MT50 spec P4.0.2), which ignores the action.
#pragma once
#include "env/sawyer.h"

namespace env {

// C' with Lp, Rp the current pad body origins; V2's "initial" pads are live aliases of the
// current pads (MT50 spec P4.0.3), so the pad margins use the current pads too (on purpose)
double soft_caging(const Sim& sim, const double obj_pos[3], const double obj_init[3],
                   double obj_radius, double grip_bound, double xz_thresh);

}  // namespace env
