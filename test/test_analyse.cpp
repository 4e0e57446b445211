// Tests of src/analyse: PCA on a w matrix of known structure (against the power-iteration
// reference), projection, cosine similarities, snapshots from eval records, the SVG figures.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "analyse/pca.h"
#include "analyse/svg.h"
#include "analyse/w_space.h"
#include "scratch.h"
#include "util/error.h"
#include "util/fs.h"

namespace {

// rows x_i = mean + a_i u + b_i v with orthonormal u, v in R^4, uncorrelated a and b
// (sum a = sum b = sum ab = 0) and var(a) > var(b)
struct Known {
  int n = 8, K = 4;
  std::vector<double> u = {0.5, 0.5, 0.5, 0.5}, v = {0.5, -0.5, 0.5, -0.5};
  std::vector<double> mean = {1.0, -2.0, 0.5, 3.0};
  std::vector<double> a = {3, -3, 2, -2, 1, -1, 0.5, -0.5},
                      b = {1, 1, -1, -1, 0.5, 0.5, -0.5, -0.5};
  std::vector<double> x;
  Known() {
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < K; ++k) x.push_back(mean[k] + a[i] * u[k] + b[i] * v[k]);
  }
};

std::string slurp(const std::string& p) {
  std::ifstream f(p);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("pca: a w matrix of known directions gives them back, largest variance first") {
  Known k;
  const analyse::Pca p = analyse::pca(k.x, k.n, k.K, 2);
  REQUIRE(p.dims == 2);
  for (int c = 0; c < k.K; ++c) CHECK(p.mean[c] == doctest::Approx(k.mean[c]).epsilon(1e-12));
  // the directions up to sign; the canonical sign makes the largest entry positive (u: all equal
  // +0.5, so its first entry; v: its first +0.5 entry)
  double du = 0, dv = 0;
  for (int c = 0; c < k.K; ++c) {
    du += p.components[c] * k.u[c];
    dv += p.components[k.K + c] * k.v[c];
  }
  CHECK(std::fabs(du) == doctest::Approx(1.0).epsilon(1e-9));
  CHECK(std::fabs(dv) == doctest::Approx(1.0).epsilon(1e-9));
  // the variances are those of a and b (mean 0 by construction), and they explain everything
  double va = 0, vb = 0;
  for (int i = 0; i < k.n; ++i) {
    va += k.a[i] * k.a[i] / k.n;
    vb += k.b[i] * k.b[i] / k.n;
  }
  CHECK(p.variance[0] == doctest::Approx(va).epsilon(1e-9));
  CHECK(p.variance[1] == doctest::Approx(vb).epsilon(1e-9));
  CHECK(p.explained[0] + p.explained[1] == doctest::Approx(1.0).epsilon(1e-9));
  // each row's coordinates are its (a, b), signed as the components are
  for (int i = 0; i < k.n; ++i) {
    CHECK(p.coords[2 * i] == doctest::Approx(k.a[i] * (du > 0 ? 1 : -1)).epsilon(1e-9));
    CHECK(p.coords[2 * i + 1] == doctest::Approx(k.b[i] * (dv > 0 ? 1 : -1)).epsilon(1e-9));
  }
  // the plain power-iteration reference finds the same leading direction
  const std::vector<double> ref = analyse::leading_direction_ref(k.x, k.n, k.K);
  for (int c = 0; c < k.K; ++c) CHECK(ref[c] == doctest::Approx(p.components[c]).epsilon(1e-9));
  // projecting the rows again gives the same coordinates
  const std::vector<double> again = analyse::project(p, k.x, k.n);
  for (size_t i = 0; i < again.size(); ++i) CHECK(again[i] == doctest::Approx(p.coords[i]));
}

TEST_CASE("pca: K = 1 has one component; identical rows have zero variance") {
  const analyse::Pca one = analyse::pca({1, 2, 3}, 3, 1, 2);
  CHECK(one.dims == 1);
  CHECK(one.components[0] == 1.0);
  const analyse::Pca flat = analyse::pca({1, 2, 1, 2}, 2, 2, 2);
  CHECK(flat.variance[0] == doctest::Approx(0.0));
  CHECK(flat.explained[0] == 0.0);
}

TEST_CASE("cosine matrix: same, orthogonal, opposite and zero rows") {
  const std::vector<double> x = {1, 0, 2, 0, 0, 3, -1, 0, 0, 0};  // 5 rows of K = 2
  const std::vector<double> c = analyse::cosine_matrix(x, 5, 2);
  CHECK(c[0 * 5 + 1] == doctest::Approx(1.0));
  CHECK(c[0 * 5 + 2] == doctest::Approx(0.0));
  CHECK(c[0 * 5 + 3] == doctest::Approx(-1.0));
  CHECK(c[0 * 5 + 4] == 0.0);
  CHECK(c[2 * 5 + 2] == doctest::Approx(1.0));
}

TEST_CASE("snapshots: the record's task order, the rank for old records, one-line errors") {
  analyse::WSpace ws;
  nlohmann::json rec = {{"env_steps", 300},
                        {"task_vectors",
                         {{"K", 2},
                          {"tasks", {"push", "reach"}},
                          {"w", {{"reach", {1.0, 2.0}}, {"push", {3.0, 4.0}}}}}}};
  REQUIRE(analyse::add_snapshot(rec, "r1", &ws));
  CHECK(ws.tasks == std::vector<std::string>{"push", "reach"});
  CHECK(ws.history[0].w == std::vector<double>{3, 4, 1, 2});
  CHECK(ws.history[0].env_steps == 300);
  // a record without w is no snapshot
  CHECK_FALSE(analyse::add_snapshot(nlohmann::json{{"env_steps", 1}}, "r0", &ws));
  // another K than the earlier records
  nlohmann::json other = rec;
  other["task_vectors"]["K"] = 1;
  other["task_vectors"]["w"] = {{"reach", {1.0}}, {"push", {3.0}}};
  CHECK_THROWS_AS(analyse::add_snapshot(other, "r2", &ws), util::Error);
  // an old record (no order): ranked
  analyse::WSpace old;
  nlohmann::json o = rec;
  o["task_vectors"].erase("tasks");
  auto rank = [](const std::string& n) { return n == "reach" ? 0 : 1; };
  REQUIRE(analyse::add_snapshot(o, "old", &old, +rank));
  CHECK(old.tasks == std::vector<std::string>{"reach", "push"});
  // a w row of the wrong length
  nlohmann::json bad = rec;
  bad["task_vectors"]["w"]["push"] = {1.0};
  analyse::WSpace ws2;
  CHECK_THROWS_AS(analyse::add_snapshot(bad, "bad", &ws2), util::Error);
}

TEST_CASE("w-space files: CSVs with every task and snapshot, SVGs with one mark per task") {
  Known k;
  analyse::WSpace ws;
  for (int i = 0; i < k.n; ++i) ws.tasks.push_back("task" + std::to_string(i));
  ws.K = k.K;
  ws.history.push_back({100, std::vector<double>(k.x.size(), 0.5)});
  ws.history.push_back({200, k.x});
  const std::string dir = test_util::scratch_dir("paco_test_analyse", "w_space");
  const std::vector<std::string> files = analyse::write_w_space(ws, dir, "known");
  CHECK(files.size() == 5);
  const std::string csv = slurp(dir + "/w.csv");
  CHECK(count(csv, "\n") == (size_t)k.n + 1);
  CHECK(csv.rfind("task,w0,w1,w2,w3,pc1,pc2\n", 0) == 0);
  CHECK(count(slurp(dir + "/w_history.csv"), "\n") == 2 * (size_t)k.n + 1);
  for (const char* svg : {"cosine.svg", "pca.svg", "pca_history.svg"}) {
    const std::string s = slurp(dir + "/" + svg);
    CHECK(s.rfind("<svg xmlns=", 0) == 0);
    CHECK(s.find("</svg>") != std::string::npos);
    for (int i = 0; i < k.n; ++i)
      CHECK(s.find(">task" + std::to_string(i) + "<") != std::string::npos);
  }
  // pca.svg: one dot per task; the history: a hollow start and a filled end per task
  CHECK(count(slurp(dir + "/pca.svg"), "<circle") == (size_t)k.n);
  CHECK(count(slurp(dir + "/pca_history.svg"), "<circle") == 2 * (size_t)k.n);
  CHECK(count(slurp(dir + "/cosine.svg"), "<rect") >= (size_t)(k.n * k.n));
  // nothing to analyse
  CHECK_THROWS_AS(analyse::write_w_space(analyse::WSpace{}, dir, "none"), util::Error);
}

TEST_CASE("svg: colours and escaping") {
  CHECK(analyse::diverging_colour(0) == "#ffffff");
  CHECK(analyse::diverging_colour(1) == "#b2182b");
  CHECK(analyse::diverging_colour(-5) == "#2166ac");
  CHECK(analyse::xml_escape("a<b & \"c\"") == "a&lt;b &amp; &quot;c&quot;");
}
