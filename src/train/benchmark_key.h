// The `benchmark` key on the trainer's side: reading it (one-line errors that name the key), the
// record a checkpoint keeps of it (its text and task list), and the refusal of a checkpoint of
// another benchmark.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "config/config.h"
#include "env/benchmark.h"
#include "run/checkpoint.h"

namespace app {

// the benchmark a config names: a text env::Benchmark::parse refuses, or tasks whose code is not
// linked into this build, are one-line util::Error messages naming the key
env::Benchmark benchmark_of(const TrainConfig& c);
env::Benchmark benchmark_of_text(const std::string& text);

// "mt50 (50 tasks)"
std::string benchmark_label(const env::Benchmark& b);

// the checkpoint section "benchmark": the canonical text, then the task names in order
void write_benchmark_record(CheckpointWriter& w, const env::Benchmark& b);
// the benchmark a checkpoint was trained on: its "benchmark" section, else its config's
// "benchmark" key, else mt10 (checkpoints from before the key); a record whose task list is not
// what its text names in this build is a one-line util::Error
env::Benchmark checkpoint_benchmark(const CheckpointReader& r, const nlohmann::json& config);

// refuse (one line) to use a checkpoint trained on `trained` for a run that asks for `asked` (a
// benchmark text; "" asks for nothing: the checkpoint's own is used)
void require_same_benchmark(const std::string& ckpt, const env::Benchmark& trained,
                            const std::string& asked);

}  // namespace app
