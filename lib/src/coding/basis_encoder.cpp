#include "coding/basis_encoder.h"

#include <cmath>
#include <cstdlib>

#include "bitstream/section_encoder.h"
#include "entropy/range_encoder.h"
#include "entropy/static_encoder.h"

namespace morphpack {

uint8_t ChooseBasisOrder(const int32_t* values, uint32_t frame_count) {
  uint8_t best = 0;
  double best_cost = 0;
  for (uint8_t order = 0; order <= 2; ++order) {
    double cost = 0;
    for (int a = 0; a < 3; ++a) {
      const int32_t* axis = values + size_t(a) * frame_count;
      for (uint32_t f = 0; f < frame_count; ++f) {
        cost += std::log2(1.0 + std::fabs(double(axis[f] - BasisPredict(axis, f, order))));
      }
    }
    if (order == 0 || cost < best_cost) {
      best = order;
      best_cost = cost;
    }
  }
  return best;
}

std::vector<uint8_t> EncodeBasisPayload(const QuantizedBasis& basis, bool static_tables) {
  ByteWriter w;
  const size_t vectors = size_t(basis.basis_count) + 1;
  for (size_t i = 0; i < vectors; ++i) {
    w.F32(basis.steps[i]);
    w.U8(basis.orders[i]);
  }
  std::vector<uint8_t> coded;
  RangeEncoder enc(&coded);
  std::vector<IntegerContext> ctx(size_t(kBasisClasses) * 4);
  std::vector<StaticSymbol> symbols;
  const uint32_t F = basis.frame_count;
  for (size_t i = 0; i < vectors; ++i) {
    for (int a = 0; a < 3; ++a) {
      const int32_t* axis = basis.values.data() + (i * 3 + size_t(a)) * F;
      int32_t previous = 0;
      for (uint32_t f = 0; f < F; ++f) {
        int32_t r = int32_t(axis[f] - BasisPredict(axis, f, basis.orders[i]));
        const uint32_t c = uint32_t(BasisVectorClass(i)) * 4 + uint32_t(BasisPreviousClass(previous));
        if (static_tables) {
          symbols.push_back({uint32_t(BasisVectorClass(i)), r});
        } else {
          EncodeInteger(&enc, &ctx[c], r);
        }
        previous = r;
      }
    }
  }
  if (static_tables) {
    w.Append(EncodeStatic(symbols, uint32_t(kBasisClasses)));
  } else {
    enc.Finish();
    w.Append(coded);
  }
  return std::move(w.bytes);
}

}  // namespace morphpack
