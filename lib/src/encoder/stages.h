// The encoder's stages (spec A.1 gives the data flow; the paper's section 3 the scheme) and
// the state they hand on. Encode (encoder.cpp) runs them in order:
//   validation.cpp            the mesh and the options
//   analysis.cpp              trajectories, PCA, decimation, GROUPING sections (input only)
//   basis_quantization.cpp    one trial: basis quantized (A.5), coefficients fitted to it
//   coefficient_sections.cpp  COARSE and LEVEL sections of a trial (coding/*_encoder)
//   error_measure.cpp         the error of what the decoder will return
//   rate_control.cpp          the search over basis size, step and level count
// Private to morphpack_encoder (Eigen).
#pragma once

#include <Eigen/Dense>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "coding/basis_shared.h"
#include "decimation/coarse_traversal.h"
#include "decimation/decimation_encoder.h"
#include "encoder/pca.h"
#include "morphpack/encoder.hpp"
#include "prediction/level_prediction.h"

namespace morphpack {
namespace internal {

// Everything that depends on the input alone, computed once.
struct Analysis {
  uint32_t V = 0, F = 0;
  double rdo_lambda = 0.0;  // EncoderOptions::rdo_lambda
  TrajectoryMatrix X;  // centred trajectories, V x 3F
  PcaResult pca;
  double kg_denominator = 0;  // ||A - E(A)||^2: E(A) is the mean trajectory (per-frame centroid)
  double bbox_diagonal = 0;
  DecimationResult decimation;
  // Per level count n: the coarse traversal of the mesh after n steps.
  // Per level count n, built when first needed (a replay of n steps): the coarse traversal
  // of the mesh after n steps, and that mesh's adjacency. Lazily, because the search
  // usually visits two or three counts, and each costs memory of the order of the mesh.
  const std::vector<uint32_t>* triangles = nullptr;
  mutable std::vector<std::unique_ptr<CoarseOrder>> coarse_cache;
  mutable std::vector<std::unique_ptr<Adjacency>> adjacency_cache;
  void Build(uint32_t n) const {
    DecimationMesh m(V, triangles->data(), triangles->size() / 3);
    ReplayDecimation(&m, decimation, n);
    if (!coarse_cache[n]) coarse_cache[n] = std::make_unique<CoarseOrder>(TraverseCoarse(m));
    if (!adjacency_cache[n]) adjacency_cache[n] = std::make_unique<Adjacency>(BuildAdjacency(V, m.TrianglesAtStep(n)));
  }
  const CoarseOrder& Coarse(uint32_t n) const {
    if (!coarse_cache[n]) Build(n);
    return *coarse_cache[n];
  }
  const Adjacency& AdjacencyAfter(uint32_t steps) const {
    if (!adjacency_cache[steps]) Build(steps);
    return *adjacency_cache[steps];
  }
  std::vector<std::vector<uint8_t>> grouping_sections;  // per n, framed
  double container_bytes_per_basis = 0;
  bool static_tables = false;  // EncoderOptions::static_tables (spec A.16)
};

// One point of the search: a basis size and step with its quantized data and error.
struct Trial {
  uint32_t K = 0;
  double step = 0;
  QuantizedBasis basis;
  std::vector<float> x;      // V x K least-squares coefficients in units of the step
                             // (float: the encoder's memory stays near the input's size)
  Eigen::MatrixXd gram;      // B^T B of the decoded basis, in position units squared
  double base_error = 0;     // ||X + 1 d^T - C* B^T||^2: what no coefficient precision removes
  bool valid = false;
};

// A trial quantized and coded for one level count.
struct Coded {
  uint32_t levels = 0;
  std::vector<int32_t> q;    // V x K
  double error_energy = 0;   // base + quantization error
  double max_error = 0;      // absolute, when measured
  size_t bytes = 0;          // whole stream
};

inline void Progress(const EncoderOptions& o, double f, const char* phase) {
  if (o.progress) o.progress(f, phase, o.progress_user);
}

// The error of the positions the decoder returns for trial t with coefficients q, measured
// the way `morphpack eval` measures it (spec A.12.8): the positions come from EvaluateFrame,
// the function mpk_decoder_get_positions runs, and are compared with the input's own
// positions (KG: consensus definition, the per-frame centroid of the input, in percent;
// maximum: the largest vertex distance over the input's bounding-box diagonal). The rate
// control's figures are analytic, in binary64; the decoder's binary32 evaluation can add a
// few parts per million to them (fuzz/README.md, F6), so the stream is checked against this.
struct MeasuredError {
  double kg = 0;         // percent
  double max_error = 0;  // relative to the bounding-box diagonal
};

struct CoefficientSections {
  std::vector<uint8_t> coarse;             // framed
  std::vector<std::vector<uint8_t>> levels;  // framed, index s-1
  double coded_bits = 0;
  std::map<int32_t, uint64_t> histogram;
  size_t total() const {
    size_t t = coarse.size();
    for (const auto& l : levels) t += l.size();
    return t;
  }
};

// validation.cpp: usable input (no frames, NaN, index out of range, limits of spec A.9).
Status ValidateMesh(const DynamicMesh& m);
// validation.cpp: options that make sense for this mesh.
Status ValidateOptions(const DynamicMesh& mesh, const EncoderOptions& options);

// analysis.cpp: everything that depends on the input alone. `mesh` must outlive *an.
Status Analyze(const DynamicMesh& mesh, const EncoderOptions& options, Analysis* an);

// basis_quantization.cpp: quantizes mean and basis (spec A.5) for K vectors and step, and
// fits the coefficients to the decoded basis. False when the coefficients overflow.
bool RunTrial(const Analysis& an, uint32_t K, double step, double basis_scale, Trial* t);

// coefficient_sections.cpp: the COARSE and LEVEL sections of trial t for n levels; *q_out
// receives the quantized coefficients (V x K) the decoder rebuilds.
CoefficientSections EncodeCoefficients(const Analysis& an, const Trial& t, uint32_t n, double offset,
                                       bool want_histogram, std::vector<int32_t>* q_out);

// error_measure.cpp
MeasuredError MeasureDecoded(const DynamicMesh& mesh, const Trial& t, const std::vector<int32_t>& q,
                             const std::vector<double>& weights);
// Maximum vertex error of the decoded result (absolute), by reconstruction.
double MaxError(const Analysis& an, const Trial& t, const std::vector<int32_t>& q);
// (x - q)^T G (x - q) step^2 summed over the vertices: the quantization error's energy.
double QuantizationError(const Trial& t, const std::vector<int32_t>& q);

// rate_control.cpp: the trial, level count and coded coefficients the options ask for, with
// the error measured on the decoder's positions.
Status RateControl(const DynamicMesh& mesh, const EncoderOptions& options, const Analysis& an, Trial* best,
                   uint32_t* levels, CoefficientSections* cs, std::vector<int32_t>* q, MeasuredError* measured);

}  // namespace internal
}  // namespace morphpack
