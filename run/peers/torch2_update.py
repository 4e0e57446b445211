"""PyTorch 2 peer of `paco_mt10 bench update`: one SAC gradient update on the paper's MT10 shapes.

Written for this project (PyTorch 2.x from the peers' venv, run/peers/setup.sh). It does the same
work as the Debian PyTorch 1.13 peer that `bench update` also runs:
  * batch 1280 = 10 tasks x 128 rows grouped by task, observation 39, action 4;
  * actor and twin critics, 3 hidden layers of 400 (4 linear layers each), twin target critics;
  * PaCo (--algo paco): every linear layer holds K = 5 weight/bias sets, every network its own
    task-by-set matrix w (T x K); the layer composes W_t = sum_k w_tk W_k (and b_t) per task and runs
    one batched GEMM over the tasks (compose first); the raw 39-d observation is the input;
  * MT-SAC (--algo mtsac): one shared weight set, a 10-d one-hot task id appended to the observation;
  * tanh-Gaussian actor, log-std squashed into [-20, 2]; per-task log-alpha; Adam (lr 3e-4) for the
    actor, the critics and alpha; PaCo's loss mask-out (a task whose loss exceeds a threshold is left
    out of the mean); Polyak averaging of the target critics (tau 0.005).
One timed update = critic step + actor step (critics frozen: gradient to the action only) + alpha
step + target update. The batch is fixed random data (replay sampling is not timed).

--mode eager runs the update as written; --mode compile wraps the two loss computations (forward and,
through AOTAutograd, backward) in torch.compile (inductor, C++ on the CPU) and the target update in
a second compiled function; the Adam steps use the fused foreach kernels in both modes.
--threads-options 1,2 times each torch thread count in turn and reports the best (what `bench update`
calls the peer's best thread setting on that many cores).

Output: lines starting with '#', then one line per thread count tried and a final
`RESULT mode=... threads=BEST median_updates/s=X ...` line (the one `bench update` parses).
"""
import argparse
import math
import os
import sys
import time

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--algo", choices=["paco", "mtsac"], default="paco")
ap.add_argument("--mode", choices=["eager", "compile"], default="eager")
ap.add_argument("--threads-options", default="1", help="comma-separated torch thread counts to try")
ap.add_argument("--tasks", type=int, default=10)
ap.add_argument("--rows", type=int, default=128, help="batch rows per task")
ap.add_argument("--obs", type=int, default=39)
ap.add_argument("--act", type=int, default=4)
ap.add_argument("--hidden", type=int, default=400)
ap.add_argument("--layers", type=int, default=3, help="hidden layers")
ap.add_argument("--K", type=int, default=5, help="PaCo parameter sets per layer")
ap.add_argument("--iters", type=int, default=5, help="updates per timed repeat")
ap.add_argument("--repeats", type=int, default=5, help="timed repeats (median reported)")
ap.add_argument("--warmup", type=int, default=3, help="untimed updates (compile happens here)")
ap.add_argument("--seed", type=int, default=0)
args = ap.parse_args()

# thread counts: parsed before torch is imported (its OpenMP pool reads OMP_NUM_THREADS once)
try:
    thread_options = [int(s) for s in args.threads_options.split(",") if s]
except ValueError:
    sys.exit(f"torch2_update.py: --threads-options '{args.threads_options}' is not a list of integers")
if not thread_options or min(thread_options) < 1:
    sys.exit("torch2_update.py: --threads-options needs thread counts >= 1")
os.environ["OMP_NUM_THREADS"] = str(max(thread_options))
os.environ["MKL_NUM_THREADS"] = str(max(thread_options))

import torch  # noqa: E402
import torch.nn.functional as F  # noqa: E402

torch.manual_seed(args.seed)
try:
    torch.set_num_interop_threads(1)
except RuntimeError:
    pass

