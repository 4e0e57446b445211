#!/usr/bin/python3
"""PyTorch reference of one PaCo-SAC update, written as fixtures for test/test_paco.cpp.

Builds the same small networks as paco::Agent (row-major parameters in the nn layout: per layer
phi (K, in, out) then phib (K, out)), random initial parameters, a task-grouped batch and the
policy noise, runs ONE update exactly as src/paco/agent.cpp documents it (critic step -> actor
step -> alpha step -> Polyak targets, loss maskout), in float64, and writes inputs and expected
outputs to test/fixtures/<name>.bin. The C++ test needs no torch.

Run: /usr/bin/python3 run/make_update_fixture.py   (writes every fixture; deterministic)

File format: repeated records [u32 name length][name bytes][u64 count][count float32].
"""
import math
import os
import struct
import sys

import torch

torch.set_default_dtype(torch.float64)
HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "test", "fixtures")

LOG_STD_MIN, LOG_STD_MAX = -10.0, 2.0


def adam(p, g, m, v, t, lr, b1=0.9, b2=0.999, eps=1e-8):
    """standard (PyTorch) Adam step, in place; returns nothing"""
    m.mul_(b1).add_((1 - b1) * g)
    v.mul_(b2).add_((1 - b2) * g * g)
    mh = m / (1 - b1 ** t)
    vh = v / (1 - b2 ** t)
    p.sub_(lr * mh / (vh.sqrt() + eps))


class Net:
    """an MLP of layers of kind 'comp' (K sets mixed by w), 'shared' (1 set) or 'task' (T sets)"""

    def __init__(self, dims, kinds, K, T, gen):
        self.dims, self.kinds, self.K, self.T = dims, kinds, K, T
        self.phi, self.phib = [], []
        for a, b, kind in zip(dims[:-1], dims[1:], kinds):
            k = {"comp": K, "shared": 1, "task": T}[kind]
            self.phi.append((torch.rand(k, a, b, generator=gen) * 2 - 1) / math.sqrt(a))
            self.phib.append((torch.rand(k, b, generator=gen) * 2 - 1) * 0.1)

    def params(self):
        return self.phi + self.phib

    def flat(self):
        """the nn layout: layer by layer, phi then phib"""
        return torch.cat([t.reshape(-1) for l in range(len(self.phi)) for t in (self.phi[l], self.phib[l])])

    def flat_grad(self):
        return torch.cat([t.grad.reshape(-1) for l in range(len(self.phi)) for t in (self.phi[l], self.phib[l])])

    def copy(self):
        n = Net.__new__(Net)
        n.dims, n.kinds, n.K, n.T = self.dims, self.kinds, self.K, self.T
        n.phi = [p.detach().clone() for p in self.phi]
        n.phib = [p.detach().clone() for p in self.phib]
        return n

    def forward(self, x, w, rows):
        """x (N, in) grouped by task, rows per task; w (T, K)"""
        for l, kind in enumerate(self.kinds):
            outs = []
            for t in range(self.T):
                xt = x[t * rows:(t + 1) * rows]
                if kind == "comp":
                    W = torch.einsum("k,kio->io", w[t], self.phi[l])
                    b = torch.einsum("k,ko->o", w[t], self.phib[l])
                elif kind == "shared":
                    W, b = self.phi[l][0], self.phib[l][0]
                else:
                    W, b = self.phi[l][t], self.phib[l][t]
                outs.append(xt @ W + b)
            x = torch.cat(outs)
            if l < len(self.kinds) - 1:
                x = torch.relu(x)
        return x


def sample(head, eps, A):
    mu, raw = head[:, :A], head[:, A:]
    log_std = raw.clamp(LOG_STD_MIN, LOG_STD_MAX)
    u = mu + log_std.exp() * eps
    a = torch.tanh(u)
    corr = 2 * (math.log(2) - u - torch.nn.functional.softplus(-2 * u))
    logp = (-0.5 * eps * eps - log_std - 0.5 * math.log(2 * math.pi) - corr).sum(-1)
    return a, logp


