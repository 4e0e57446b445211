// PCA with Eigen and its power-iteration reference; cosine similarities.
#include "analyse/pca.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "util/error.h"

namespace analyse {

namespace {

// the (K, K) covariance (1/n) of the centred rows, and the column means
Eigen::MatrixXd covariance(const std::vector<double>& x, int n, int K, std::vector<double>& mean) {
  Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> X(
      x.data(), n, K);
  const Eigen::RowVectorXd mu = X.colwise().mean();
  mean.assign(mu.data(), mu.data() + K);
  const Eigen::MatrixXd C = X.rowwise() - mu;
  return C.transpose() * C / (double)n;
}

// flip v so that its largest-magnitude entry is positive (a PCA direction's sign is arbitrary)
void canonical_sign(double* v, int K) {
  int arg = 0;
  for (int k = 1; k < K; ++k)
    if (std::fabs(v[k]) > std::fabs(v[arg])) arg = k;
  if (v[arg] < 0)
    for (int k = 0; k < K; ++k) v[k] = -v[k];
}

}  // namespace

Pca pca(const std::vector<double>& x, int n, int K, int dims) {
  PACO_CHECK(n >= 1 && K >= 1 && (int)x.size() == n * K, "pca: x must be (n, K)");
  Pca p;
  p.rows = n;
  p.cols = K;
  p.dims = std::min(dims, K);
  const Eigen::MatrixXd cov = covariance(x, n, K, p.mean);
  // eigenvalues come in increasing order: take them from the back
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  double total = 0;
  for (int k = 0; k < K; ++k) total += std::max(0.0, eig.eigenvalues()(k));
  p.components.resize((size_t)p.dims * K);
  for (int d = 0; d < p.dims; ++d) {
    const int col = K - 1 - d;
    for (int k = 0; k < K; ++k) p.components[(size_t)d * K + k] = eig.eigenvectors()(k, col);
    canonical_sign(&p.components[(size_t)d * K], K);
    const double var = std::max(0.0, eig.eigenvalues()(col));
    p.variance.push_back(var);
    p.explained.push_back(total > 0 ? var / total : 0.0);
  }
  p.coords = project(p, x, n);
  return p;
}

std::vector<double> project(const Pca& p, const std::vector<double>& y, int m) {
  PACO_CHECK((int)y.size() == m * p.cols, "project: y must be (m, K)");
  std::vector<double> out((size_t)m * p.dims, 0.0);
  for (int i = 0; i < m; ++i)
    for (int d = 0; d < p.dims; ++d) {
      double s = 0;
      for (int k = 0; k < p.cols; ++k)
        s += (y[(size_t)i * p.cols + k] - p.mean[k]) * p.components[(size_t)d * p.cols + k];
      out[(size_t)i * p.dims + d] = s;
    }
  return out;
}

std::vector<double> leading_direction_ref(const std::vector<double>& x, int n, int K, int iters) {
  std::vector<double> mean;
  const Eigen::MatrixXd cov = covariance(x, n, K, mean);
  // plain loops: v <- C v / |C v| from a fixed start
  std::vector<double> v(K, 1.0), w(K);
  for (int it = 0; it < iters; ++it) {
    double norm = 0;
    for (int a = 0; a < K; ++a) {
      w[a] = 0;
      for (int b = 0; b < K; ++b) w[a] += cov(a, b) * v[b];
      norm += w[a] * w[a];
    }
    norm = std::sqrt(norm);
    if (norm == 0) break;
    for (int a = 0; a < K; ++a) v[a] = w[a] / norm;
  }
  canonical_sign(v.data(), K);
  return v;
}

std::vector<double> cosine_matrix(const std::vector<double>& x, int n, int K) {
  std::vector<double> c((size_t)n * n, 0.0);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      double ab = 0, aa = 0, bb = 0;
      for (int k = 0; k < K; ++k) {
        ab += x[(size_t)a * K + k] * x[(size_t)b * K + k];
        aa += x[(size_t)a * K + k] * x[(size_t)a * K + k];
        bb += x[(size_t)b * K + k] * x[(size_t)b * K + k];
      }
      c[(size_t)a * n + b] = aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : 0.0;
    }
  return c;
}

}  // namespace analyse
