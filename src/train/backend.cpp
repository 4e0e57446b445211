// Backend selection by name.
#include "train/backend.h"

#include "util/error.h"

namespace app {

std::unique_ptr<Backend> make_toy_backend(const TrainConfig& train);
std::unique_ptr<Backend> make_mt10_backend(const TrainConfig& train);

std::unique_ptr<Backend> make_backend(const std::string& name, const TrainConfig& train) {
  if (name == "mt10") return make_mt10_backend(train);
  if (name == "toy") return make_toy_backend(train);
  util::fail("--backend '%s': expected mt10 or toy", name.c_str());
}

}  // namespace app