T, R, OBS, ACT, H = args.tasks, args.rows, args.obs, args.act, args.hidden
PACO = args.algo == "paco"
K = args.K if PACO else 1
ACTOR_IN = OBS if PACO else OBS + T
CRITIC_IN = ACTOR_IN + ACT
LOG_STD_LO, LOG_STD_HI = -20.0, 2.0
GAMMA, TAU, LR = 0.99, 0.005, 3e-4
MASKOUT_LOSS = 3e3  # a task whose loss is above this is left out of the mean
TARGET_ENTROPY = -float(ACT)


# ---- parameters: a network is a list of tensors, PaCo [Wset_0, bset_0, ..., w] / MT-SAC [W_0, b_0, ...]
def new_network(widths):
    params = []
    for fan_in, fan_out in zip(widths[:-1], widths[1:]):
        lim = 1.0 / math.sqrt(fan_in)
        shape_w = (K, fan_in, fan_out) if PACO else (fan_in, fan_out)
        shape_b = (K, fan_out) if PACO else (fan_out,)
        params.append(torch.empty(shape_w).uniform_(-lim, lim))
        params.append(torch.empty(shape_b).uniform_(-lim, lim))
    if PACO:
        # the network's compositional vectors, near uniform over the K sets
        params.append(torch.full((T, K), 1.0 / K) + 0.01 * torch.randn(T, K))
    return [p.requires_grad_() for p in params]


# ---- forward of one network on a task-grouped batch x (T, R, in) -> (T, R, out)
def network_forward(params, x):
    n_layers = (len(params) - 1) // 2 if PACO else len(params) // 2
    for i in range(n_layers):
        weight, bias = params[2 * i], params[2 * i + 1]
        if PACO:
            w = params[-1]                                           # (T, K)
            fan_in, fan_out = weight.shape[1], weight.shape[2]
            w_task = (w @ weight.reshape(K, -1)).view(T, fan_in, fan_out)  # (T, in, out)
            b_task = w @ bias                                        # (T, out)
            x = torch.baddbmm(b_task.unsqueeze(1), x, w_task)        # (T, R, out)
        else:
            x = torch.addmm(bias, x.reshape(T * R, -1), weight).view(T, R, -1)
        if i < n_layers - 1:
            x = F.relu(x)
    return x


# ---- tanh-Gaussian policy: action (T, R, ACT) and its log-probability (T, R, 1)
def policy(actor, obs):
    out = network_forward(actor, obs)
    mean, log_std = out[..., :ACT], out[..., ACT:]
    log_std = LOG_STD_LO + 0.5 * (LOG_STD_HI - LOG_STD_LO) * (torch.tanh(log_std) + 1.0)
    noise = torch.randn_like(mean)
    pre = mean + noise * log_std.exp()
    action = torch.tanh(pre)
    gauss = -0.5 * noise.square() - log_std - 0.5 * math.log(2.0 * math.pi)
    # log(1 - tanh(u)^2) written stably as 2 (log 2 - u - softplus(-2u))
    squash = 2.0 * (math.log(2.0) - pre - F.softplus(-2.0 * pre))
    return action, (gauss - squash).sum(-1, keepdim=True)


# ---- mean over the tasks kept by the mask-out of per-task losses (T,)
def maskout_mean(per_task):
    keep = (per_task.detach() < MASKOUT_LOSS).to(per_task.dtype)
    return (per_task * keep).sum() / keep.sum().clamp(min=1.0)


def critic_loss_fn(actor, q1, q2, q1_t, q2_t, log_alpha, obs, act, rew, next_obs, not_done):
    with torch.no_grad():
        next_act, next_logp = policy(actor, next_obs)
        x_next = torch.cat([next_obs, next_act], -1)
        q_next = torch.min(network_forward(q1_t, x_next), network_forward(q2_t, x_next))
        target = rew + not_done * GAMMA * (q_next - log_alpha.exp() * next_logp)
    x = torch.cat([obs, act], -1)
    err1 = (network_forward(q1, x) - target).square().mean(dim=(1, 2))
    err2 = (network_forward(q2, x) - target).square().mean(dim=(1, 2))
    return maskout_mean(err1 + err2)


