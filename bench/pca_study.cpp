// pca_study: the encoder's trajectory PCA against a truncated, randomized one on long
// sequences, to see whether the PCA can be made linear in the number of frames. Not a test: it
// prints figures (docs/long-animations.md).
//
//   pca_study [--k K] [--oversample P] [--power Q] [--skip-exact] SEQUENCE_DIR
//
// Both work on the centred V x 3F trajectory matrix X the encoder builds (paper section 3: each
// vertex one sample of 3F values), in float as the encoder stores it.
//   exact       the encoder's method: the 3F x 3F covariance (or the V x V Gram matrix when
//               V < 3F) accumulated in double over row blocks, then a full symmetric
//               eigendecomposition: O(V F^2 + F^3) time, O(F^2) memory.
//   randomized  a range finder with Q power iterations on K + P Gaussian vectors (Halko,
//               Martinsson and Tropp 2011, algorithms 4.4 and 5.1): O(V F (K + P) Q) time and
//               O((V + F) (K + P)) memory beyond X: linear in F for a fixed K.
// Printed per method: seconds, the energies of the first K components, and for the exact one's
// leading subspaces of size k in {16, 64, K}: the energy of X captured by the randomized basis
// relative to the exact one (1 = as good), and the sine of the largest principal angle.
#include <sys/resource.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "morphpack/io.hpp"

namespace {

using Mat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

double Now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

double PeakRssMiB() {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_maxrss) / 1024.0;
}

// Columns: basis vectors (3F), by decreasing energy.
struct Basis {
  Eigen::MatrixXd U;
  Eigen::VectorXd energy;
};

Basis Exact(const Mat& X, Eigen::Index k) {
  const Eigen::Index V = X.rows(), D = X.cols();
  Basis b;
  if (D <= V) {
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(D, D);
    for (Eigen::Index r = 0; r < V; r += 256) {
      Eigen::Index n = std::min<Eigen::Index>(256, V - r);
      Eigen::MatrixXd block = X.middleRows(r, n).cast<double>();
      C.selfadjointView<Eigen::Lower>().rankUpdate(block.transpose());
    }
    C = C.selfadjointView<Eigen::Lower>();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(C);
    b.U.resize(D, k);
    b.energy.resize(k);
    for (Eigen::Index i = 0; i < k; ++i) {
      b.U.col(i) = es.eigenvectors().col(D - 1 - i);
      b.energy(i) = es.eigenvalues()(D - 1 - i);
    }
  } else {
    Eigen::MatrixXd Xd = X.cast<double>();
    Eigen::MatrixXd G = Xd * Xd.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(G);
    b.U.resize(D, k);
    b.energy.resize(k);
    for (Eigen::Index i = 0; i < k; ++i) {
      Eigen::VectorXd u = Xd.transpose() * es.eigenvectors().col(V - 1 - i);
      b.U.col(i) = u.normalized();
      b.energy(i) = es.eigenvalues()(V - 1 - i);
    }
  }
  return b;
}

Basis Randomized(const Mat& X, Eigen::Index k, Eigen::Index p, int q) {
  const Eigen::Index D = X.cols(), l = std::min<Eigen::Index>(k + p, std::min(X.rows(), D));
  std::mt19937 rng(12345);
  std::normal_distribution<float> g;
  Eigen::MatrixXf omega(D, l);
  for (Eigen::Index i = 0; i < omega.size(); ++i) omega.data()[i] = g(rng);
  Eigen::MatrixXf Y = X * omega;  // V x l
  for (int it = 0; it < q; ++it) {
    Eigen::HouseholderQR<Eigen::MatrixXf> qr(Y);
    Eigen::MatrixXf Q = qr.householderQ() * Eigen::MatrixXf::Identity(Y.rows(), l);
    Eigen::MatrixXf Z = X.transpose() * Q;  // D x l
    Eigen::HouseholderQR<Eigen::MatrixXf> qz(Z);
    Eigen::MatrixXf Qz = qz.householderQ() * Eigen::MatrixXf::Identity(D, l);
    Y = X * Qz;
  }
  Eigen::HouseholderQR<Eigen::MatrixXf> qr(Y);
  Eigen::MatrixXf Q = qr.householderQ() * Eigen::MatrixXf::Identity(Y.rows(), l);
  Eigen::MatrixXd B = (Q.transpose() * X).cast<double>();  // l x D
  // B = S W^T up to a rotation of the rows: W from the l x l eigenproblem of B B^T.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(B * B.transpose());
  Basis b;
  const Eigen::Index kk = std::min(k, l);
  b.U.resize(D, kk);
  b.energy.resize(kk);
  for (Eigen::Index i = 0; i < kk; ++i) {
    Eigen::VectorXd w = B.transpose() * es.eigenvectors().col(l - 1 - i);
    b.U.col(i) = w.normalized();
    b.energy(i) = es.eigenvalues()(l - 1 - i);
  }
  return b;
}

