// Trajectory PCA (paper section 3): each vertex is one sample, a 3F vector
// (x of every frame, then y, then z), centred on the mean trajectory.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

namespace morphpack {

// Centred trajectories, V x 3F, float (the encoder's largest buffer: float keeps the peak
// memory near the input's own size).
using TrajectoryMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct PcaResult {
  Eigen::VectorXd mean;         // 3F
  Eigen::MatrixXd basis;        // 3F x Kmax, orthonormal columns, by decreasing energy
  Eigen::VectorXd energy;       // Kmax: sum over vertices of the squared coefficient
  double total_energy = 0.0;    // ||X - mean||^2 (all components)
};

// X holds positions as trajectories on entry and is centred in place. The eigenproblem is
// solved on the covariance (3F x 3F) or the Gram matrix (V x V), whichever is smaller,
// accumulated in double over row blocks.
PcaResult ComputePca(TrajectoryMatrix* X, uint32_t max_components);

}  // namespace morphpack
