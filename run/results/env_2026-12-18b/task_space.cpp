// task_space: what the arm behind the hand looks like from the hand, across the workspace.
// Loads a scene, holds the hand at (0, 0.6, 0.2) for 50 steps as the env's reset does, walks the
// mocap at 0.5 cm per step to each grid point and, after 300 steps, prints at the hand origin:
//   - C: the steady task-space damping (N s/m), the force the joint dampers oppose a hand
//     velocity u with once the arm's null space has settled: F = [(J D^-1 J^T)^-1]_tt u
//     (J the hand's 6 x nv jacobian, D the dof dampings; rotation held by the weld);
//   - A: the diagonal of J_t M^-1 J_t^T (1/kg), the hand's inverse effective mass per axis.
// Build: g++ -O2 -I/usr/include/eigen3 task_space.cpp -o task_space -lmujoco
#include <Eigen/Dense>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

static mjModel* m;
static mjData* d;
static int mocap, hand;

// one env step: mocap to mp (fingers-down quaternion), gripper open, 5 substeps
static void step_env(const double* mp) {
  for (int k = 0; k < 3; ++k) d->mocap_pos[3 * mocap + k] = mp[k];
  double* q = d->mocap_quat + 4 * mocap;
  q[0] = 1; q[1] = 0; q[2] = 1; q[3] = 0;
  d->ctrl[0] = -1; d->ctrl[1] = 1;
  for (int s = 0; s < 5; ++s) mj_step(m, d);
}

int main(int argc, char** argv) {
  if (argc < 2) { std::printf("usage: task_space SCENE.xml\n"); return 2; }
  char err[1000] = {0};
  m = mj_loadXML(argv[1], nullptr, err, sizeof(err));
  if (!m) { std::printf("%s: %s\n", argv[1], err); return 1; }
  d = mj_makeData(m);
  const int mb = mj_name2id(m, mjOBJ_BODY, "mocap");
  mocap = m->body_mocapid[mb];
  hand = mj_name2id(m, mjOBJ_BODY, "hand");
  // the weld as the env sets it: no offset, identity relative pose
  for (int e = 0; e < m->neq; ++e)
    if (m->eq_type[e] == mjEQ_WELD) {
      const double w[11] = {0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1};
      for (int k = 0; k < 11; ++k) m->eq_data[mjNEQDATA * e + k] = w[k];
    }
  const int nv = m->nv;
  const double xs[] = {-0.25, 0, 0.25}, ys[] = {0.45, 0.6, 0.75, 0.85}, zs[] = {0.06, 0.15, 0.3};
  std::printf("# hand (m) | hand - mocap (m) | C xx yy zz xy yz xz (N s/m) | A xx yy zz (1/kg)\n");
  for (double x : xs)
    for (double y : ys)
      for (double z : zs) {
        mj_resetData(m, d);
        double mp[3] = {0, 0.6, 0.2};
        for (int i = 0; i < 50; ++i) step_env(mp);
        const double tgt[3] = {x, y, z};
        for (int i = 0; i < 300; ++i) {
          for (int k = 0; k < 3; ++k) mp[k] += std::clamp(tgt[k] - mp[k], -0.005, 0.005);
          step_env(mp);
        }
        mj_forward(m, d);
        // J: 6 x nv (translation rows, then rotation); M: nv x nv
        std::vector<double> jp(3 * nv), jr(3 * nv), full(nv * nv);
        mj_jacBody(m, d, jp.data(), jr.data(), hand);
        Eigen::MatrixXd J(6, nv), M(nv, nv);
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < nv; ++c) { J(r, c) = jp[r * nv + c]; J(3 + r, c) = jr[r * nv + c]; }
        mj_fullM(m, full.data(), d->qM);
        for (int r = 0; r < nv; ++r)
          for (int c = 0; c < nv; ++c) M(r, c) = full[r * nv + c];
        // D^-1 over the dofs that move the hand (others: 0)
        Eigen::VectorXd Dinv(nv);
        for (int i = 0; i < nv; ++i)
          Dinv(i) = J.col(i).norm() > 1e-12 ? 1.0 / std::max(m->dof_damping[i], 1e-9) : 0.0;
        const Eigen::MatrixXd C = (J * Dinv.asDiagonal() * J.transpose()).inverse();
        const Eigen::MatrixXd A = J * M.inverse() * J.transpose();
        const double* h = d->xpos + 3 * hand;
        std::printf("%.3f %.3f %.3f | %+.4f %+.4f %+.4f | %.0f %.0f %.0f %.0f %.0f %.0f | %.2f %.2f %.2f\n",
                    h[0], h[1], h[2], h[0] - mp[0], h[1] - mp[1], h[2] - mp[2], C(0, 0), C(1, 1),
                    C(2, 2), C(0, 1), C(1, 2), C(0, 2), A(0, 0), A(1, 1), A(2, 2));
      }
  return 0;
}
