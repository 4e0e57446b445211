// The MT10 backend: our MT10 VecEnv and the PaCo-SAC agent (joined once env and sac land).
#include "app/backend.h"
#include "util/error.h"

namespace app {

std::unique_ptr<Backend> make_mt10_backend() {
  util::fail("the mt10 backend is not built yet (env and sac modules not merged); use --backend toy");
}

}  // namespace app
