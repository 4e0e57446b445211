// Principal components of a few row vectors (the tasks' w): the mean, the leading directions and
// each row's coordinates in them. Eigen's symmetric eigensolver on the (K, K) covariance, with a
// plain power-iteration reference beside it for tests.
#pragma once
#include <vector>

namespace analyse {

struct Pca {
  int rows = 0, cols = 0, dims = 0;  // n rows of width K, projected onto `dims` components
  std::vector<double> mean;          // (K) column means
  std::vector<double> components;    // (dims, K) unit directions, largest variance first; each
                                     // signed so that its largest-magnitude entry is positive
  std::vector<double> variance;      // (dims) variance along each direction (1/n normalised)
  std::vector<double> explained;     // (dims) share of the total variance (0 when total is 0)
  std::vector<double> coords;        // (n, dims) the rows' coordinates: (x - mean) · component
};

// PCA of x (n, K) row-major onto min(dims, K) components; n >= 1
Pca pca(const std::vector<double>& x, int n, int K, int dims = 2);

// the coordinates of other rows y (m, K) in an existing basis (e.g. earlier evaluations' w in the
// final w's components): (m, dims)
std::vector<double> project(const Pca& p, const std::vector<double>& y, int m);

// reference: the leading direction by power iteration on the covariance (tests only)
std::vector<double> leading_direction_ref(const std::vector<double>& x, int n, int K,
                                          int iters = 500);

// cosine similarity of every pair of rows of x (n, K): (n, n); 0 where a row is zero
std::vector<double> cosine_matrix(const std::vector<double>& x, int n, int K);

}  // namespace analyse
