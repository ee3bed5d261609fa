// The residuals of one COARSE or LEVEL payload, decoder side: range-coded with the adaptive
// contexts (spec A.4, A.8.4), or static tables (A.16) when the HEADER's flag bit 1 says so.
// coarse_decoder.cpp and level_decoder.cpp read their vertices through this, so neither
// cares which coding it is.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "coding/coefficient_model.h"
#include "entropy/range_decoder.h"
#include "entropy/static_decoder.h"
#include "morphpack/morphpack.h"

namespace morphpack {

class ResidualReader {
 public:
  ResidualReader(bool is_static, const uint8_t* data, size_t size)
      : static_(is_static), range_(data, is_static ? 0 : size), data_(data), size_(size) {}
  // Static tables only: reads their tables (A.16.1, A.16.2); MPK_OK or a failure with `why`.
  int Init(std::string* why) {
    return static_ ? tables_.Init(data_, size_, CoefficientModel::kStaticContexts, why) : MPK_OK;
  }
  bool Read(CoefficientModel* model, int kind, int32_t* r, const int32_t* const* refs, int n) {
    return static_ ? model->DecodeStatic(&tables_, r, refs, n) : model->Decode(&range_, kind, r, refs, n);
  }
  // After a failed Read: its result code and words.
  int Error(std::string* why) const {
    if (static_) return tables_.Error(why);
    *why = "residuals end early or are corrupt";
    return range_.Truncated() ? MPK_ERROR_TRUNCATED : MPK_ERROR_CORRUPT;
  }
  // The end-of-section rule (A.4-4, or A.16-6 and A.16-7).
  int Finish(std::string* why) const {
    if (static_) return tables_.Finish(why);
    if (range_.AtExactEnd()) return MPK_OK;
    *why = range_.Failed() ? "range-coded data ends early or is corrupt" : "bytes left after the last vertex";
    return range_.Truncated() ? MPK_ERROR_TRUNCATED : (range_.Corrupt() ? MPK_ERROR_CORRUPT : MPK_ERROR_TRAILING);
  }

 private:
  bool static_;
  RangeDecoder range_;
  StaticDecoder tables_;
  const uint8_t* data_;
  size_t size_;
};

}  // namespace morphpack
