#include <formation/graph.hpp>

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <Spectra/MatOp/SparseSymShiftSolve.h>
#include <Spectra/SymEigsShiftSolver.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace formation {

std::int64_t count_components(std::size_t n, const Edges& edges) {
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::int64_t count = static_cast<std::int64_t>(n);
  for (const auto& [a, b] : edges) {
    const std::size_t ra = root(a), rb = root(b);
    if (ra == rb) continue;
    parent[std::max(ra, rb)] = std::min(ra, rb);
    --count;
  }
  return count;
}

namespace {

double lambda2_dense(std::size_t n, const Edges& edges) {
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  for (const auto& [a, b] : edges) {
    const auto i = static_cast<Eigen::Index>(a), j = static_cast<Eigen::Index>(b);
    L(i, i) += 1;
    L(j, j) += 1;
    L(i, j) -= 1;
    L(j, i) -= 1;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(L, Eigen::EigenvaluesOnly);
  return std::max(0.0, es.eigenvalues()(1));
}

double lambda2_sparse(std::size_t n, const Edges& edges) {
  // The two eigenvalues nearest a small negative shift are 0 and lambda2; the shift keeps
  // L - sigma I positive definite, so its LDLT factorisation exists.
  std::vector<Eigen::Triplet<double>> t;
  std::vector<double> degree(n, 0);
  for (const auto& [a, b] : edges) {
    t.emplace_back(static_cast<int>(a), static_cast<int>(b), -1.0);
    t.emplace_back(static_cast<int>(b), static_cast<int>(a), -1.0);
    degree[a] += 1;
    degree[b] += 1;
  }
  for (std::size_t i = 0; i < n; ++i) t.emplace_back(static_cast<int>(i), static_cast<int>(i), degree[i]);
  Eigen::SparseMatrix<double> L(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  L.setFromTriplets(t.begin(), t.end());
  using Op = Spectra::SparseSymShiftSolve<double>;
  Op op(L);
  const double sigma = -1e-3;
  Spectra::SymEigsShiftSolver<Op> solver(op, 2, std::min<Eigen::Index>(static_cast<Eigen::Index>(n), 20), sigma);
  solver.init();
  solver.compute(Spectra::SortRule::LargestMagn, 1000, 1e-12, Spectra::SortRule::SmallestAlge);
  if (solver.info() != Spectra::CompInfo::Successful)
    throw std::runtime_error("the sparse eigen-solver did not converge on the communication graph's Laplacian");
  const Eigen::VectorXd ev = solver.eigenvalues();
  return std::max(0.0, ev.maxCoeff());
}

}  // namespace

double algebraic_connectivity(std::size_t n, const Edges& edges) {
  if (n < 2 || count_components(n, edges) != 1) return 0.0;
  return n <= kDenseLambda2 ? lambda2_dense(n, edges) : lambda2_sparse(n, edges);
}

NetworkStats network_stats(std::size_t n, const Edges& edges) {
  NetworkStats s;
  s.nodes = static_cast<std::int64_t>(n);
  s.edges = static_cast<std::int64_t>(edges.size());
  s.components = count_components(n, edges);
  if (n >= 2 && s.components == 1) s.lambda2 = n <= kDenseLambda2 ? lambda2_dense(n, edges) : lambda2_sparse(n, edges);
  return s;
}

}  // namespace formation
