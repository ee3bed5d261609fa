#include "coding/basis_decoder.h"

#include <cmath>
#include <cstdlib>
#include <limits>

#include "bitstream/section_decoder.h"
#include "entropy/range_decoder.h"
#include "entropy/static_decoder.h"
#include "morphpack/morphpack.h"

namespace morphpack {

namespace {

// The values part in static-table form (spec A.16.4): the loop of A.5.2 with the integers
// from a StaticDecoder, one context per vector class (7).
int DecodeStaticValues(const uint8_t* data, size_t size, QuantizedBasis* basis, std::string* message) {
  const size_t vectors = size_t(basis->basis_count) + 1;
  const uint32_t F = basis->frame_count;
  StaticDecoder dec;
  std::string why;
  int r0 = dec.Init(data, size, uint32_t(kBasisClasses), &why);
  if (r0 != MPK_OK) {
    *message = "BASIS: " + why;
    return r0;
  }
  for (size_t i = 0; i < vectors; ++i) {
    const uint32_t vclass = uint32_t(BasisVectorClass(i));
    const uint8_t order = basis->orders[i];
    for (int a = 0; a < 3; ++a) {
      int32_t* axis = basis->values.data() + (i * 3 + size_t(a)) * F;
      // The axis in two passes, as CoefficientModel::DecodeStatic: the F tokens (one context
      // for the whole vector, A.16.5), then their values, then the predictor.
      StaticDecoder::Cursor cur = dec.cursor();
      for (uint32_t f = 0; f < F; ++f) axis[f] = int32_t(dec.Token(&cur, vclass));
      for (uint32_t f = 0; f < F; ++f) axis[f] = StaticDecoder::Value(&cur, uint32_t(axis[f]));
      dec.set_cursor(cur);
      if (StaticDecoder::Failed(cur)) {
        const int e = dec.Error(&why);
        *message = "BASIS: " + why + " (vector " + std::to_string(i) + ")";
        return e;
      }
      for (uint32_t f = 0; f < F; ++f) {
        const int64_t q = BasisPredict(axis, f, order) + axis[f];
        if (q > kMaxBasisQuantized || q < -kMaxBasisQuantized) {
          *message = "BASIS: quantized value out of range in vector " + std::to_string(i);
          return MPK_ERROR_CORRUPT;
        }
        axis[f] = int32_t(q);
      }
    }
  }
  const int e = dec.Finish(&why);
  if (e != MPK_OK) *message = "BASIS: " + why;
  return e;
}

}  // namespace

int DecodeBasisPayload(const uint8_t* data, size_t size, QuantizedBasis* basis, std::string* message,
                       bool static_tables) {
  const size_t vectors = size_t(basis->basis_count) + 1;
  const uint32_t F = basis->frame_count;
  ByteReader in(data, size);
  // Declared sizes against bytes present (spec A.9): 5 bytes per vector before anything is
  // allocated for its values.
  if (in.Remaining() < vectors * 5) {
    *message = "BASIS: " + std::to_string(size) + " bytes cannot hold the steps of " +
               std::to_string(vectors) + " vectors";
    return MPK_ERROR_TRUNCATED;
  }
  basis->steps.resize(vectors);
  basis->orders.resize(vectors);
  for (size_t i = 0; i < vectors; ++i) {
    in.F32(&basis->steps[i]);
    in.U8(&basis->orders[i]);
    if (!(std::isfinite(basis->steps[i]) && basis->steps[i] > 0.0f) || basis->orders[i] > 2) {
      *message = "BASIS: vector " + std::to_string(i) + " has an invalid step or predictor order";
      return MPK_ERROR_CORRUPT;
    }
  }
  basis->values.assign(vectors * 3 * F, 0);
  if (static_tables) return DecodeStaticValues(in.Current(), in.Remaining(), basis, message);
  RangeDecoder dec(in.Current(), in.Remaining());
  std::vector<IntegerContext> ctx(size_t(kBasisClasses) * 4);
  for (size_t i = 0; i < vectors; ++i) {
    IntegerContext* const vctx = &ctx[size_t(BasisVectorClass(i)) * 4];
    const uint8_t order = basis->orders[i];
    for (int a = 0; a < 3; ++a) {
      int32_t* axis = basis->values.data() + (i * 3 + size_t(a)) * F;
      // A local copy of the decoder for the axis, as in CoefficientModel::Decode: its state
      // stays in registers across the F values.
      RangeDecoder local = dec;
      int32_t previous = 0;
      int result = MPK_OK;
      for (uint32_t f = 0; f < F; ++f) {
        int32_t r;
        if (!DecodeInteger(&local, &vctx[BasisPreviousClass(previous)], &r)) {
          *message = "BASIS: range-coded data ends early or is corrupt (vector " + std::to_string(i) + ")";
          result = local.Truncated() ? MPK_ERROR_TRUNCATED : MPK_ERROR_CORRUPT;
          break;
        }
        const int64_t q = BasisPredict(axis, f, order) + r;
        if (q > kMaxBasisQuantized || q < -kMaxBasisQuantized) {
          *message = "BASIS: quantized value out of range in vector " + std::to_string(i);
          result = MPK_ERROR_CORRUPT;
          break;
        }
        axis[f] = int32_t(q);
        previous = r;
      }
      dec = local;
      if (result != MPK_OK) return result;
    }
  }
  if (!dec.AtExactEnd()) {
    *message = dec.Failed() ? "BASIS: range-coded data ends early or is corrupt" : "BASIS: bytes left after the last value";
    return dec.Truncated() ? MPK_ERROR_TRUNCATED : (dec.Corrupt() ? MPK_ERROR_CORRUPT : MPK_ERROR_TRAILING);
  }
  return MPK_OK;
}

void DequantizeBasis(const QuantizedBasis& basis, std::vector<float>* mean, std::vector<float>* vectors) {
  const size_t n = size_t(basis.frame_count) * 3;
  mean->resize(n);
  vectors->resize(n * basis.basis_count);
  // A product beyond the float range becomes infinity (not undefined behaviour) and the
  // decoder rejects it.
  auto to_float = [](double x) {
    constexpr double kMax = double(std::numeric_limits<float>::max());
    if (x > kMax) return std::numeric_limits<float>::infinity();
    if (x < -kMax) return -std::numeric_limits<float>::infinity();
    return float(x);
  };
  for (size_t j = 0; j < n; ++j) (*mean)[j] = to_float(double(basis.values[j]) * double(basis.steps[0]));
  for (size_t k = 0; k < basis.basis_count; ++k) {
    const double s = basis.steps[k + 1];
    const int32_t* q = basis.values.data() + (k + 1) * n;
    float* out = vectors->data() + k * n;
    for (size_t j = 0; j < n; ++j) out[j] = to_float(double(q[j]) * s);
  }
}

}  // namespace morphpack
