// The SAC losses on task-grouped rows (task t owns rows [offset[t], offset[t+1])), each a
// forward/backward pair in one call: the value and the gradient wrt its inputs. mask (N) is 1 for
// rows that take part and 0 for rows of masked-out tasks; a masked row's gradient is a hard 0 (also
// when its loss is inf or NaN), and it still counts in the 1/N batch-mean denominator.
#pragma once

namespace sac {

// y (N) = r + gamma (1 - terminal) (min(tq0, tq1) - alpha_t log pi(a'|s')), alpha (T) per task.
// terminal = 0 on time-limit truncation, so the target bootstraps there.
void td_target(int T, const int* offset, const float* reward, const float* terminal,
               const float* tq0, const float* tq1, const float* logp_next, const float* alpha,
               float gamma, float* y);

// L = 1/N sum_r m_r [(q0 - y)^2 + (q1 - y)^2]; dq0, dq1 (N) = dL/dq; task_loss (T) = per-task
// mean of the unmasked term (q0 - y)^2 + (q1 - y)^2 (for statistics and maskout). Returns L.
double critic_loss(int T, const int* offset, const float* q0, const float* q1, const float* y,
                   const float* mask, float* dq0, float* dq1, float* task_loss);

// L = 1/N sum_r m_r [alpha_t log pi_r - min(q0_r, q1_r)]; the gradient -m/N goes to the smaller
// critic only (q0 on ties); dlogp (N) = m alpha_t / N; task_loss (T) = per-task mean of the term.
double actor_loss(int T, const int* offset, const float* q0, const float* q1, const float* logp,
                  const float* alpha, const float* mask, float* dq0, float* dq1, float* dlogp,
                  float* task_loss);

// per task: L_t = -log_alpha_t (mean_t log pi + target_entropy); dlog_alpha (T) =
// dL_t/dlog_alpha_t; returns sum_t L_t
double alpha_loss(int T, const int* offset, const float* logp, const float* log_alpha,
                  float target_entropy, float* dlog_alpha);

}  // namespace sac
