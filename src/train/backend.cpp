// Backend selection by name.
#include "train/backend.h"

#include "util/error.h"

namespace app {

std::unique_ptr<Backend> make_toy_backend();
std::unique_ptr<Backend> make_mt10_backend();

std::unique_ptr<Backend> make_backend(const std::string& name) {
  if (name == "mt10") return make_mt10_backend();
  if (name == "toy") return make_toy_backend();
  util::fail("--backend '%s': expected mt10 or toy", name.c_str());
}

}  // namespace app
