#include "encoder/pca.h"

#include <algorithm>

namespace morphpack {

PcaResult ComputePca(TrajectoryMatrix* X, uint32_t max_components) {
  const Eigen::Index V = X->rows(), D = X->cols();
  PcaResult out;
  out.mean = X->cast<double>().colwise().mean().transpose();
  const Eigen::RowVectorXf mean_f = out.mean.cast<float>().transpose();
  X->rowwise() -= mean_f;
  // Mean removal in float leaves a tiny residual mean; it is part of what PCA sees and the
  // coefficient fit absorbs it, so nothing downstream depends on it being exactly zero.
  const Eigen::Index kmax = std::min<Eigen::Index>({Eigen::Index(max_components), D, V});
  constexpr Eigen::Index kBlock = 256;
  if (D <= V) {
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(D, D);
    for (Eigen::Index r = 0; r < V; r += kBlock) {
      Eigen::Index n = std::min(kBlock, V - r);
      Eigen::MatrixXd block = X->middleRows(r, n).cast<double>();
      C.selfadjointView<Eigen::Lower>().rankUpdate(block.transpose());
    }
    C = C.selfadjointView<Eigen::Lower>();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(C);
    out.total_energy = std::max(0.0, es.eigenvalues().sum());
    out.basis.resize(D, kmax);
    out.energy.resize(kmax);
    for (Eigen::Index k = 0; k < kmax; ++k) {
      out.basis.col(k) = es.eigenvectors().col(D - 1 - k);
      out.energy(k) = std::max(0.0, es.eigenvalues()(D - 1 - k));
    }
  } else {
    Eigen::MatrixXd Xd = X->cast<double>();
    Eigen::MatrixXd G = Xd * Xd.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(G);
    out.total_energy = std::max(0.0, es.eigenvalues().sum());
    out.basis.resize(D, kmax);
    out.energy.resize(kmax);
    for (Eigen::Index k = 0; k < kmax; ++k) {
      double lambda = std::max(0.0, es.eigenvalues()(V - 1 - k));
      Eigen::VectorXd b = Xd.transpose() * es.eigenvectors().col(V - 1 - k);
      double norm = b.norm();
      out.basis.col(k) = norm > 0 ? Eigen::VectorXd(b / norm) : Eigen::VectorXd::Zero(D);
      out.energy(k) = lambda;
    }
  }
  return out;
}

}  // namespace morphpack