def actor_loss_fn(actor, q1, q2, log_alpha, obs):
    action, logp = policy(actor, obs)
    x = torch.cat([obs, action], -1)
    # the critics' weights enter as constants: the gradient flows to the action only
    q = torch.min(network_forward([p.detach() for p in q1], x),
                  network_forward([p.detach() for p in q2], x))
    alpha = log_alpha.detach().exp()
    return maskout_mean((alpha * logp - q).mean(dim=(1, 2))), logp.detach()


def polyak(target, source):
    torch._foreach_mul_(target, 1.0 - TAU)
    torch._foreach_add_(target, source, alpha=TAU)


# ---- the learner's state
actor = new_network([ACTOR_IN] + [H] * args.layers + [2 * ACT])
q1 = new_network([CRITIC_IN] + [H] * args.layers + [1])
q2 = new_network([CRITIC_IN] + [H] * args.layers + [1])
q1_t = [p.detach().clone() for p in q1]
q2_t = [p.detach().clone() for p in q2]
log_alpha = torch.full((T, 1, 1), math.log(0.1), requires_grad=True)  # one temperature per task
opt_actor = torch.optim.Adam(actor, lr=LR, foreach=True)
opt_critic = torch.optim.Adam(q1 + q2, lr=LR, foreach=True)
opt_alpha = torch.optim.Adam([log_alpha], lr=LR, foreach=True)

# the fixed batch (T, R, dim): rows of task t in block t
obs, next_obs = torch.randn(T, R, OBS), torch.randn(T, R, OBS)
act = torch.rand(T, R, ACT) * 2.0 - 1.0
rew, not_done = torch.rand(T, R, 1), torch.ones(T, R, 1)
if not PACO:
    onehot = torch.eye(T).unsqueeze(1).expand(T, R, T)
    obs, next_obs = torch.cat([obs, onehot], -1), torch.cat([next_obs, onehot], -1)

if args.mode == "compile":
    critic_loss = torch.compile(critic_loss_fn)
    actor_loss = torch.compile(actor_loss_fn)
    target_update = torch.compile(polyak)
else:
    critic_loss, actor_loss, target_update = critic_loss_fn, actor_loss_fn, polyak


# ---- one update: critic step, actor step, alpha step, target update
def update():
    loss_q = critic_loss(actor, q1, q2, q1_t, q2_t, log_alpha, obs, act, rew, next_obs, not_done)
    opt_critic.zero_grad(set_to_none=True)
    loss_q.backward()
    opt_critic.step()
    loss_pi, logp = actor_loss(actor, q1, q2, log_alpha, obs)
    opt_actor.zero_grad(set_to_none=True)
    loss_pi.backward()
    opt_actor.step()
    loss_alpha = -(log_alpha * (logp + TARGET_ENTROPY)).mean()
    opt_alpha.zero_grad(set_to_none=True)
    loss_alpha.backward()
    opt_alpha.step()
    with torch.no_grad():
        target_update(q1_t + q2_t, [p.detach() for p in q1 + q2])


# ---- timing: per thread count, warm-up then the median of the repeats
print(f"# torch {torch.__version__} mode={args.mode} algo={args.algo} K={K} batch={T}x{R} "
      f"hidden={args.layers}x{H} | {torch.__config__.parallel_info().splitlines()[-1].strip()}")
best = None
for threads in thread_options:
    torch.set_num_threads(threads)
    t_warm = time.perf_counter()
    for _ in range(args.warmup):
        update()
    warm_s = time.perf_counter() - t_warm
    rates = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        for _ in range(args.iters):
            update()
        rates.append(args.iters / (time.perf_counter() - t0))
    rates.sort()
    median = rates[len(rates) // 2]
    print(f"# threads={threads} median_updates/s={median:.3f} min={rates[0]:.3f} "
          f"max={rates[-1]:.3f} warmup_s={warm_s:.1f}")
    sys.stdout.flush()
    if best is None or median > best[1]:
        best = (threads, median)
print(f"RESULT mode={args.mode} algo={args.algo} threads={best[0]} median_updates/s={best[1]:.3f} "
      f"torch={torch.__version__}")
