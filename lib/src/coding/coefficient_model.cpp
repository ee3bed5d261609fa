#include "coding/coefficient_model.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>


namespace morphpack {

std::vector<uint8_t> CoefficientClasses(const std::vector<float>& basis_steps) {
  // basis_steps[0] is the mean's step; vector k has step basis_steps[k + 1].
  std::vector<uint8_t> classes;
  if (basis_steps.size() < 2) return classes;
  const double s0 = basis_steps[1];
  for (size_t k = 1; k < basis_steps.size(); ++k) {
    // Energy ratio = (s_k / s_0)^2, computed with correctly rounded double operations so
    // that every decoder gets the same class; frexp gives floor(log2(ratio)) + 1.
    double ratio = (double(basis_steps[k]) * double(basis_steps[k])) / (s0 * s0);
    int e = 0;
    std::frexp(ratio, &e);
    int c = (e - 1) / 2;  // a factor of 4 in energy per class
    if (e < 1) c = 0;
    if (c > CoefficientModel::kBuckets - 1) c = CoefficientModel::kBuckets - 1;
    classes.push_back(uint8_t(c));
  }
  return classes;
}

CoefficientModel::CoefficientModel(const std::vector<uint8_t>& classes)
    : basis_count_(uint32_t(classes.size())), classes_(classes), contexts_(size_t(3) * kBuckets * 4 * 4) {
  class_offset_.reserve(classes.size());
  for (uint8_t c : classes) class_offset_.push_back(uint16_t(c * 16u));
}

}  // namespace morphpack
