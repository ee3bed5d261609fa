#include "entropy/range_decoder.h"

namespace morphpack {

RangeDecoder::RangeDecoder(const uint8_t* data, size_t size) : data_(data), size_(size) {
  if (Next() != 0) corrupt_ = true;
  for (int i = 0; i < 4; ++i) code_ = (code_ << 8) | Next();
  if (code_ == 0xFFFFFFFFu) corrupt_ = true;
}

}  // namespace morphpack
