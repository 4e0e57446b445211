// Transfer on a frozen Phi: the transfer run's setup, its learner's start from the source's
// parameter sets, and the merged checkpoint of the old tasks and the new one.
#include "train/transfer.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "env/benchmark.h"
#include "nn/mlp.h"
#include "paco/agent.h"
#include "run/checkpoint.h"
#include "train/benchmark_key.h"
#include "train/from_checkpoint.h"
#include "util/crc32c.h"
#include "util/error.h"
#include "util/fs.h"

namespace app {

namespace {

// a checkpoint's run config on another benchmark: made for `benchmark` (so the preset and the
// profile resolve for its number of tasks), then every key of the checkpoint's config but the
// benchmark, which sets the learner and run sizes as the source had them
std::unique_ptr<Setup> setup_on_benchmark(const CheckpointReader& r, const std::string& benchmark) {
  nlohmann::json cj = checkpoint_config(r);
  auto s = make_setup(cj.value("backend", std::string("mt10")), "paco", "paper", benchmark);
  cj.erase("build");
  cj.erase("benchmark");
  s->table.apply_json(cj, r.path() + " [config]");
  return s;
}

// the nets of an agent in a fixed order: actor, critic 0, critic 1, target 0, target 1
std::vector<nn::Mlp*> nets_of(paco::Agent& a) {
  return {&a.actor(), &a.critic(0), &a.critic(1), &a.target(0), &a.target(1)};
}

// copy sets [0, sets) of every compositional layer of src into dst (whose K may be larger), and
// every other layer whole; the layers' shapes must agree
void copy_sets(const nn::Mlp& src, nn::Mlp& dst, int sets, const char* what) {
  if (src.num_layers() != dst.num_layers())
    util::fail("transfer: the source's %s has %d layers, the new one %d", what, src.num_layers(),
               dst.num_layers());
  for (int l = 0; l < src.num_layers(); ++l) {
    const nn::CompLinearShape &a = src.layer_shape(l), &b = dst.layer_shape(l);
    if (a.in != b.in || a.out != b.out || a.kind != b.kind)
      util::fail("transfer: layer %d of the %s differs (%d x %d vs %d x %d)", l, what, a.in, a.out,
                 b.in, b.out);
    const int n = a.kind == nn::LayerKind::compositional ? sets : a.K;
    if (n > a.K || n > b.K) util::fail("transfer: layer %d of the %s has too few sets", l, what);
    std::memcpy(dst.layer_phi(l), src.layer_phi(l), sizeof(float) * (size_t)n * a.in * a.out);
    std::memcpy(dst.layer_phib(l), src.layer_phib(l), sizeof(float) * (size_t)n * a.out);
  }
}

paco::Agent& agent_of(Learner& l, const std::string& what) {
  paco::Agent* a = l.mutable_paco_agent();
  if (!a) util::fail("transfer: %s is not a PaCo-SAC learner", what.c_str());
  return *a;
}

}  // namespace

void add_transfer_fields(ConfigTable& t, Setup::Transfer* k) {
  // learning keys added after runs were checkpointed: out of the hash while empty
  t.add_string("transfer.from", &k->from,
               "transfer run: the source checkpoint whose parameter sets it starts from (frozen); "
               "empty for other runs");
  t.mark_hash_neutral("transfer.from", "");
  t.add_string("transfer.from_hash", &k->from_hash,
               "transfer run: crc32c and size of the source checkpoint when the run was made");
  t.mark_hash_neutral("transfer.from_hash", "");
}

std::string file_hash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) util::fail("%s: cannot read", path.c_str());
  // in 1 MiB pieces (checkpoints with a replay are hundreds of MB)
  std::vector<char> buf(1 << 20);
  uint32_t crc = 0;
  uint64_t size = 0;
  while (in.read(buf.data(), (std::streamsize)buf.size()) || in.gcount() > 0) {
    crc = util::crc32c(buf.data(), (size_t)in.gcount(), crc);
    size += (uint64_t)in.gcount();
  }
  return util::fmt("crc32c:%08x size:%llu", crc, (unsigned long long)size);
}

