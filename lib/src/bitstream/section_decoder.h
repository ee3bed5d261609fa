// Reading the bitstream's bytes (spec A.2, A.3): little-endian fields, one section's framing
// and CRC-32, the HEADER section with its range checks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "bitstream/format.h"

namespace morphpack {

class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  bool U8(uint8_t* v);
  bool U16(uint16_t* v);
  bool U32(uint32_t* v);
  bool F32(float* v);
  size_t Remaining() const { return size_ - pos_; }
  size_t Position() const { return pos_; }
  const uint8_t* Current() const { return data_ + pos_; }
  bool Skip(size_t n) {
    if (n > Remaining()) return false;
    pos_ += n;
    return true;
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

// Checks framing and CRC. Returns 0 or a negative mpk_result code; message gets details.
int ParseSection(const uint8_t* data, size_t size, SectionView* out, std::string* message);

// Parses and range-checks a HEADER section (framing included).
int ReadHeaderSection(const uint8_t* data, size_t size, StreamHeader* h, std::string* message);

}  // namespace morphpack