def make(name, T=3, Bt=4, obs=5, A=2, H=8, layers=2, K=2, layout="ac-shared", onehot=False,
         maskout=True, threshold=3e3, huge_task=2, seed=0, updated_critics=False):
    gen = torch.Generator().manual_seed(seed)
    N = T * Bt
    lr_a, lr_c, lr_w, lr_al = 1e-3, 2e-3, 3e-3, 5e-3
    gamma, tau, target_entropy = 0.99, 0.05, -2.0
    L = layers + 1
    kinds = {"ac-shared": ["comp"] * L, "shared": ["shared"] * L,
             "multi-head": ["shared"] * layers + ["task"]}[layout]
    din_a = obs + (T if onehot else 0)
    actor = Net([din_a] + [H] * layers + [2 * A], kinds, K, T, gen)
    critics = [Net([din_a + A] + [H] * layers + [1], kinds, K, T, gen) for _ in range(2)]
    targets = []
    for c in critics:  # targets differ from the critics (a test that the Polyak step reads them)
        tc = c.copy()
        for p in tc.params():
            p.add_(0.05 * (torch.rand(p.shape, generator=gen) * 2 - 1))
        targets.append(tc)
    uses_w = "comp" in kinds
    w = torch.randn(T, K, generator=gen) if uses_w else torch.ones(T, 1)
    log_alpha = torch.tensor([-0.5, 0.2, -1.0][:T] + [0.0] * max(0, T - 3))

    # the batch (task-grouped), task `huge_task` gets huge rewards (its loss explodes)
    o = torch.randn(N, obs, generator=gen)
    a_b = torch.rand(N, A, generator=gen) * 1.8 - 0.9
    r = torch.rand(N, generator=gen)
    if huge_task is not None:
        r[huge_task * Bt:(huge_task + 1) * Bt] = 1e3
    o2 = torch.randn(N, obs, generator=gen)
    term = (torch.rand(N, generator=gen) < 0.25).double()
    eps_next = torch.randn(N, A, generator=gen)
    eps_cur = torch.randn(N, A, generator=gen)
    task_of_row = torch.arange(N) // Bt
    onehot_rows = torch.nn.functional.one_hot(task_of_row, T).double()

    def ain(x):
        return torch.cat([x, onehot_rows], 1) if onehot else x

    rec = {}

    def put(k, t):
        rec[k] = t.detach().reshape(-1).clone()

    put("shape", torch.tensor([T, Bt, obs, A, H, layers, K, int(onehot), int(maskout),
                               int(updated_critics)], dtype=torch.float64))
    put("layout", torch.tensor([{"ac-shared": 0, "shared": 1, "multi-head": 2}[layout]], dtype=torch.float64))
    put("hyper", torch.tensor([lr_a, lr_c, lr_w, lr_al, gamma, tau, target_entropy, threshold]))
    put("actor0", actor.flat())
    for i in range(2):
        put(f"critic{i}_0", critics[i].flat())
        put(f"target{i}_0", targets[i].flat())
    put("w0", w)
    put("log_alpha0", log_alpha)
    for k, t in [("obs", o), ("act", a_b), ("reward", r), ("next_obs", o2), ("terminal", term),
                 ("eps_next", eps_next), ("eps_cur", eps_cur)]:
        put(k, t)

    alpha = log_alpha.exp()
    alpha_row = alpha[task_of_row]
    # ---- critic step
    with torch.no_grad():
        head = actor.forward(ain(o2), w, Bt)
        a2, logp2 = sample(head, eps_next, A)
        x2 = torch.cat([ain(o2), a2], 1)
        tq = torch.min(targets[0].forward(x2, w, Bt), targets[1].forward(x2, w, Bt)).squeeze(1)
        y = r + gamma * (1 - term) * (tq - alpha_row * logp2)
    for c in critics:
        for p in c.params():
            p.requires_grad_(True)
    w.requires_grad_(uses_w)
    x = torch.cat([ain(o), a_b], 1)
    q = [c.forward(x, w, Bt).squeeze(1) for c in critics]
    crit_row = (q[0] - y) ** 2 + (q[1] - y) ** 2
    J = torch.stack([0.5 * crit_row[t * Bt:(t + 1) * Bt].mean() +
                     (alpha_row * logp2)[t * Bt:(t + 1) * Bt].mean() for t in range(T)]).detach()
    extreme = ~(torch.isfinite(J) & (J <= threshold))
    masked = extreme & maskout
    mrow = (~masked).double()[task_of_row]
    Lc = (mrow * crit_row).sum() / N
    Lc.backward()
    gw = w.grad.clone() if uses_w else torch.zeros_like(w)
    if uses_w:
        w.grad = None
    put("critic_loss_task", torch.stack([crit_row[t * Bt:(t + 1) * Bt].mean() for t in range(T)]))
    put("q_mean_task", torch.stack([q[0][t * Bt:(t + 1) * Bt].mean() for t in range(T)]))
    put("J", J)
    put("masked", masked.double())
    def step_critics():
        with torch.no_grad():
            for c in critics:
                for p in c.params():
                    m, v = torch.zeros_like(p), torch.zeros_like(p)
                    adam(p, p.grad, m, v, 1, lr_c)
                    p.grad = None
                    p.requires_grad_(False)

    for i, c in enumerate(critics):
        put(f"critic{i}_grad", c.flat_grad())
    for c in critics:  # the actor step must not leave gradients on the critics
        for p in c.params():
            p.requires_grad_(False)
    if updated_critics:  # the peer's ordering: critics step before the actor reads them
        step_critics()
    # ---- actor step: critics are constants, gradient reaches the action only
    for p in actor.params():
        p.requires_grad_(True)
    head = actor.forward(ain(o), w, Bt)
    a1, logp1 = sample(head, eps_cur, A)
    x1 = torch.cat([ain(o), a1], 1)
    wd = w.detach()
    qa = torch.min(critics[0].forward(x1, wd, Bt), critics[1].forward(x1, wd, Bt)).squeeze(1)
    act_row = alpha_row * logp1 - qa
    La = (mrow * act_row).sum() / N
    La.backward()
    put("actor_loss_task", torch.stack([act_row[t * Bt:(t + 1) * Bt].mean() for t in range(T)]))
    put("entropy_task", torch.stack([-logp1[t * Bt:(t + 1) * Bt].mean() for t in range(T)]))
    if not updated_critics:  # single snapshot: the critics step after the actor read them
        step_critics()
    with torch.no_grad():
        put("actor_grad", actor.flat_grad())
        for p in actor.params():
            m, v = torch.zeros_like(p), torch.zeros_like(p)
            adam(p, p.grad, m, v, 1, lr_a)
            p.grad = None
        if uses_w:
            gw += w.grad
            put("w_grad", gw)
            w.requires_grad_(False)
            for t in range(T):
                if not masked[t]:
                    m, v = torch.zeros(K), torch.zeros(K)
                    row = w[t].clone()
                    adam(row, gw[t], m, v, 1, lr_w)
                    w[t] = row
        # ---- alpha step (healthy tasks only)
        la = log_alpha.clone()
        for t in range(T):
            if not masked[t]:
                g = -(logp1[t * Bt:(t + 1) * Bt].mean() + target_entropy)
                row = la[t:t + 1].clone()
                adam(row, g.reshape(1), torch.zeros(1), torch.zeros(1), 1, lr_al)
                la[t] = row[0]
        # ---- Polyak targets
        for c, tc in zip(critics, targets):
            for p, pt in zip(c.params(), tc.params()):
                pt.mul_(1 - tau).add_(tau * p)
    put("actor1", actor.flat())
    for i in range(2):
        put(f"critic{i}_1", critics[i].flat())
        put(f"target{i}_1", targets[i].flat())
    put("w1", w)
    put("log_alpha1", la)

    os.makedirs(OUT, exist_ok=True)
    path = os.path.join(OUT, name + ".bin")
    with open(path, "wb") as f:
        for k, t in rec.items():
            kb = k.encode()
            f.write(struct.pack("<I", len(kb)) + kb + struct.pack("<Q", t.numel()))
            f.write(t.to(torch.float32).numpy().tobytes())
    print(f"wrote {path}: masked={masked.tolist()} J={[round(float(j), 3) for j in J]}")


if __name__ == "__main__":
    make("update_paco")                                            # PaCo, task 2 masked out
    make("update_paco_nomask", maskout=False, seed=1)              # PaCo-Vanilla, nothing masked
    make("update_paco_updated_critics", seed=4, updated_critics=True)  # the peer's step order
    make("update_mtsac", layout="shared", K=1, onehot=True, maskout=False, huge_task=None, seed=2)
    make("update_mhsac", layout="multi-head", K=3, onehot=True, maskout=False, huge_task=None, seed=3)
    sys.exit(0)
