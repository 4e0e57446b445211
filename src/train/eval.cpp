// Evaluation episodes with deterministic actions.
#include "train/eval.h"

#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "run/progress.h"
#include "util/clock.h"

namespace app {

EvalResult eval_aggregate(int T, int copies, const uint8_t* any_success, const double* ret) {
  EvalResult r;
  r.episodes_per_task = copies;
  r.success.assign(T, 0.0);
  r.ret.assign(T, 0.0);
  // per-task means, summed task by task, copy by copy (deterministic); success rates as counts
  // over episodes, so 50 of 50 is exactly 1 and the mean is successes / all episodes
  long successes = 0;
  for (int task = 0; task < T; ++task) {
    long count = 0;
    for (int k = 0; k < copies; ++k) {
      count += any_success[(size_t)task * copies + k] != 0;
      r.ret[task] += ret[(size_t)task * copies + k] / copies;
    }
    r.success[task] = (double)count / copies;
    successes += count;
  }
  r.success_mean = (double)successes / ((double)T * copies);
  for (int k = 0; k < T; ++k) r.return_mean += r.ret[k] / T;
  return r;
}

EvalResult evaluate(Backend& backend, Learner& learner, const TrainConfig& c, uint64_t index,
                    int wave_episodes) {
  double t0 = util::now_seconds();
  const int copies = c.eval_episodes, T = learner.num_tasks();
  std::vector<uint8_t> any_success((size_t)T * copies, 0);  // (T, copies)
  std::vector<double> ret((size_t)T * copies, 0.0);         // (T, copies)
  // the episodes in waves of at most wave_episodes per task, so memory does not grow with the
  // episode count (an instance of the genuine scenes holds ≈ 14 MB); each episode's stream is
  // that of its copy in the whole, so any wave size gives the same episodes
  const int wave = std::max(1, wave_episodes);
  std::vector<float> actions;
  for (int first = 0; first < copies; first += wave) {
    const int count = std::min(wave, copies - first);
    auto envs = backend.make_envs(c, "eval", index, Backend::Copies{first, count, copies});
    const int n = envs->size();
    actions.assign((size_t)n * envs->act_dim(), 0.f);  // (n, A)
    // one episode per instance: exactly episode_length steps (the env truncates and resets after)
    for (int t = 0; t < c.episode_length; ++t) {
      learner.act(envs->obs(), envs->task(), n, true, actions.data());
      envs->step(actions.data());
      for (int i = 0; i < n; ++i) {
        const size_t e = (size_t)envs->task()[i] * copies + first + i % count;
        ret[e] += envs->reward()[i];
        any_success[e] |= envs->success()[i];
      }
    }
    // the wave's simulation memory back to the system before the next wave allocates its own
    envs.reset();
    malloc_trim(0);
  }
  EvalResult r = eval_aggregate(T, copies, any_success.data(), ret.data());
  r.seconds = util::now_seconds() - t0;
  return r;
}

nlohmann::json task_vectors_json(const Learner& l, const std::vector<std::string>& names) {
  int K = 0;
  const std::vector<float> w = l.task_vectors(&K);
  const int T = (int)names.size();
  if (K <= 0 || (int)w.size() != T * K) return nullptr;
  nlohmann::json j;
  j["K"] = K;
  j["tasks"] = names;  // the tasks' order (JSON objects below are keyed by name)
  for (int t = 0; t < T; ++t) j["w"][names[t]] = std::vector<float>(&w[t * K], &w[t * K] + K);
  // cosine similarity between the tasks' vectors (0 when either vector is zero)
  for (int a = 0; a < T; ++a)
    for (int b = 0; b < T; ++b) {
      double ab = 0, aa = 0, bb = 0;
      for (int k = 0; k < K; ++k) {
        ab += (double)w[a * K + k] * w[b * K + k];
        aa += (double)w[a * K + k] * w[a * K + k];
        bb += (double)w[b * K + k] * w[b * K + k];
      }
      j["cosine"][names[a]][names[b]] = aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : 0.0;
    }
  return j;
}

nlohmann::json eval_json(const EvalResult& r, const std::vector<std::string>& names,
                         int64_t env_steps, int64_t updates) {
  nlohmann::json j;
  j["env_steps"] = env_steps;
  j["updates"] = updates;
  j["episodes_per_task"] = r.episodes_per_task;
  j["success_mean"] = r.success_mean;
  j["return_mean"] = r.return_mean;
  j["seconds"] = r.seconds;
  for (size_t k = 0; k < names.size(); ++k)
    j["tasks"][names[k]] = {{"success", r.success[k]}, {"return", r.ret[k]}};
  return j;
}

}  // namespace app