std::unique_ptr<Setup> make_transfer_setup(const std::string& from_ckpt, const std::string& task,
                                           int grow) {
  if (!util::file_exists(from_ckpt))
    util::fail("transfer: --from %s: no such file", from_ckpt.c_str());
  CheckpointReader r(from_ckpt);
  const env::Benchmark source_tasks = checkpoint_benchmark(r, checkpoint_config(r));
  const env::Benchmark target = benchmark_of_text(task);
  if (target.size() != 1 || target.goals() != env::Benchmark::Goals::mt50)
    util::fail("transfer: --task '%s' must name one task (e.g. drawer-close)", task.c_str());
  if (source_tasks.index(target.tasks()[0]) >= 0)
    util::fail("transfer: %s is already one of the source's tasks (%s)", target.tasks()[0].c_str(),
               source_tasks.text().c_str());
  // the source's config with one task: the learner and run sizes as the source had them
  std::unique_ptr<Setup> s = setup_on_benchmark(r, target.text());
  // what the new task can be learned on: a PaCo learner with one learned w, on inputs that do
  // not depend on the number of tasks
  auto key = [&](const char* k) { return s->table.value_text(k); };
  if (s->train.backend != "mt10")
    util::fail("transfer: %s is not an MT10-backend run", from_ckpt.c_str());
  const std::string layout = key("sac.layout");
  if (!(layout == "ac-shared" || layout == "output-only") || key("sac.append_task_id") == "true" ||
      key("sac.learn_w") != "true" || key("sac.separate_w") == "true" ||
      key("sac.polyak_w") == "true")
    util::fail(
        "transfer: %s was trained with layout %s, append_task_id=%s, learn_w=%s, "
        "separate_w=%s, polyak_w=%s: transfer needs one learned w on compositional layers "
        "(layout ac-shared or output-only), no one-hot task id, no separate or Polyak w",
        from_ckpt.c_str(), layout.c_str(), key("sac.append_task_id").c_str(),
        key("sac.learn_w").c_str(), key("sac.separate_w").c_str(), key("sac.polyak_w").c_str());
  const int K = std::stoi(key("sac.K")), Kn = grow > 0 ? grow : K;
  if (Kn < K) util::fail("transfer: --grow %d is below the source's K = %d", Kn, K);
  // the source's config with one task on K' sets, the first K frozen
  const std::string abs = std::filesystem::absolute(from_ckpt).lexically_normal().string();
  s->table.set_text("sac.K", std::to_string(Kn), "transfer --grow");
  s->table.set_text("sac.frozen_sets", std::to_string(K), "transfer");
  // grown: the new task trains on its new sets alone (the paper's "train the new task on a new
  // parameter set and merge"); --set sac.learn_w=true lets w_T draw the frozen sets in
  if (Kn > K) s->table.set_text("sac.learn_w", "false", "transfer --grow");
  s->table.set_text("transfer.from", abs, "transfer --from");
  s->table.set_text("transfer.from_hash", file_hash(from_ckpt), "transfer --from");
  s->table.set_text("note",
                    util::fmt("transfer of %s on the frozen parameter sets of %s (K = %d%s)",
                              target.tasks()[0].c_str(), abs.c_str(), K,
                              Kn > K ? util::fmt(", grown to %d", Kn).c_str() : ""),
                    "transfer");
  // a run of its own: no run folder, no testing flags of the source run
  s->table.set_text("run_dir", "", "transfer");
  s->table.set_text("stop_after", "0", "transfer");
  s->table.set_text("dump_params", "", "transfer");
  return s;
}

void init_transfer_learner(Learner& learner, const Setup& s) {
  const std::string& from = s.transfer.from;
  const std::string now = file_hash(from);
  if (now != s.transfer.from_hash)
    util::fail("transfer: %s changed since this run was made (%s, config.json says %s)",
               from.c_str(), now.c_str(), s.transfer.from_hash.c_str());
  RestoredLearner src = restore_learner(from);
  paco::Agent& a = agent_of(*src.learner, from);
  paco::Agent& b = agent_of(learner, "the transfer run's learner");
  const int K = a.w_cols();
  if (K <= 0 || b.config().frozen_sets != K || b.w_cols() < K)
    util::fail("transfer: %s has K = %d; this run freezes %d sets of %d", from.c_str(), K,
               b.config().frozen_sets, b.w_cols());
  const char* names[5] = {"actor", "critic 0", "critic 1", "target critic 0", "target critic 1"};
  const std::vector<nn::Mlp*> sa = nets_of(a), sb = nets_of(b);
  for (int i = 0; i < 5; ++i) copy_sets(*sa[i], *sb[i], K, names[i]);
  // grown: w_T starts on the new sets alone (weight 0 on the frozen ones, 1 / (K' - K) on each
  // new one), so the run starts from a fresh network's weights (and, with w_T fixed, the
  // default, stays a fresh network's training); one w serves the actor and the critics (a
  // source with separate or Polyak w is refused by make_transfer_setup)
  const int Kn = b.w_cols();
  if (Kn > K) {
    std::fill(b.w_actor(), b.w_actor() + K, 0.f);
    std::fill(b.w_actor() + K, b.w_actor() + Kn, 1.f / (float)(Kn - K));
  }
  b.invalidate();
}