// Energy of X captured by the first k columns of U: ||X U_k||^2.
double Captured(const Mat& X, const Eigen::MatrixXd& U, Eigen::Index k) {
  Eigen::MatrixXf P = X * U.leftCols(k).cast<float>();
  return P.cast<double>().squaredNorm();
}

}  // namespace

int main(int argc, char** argv) {
  Eigen::Index K = 256, P = 16;
  int Q = 2;
  bool skip_exact = false;
  std::string dir;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--k" && i + 1 < argc) K = std::atol(argv[++i]);
    else if (a == "--oversample" && i + 1 < argc) P = std::atol(argv[++i]);
    else if (a == "--power" && i + 1 < argc) Q = std::atoi(argv[++i]);
    else if (a == "--skip-exact") skip_exact = true;
    else dir = a;
  }
  if (dir.empty()) {
    std::fprintf(stderr, "usage: pca_study [--k K] [--oversample P] [--power Q] [--skip-exact] SEQUENCE_DIR\n");
    return 2;
  }
  morphpack::DynamicMesh dm;
  morphpack::Status s = morphpack::ReadFrameSequence({dir}, &dm);
  if (!s.ok()) {
    std::fprintf(stderr, "pca_study: %s\n", s.message.c_str());
    return 1;
  }
  const Eigen::Index V = dm.vertex_count, F = dm.frame_count, D = 3 * F;
  K = std::min<Eigen::Index>(K, std::min(V, D));
  Mat X(V, D);
  for (Eigen::Index f = 0; f < F; ++f)
    for (Eigen::Index v = 0; v < V; ++v)
      for (int a = 0; a < 3; ++a) X(v, a * F + f) = dm.frame(uint32_t(f))[3 * v + a];
  dm = morphpack::DynamicMesh();
  Eigen::RowVectorXf mean = X.cast<double>().colwise().mean().cast<float>();
  X.rowwise() -= mean;
  const double total = X.cast<double>().squaredNorm();
  std::printf("{\"vertices\": %ld, \"frames\": %ld, \"k\": %ld, \"oversample\": %ld, \"power\": %d, \"rss_after_load_mib\": %.0f}\n",
              long(V), long(F), long(K), long(P), Q, PeakRssMiB());
  double t0 = Now();
  Basis r = Randomized(X, K, P, Q);
  double tr = Now() - t0;
  std::printf("{\"method\": \"randomized\", \"seconds\": %.2f, \"peak_rss_mib\": %.0f}\n", tr, PeakRssMiB());
  std::fflush(stdout);
  if (skip_exact) return 0;
  t0 = Now();
  Basis e = Exact(X, K);
  double te = Now() - t0;
  std::printf("{\"method\": \"exact\", \"seconds\": %.2f, \"peak_rss_mib\": %.0f}\n", te, PeakRssMiB());
  for (Eigen::Index k : {Eigen::Index(16), Eigen::Index(64), Eigen::Index(128), K}) {
    if (k > K || k > r.U.cols()) continue;
    double ce = Captured(X, e.U, k), cr = Captured(X, r.U, k);
    // Largest principal angle between span(e_k) and span(r_k): sqrt(1 - sigma_min^2) of e_k^T r_k.
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(e.U.leftCols(k).transpose() * r.U.leftCols(k));
    double smin = svd.singularValues().minCoeff();
    std::printf("{\"k\": %ld, \"exact_residual\": %.9g, \"randomized_residual\": %.9g, \"residual_ratio\": %.6f, "
                "\"max_principal_angle_sin\": %.3g, \"energy_k_rel_diff\": %.3g}\n",
                long(k), (total - ce) / total, (total - cr) / total, (total - cr) / std::max(total - ce, 1e-300),
                std::sqrt(std::max(0.0, 1.0 - smin * smin)), std::abs(r.energy(k - 1) - e.energy(k - 1)) / e.energy(k - 1));
  }
  return 0;
}