bool write_merged_checkpoint(const std::string& transfer_ckpt, const std::string& out,
                             std::string* why) {
  RestoredLearner tr = restore_learner(transfer_ckpt);
  const Setup& ts = *tr.setup;
  if (ts.transfer.from.empty())
    util::fail("%s is not a checkpoint of a transfer run", transfer_ckpt.c_str());
  RestoredLearner src = restore_learner(ts.transfer.from);
  const env::Benchmark old = benchmark_of_text(src.setup->train.benchmark);
  if (old.goals() != env::Benchmark::Goals::mt50) {
    *why = util::fmt(
        "the source's benchmark %s draws its goals from %s; with a task added the "
        "list's goals (MT50's) would differ for the old tasks",
        old.text().c_str(), old.goals_text().c_str());
    return false;
  }
  // the source's config with the new task appended, on the transfer's K' sets (nothing frozen:
  // a checkpoint to evaluate, render or analyse; its Adam moments are zero)
  CheckpointReader sr(ts.transfer.from);
  const std::string task = ts.train.benchmark;
  const env::Benchmark all = benchmark_of_text(old.text() + "," + task);
  std::unique_ptr<Setup> merged = setup_on_benchmark(sr, all.text());
  merged->table.set_text("sac.K", ts.table.value_text("sac.K"), "merged");
  merged->table.set_text("note",
                         util::fmt("merged: the tasks of %s and %s (transfer run %s)",
                                   ts.transfer.from.c_str(), task.c_str(), transfer_ckpt.c_str()),
                         "merged");
  merged->table.set_text("run_dir", "", "merged");
  std::unique_ptr<Learner> ml = merged->backend->make_learner(merged->train);
  paco::Agent& m = agent_of(*ml, "the merged learner");
  paco::Agent& t = agent_of(*tr.learner, transfer_ckpt);
  paco::Agent& o = agent_of(*src.learner, ts.transfer.from);
  const int Kn = t.w_cols(), K = o.w_cols(), T = o.num_tasks();
  PACO_CHECK(m.num_tasks() == T + 1 && m.w_cols() == Kn, "merged learner shape");
  // every set of the transfer's nets (its first K are the source's, bit for bit)
  const std::vector<nn::Mlp*> nm = nets_of(m), nt = nets_of(t);
  for (int i = 0; i < 5; ++i) copy_sets(*nt[i], *nm[i], Kn, "merged net");
  // w: the old tasks' rows padded with zeros, then the new task's; alpha likewise
  std::fill(m.w_actor(), m.w_actor() + (size_t)(T + 1) * Kn, 0.f);
  for (int r = 0; r < T; ++r)
    std::copy(o.w_actor() + r * K, o.w_actor() + (r + 1) * K, m.w_actor() + r * Kn);
  std::copy(t.w_actor(), t.w_actor() + Kn, m.w_actor() + (size_t)T * Kn);
  std::copy(o.log_alpha(), o.log_alpha() + T, m.log_alpha());
  m.log_alpha()[T] = t.log_alpha()[0];
  m.invalidate();
  CheckpointWriter w;
  w.header.env_steps = tr.header.env_steps;
  w.header.updates = tr.header.updates;
  w.header.config_hash = merged->table.learning_hash();
  ml->save(w, false);
  write_benchmark_record(w, all);
  w.section("config").put_string(merged->resolved().dump());
  w.write(out);
  return true;
}

}  // namespace app
