// Byte-level layout shared by encoder and decoder (spec A.2, A.3): little-endian fields,
// section framing with a CRC-32 trailer, the HEADER section and the decoder's limits.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace morphpack {

constexpr uint8_t kVersionMajor = 1;
constexpr uint8_t kVersionMinor = 0;

enum SectionType : uint8_t {
  kSectionHeader = 1,
  kSectionBasis = 2,
  kSectionGrouping = 3,
  kSectionCoarse = 4,
  kSectionLevel = 5,
  kSectionConnectivity = 6,  // version 1.1: the triangle list (spec A.15)
};

// HEADER flags (spec A.3). Bit 0, version 1.1: a CONNECTIVITY section follows the HEADER and
// carries the triangle list, so the carrier stores none.
constexpr uint16_t kFlagConnectivity = 1;
// Bit 1, version 1.2: BASIS values and COARSE/LEVEL residuals are coded with static tables
// and rANS (spec A.16) instead of the adaptive range coder.
constexpr uint16_t kFlagStaticTables = 2;
constexpr uint16_t kKnownFlags = kFlagConnectivity | kFlagStaticTables;
// versionMinor a writer puts in a HEADER with the given flags: the lowest version that has
// every feature used, so that 1.0 and 1.1 streams stay byte for byte what they were.
inline uint8_t MinorVersionFor(uint16_t flags) {
  return (flags & kFlagStaticTables) ? 2 : ((flags & kFlagConnectivity) ? 1 : 0);
}

// Decoder limits (spec A.9). A stream over any of them is rejected before allocation.
constexpr uint32_t kMaxVertices = 1u << 24;
constexpr uint32_t kMaxTriangles = 1u << 25;
constexpr uint32_t kMaxFrames = 1u << 16;
constexpr uint32_t kMaxBasis = 1024;
constexpr uint64_t kMaxBasisValues = 1ull << 24;        // K * 3F
constexpr uint64_t kMaxCoefficients = 1ull << 28;       // V * K
constexpr uint32_t kMaxLevels = 32;
constexpr uint32_t kMaxRemovableDegree = 32;            // spec A.6.1
constexpr int32_t kMaxQuantized = 1 << 24;              // |q| bound, spec A.8

class ByteWriter {
 public:
  std::vector<uint8_t> bytes;
  void U8(uint8_t v) { bytes.push_back(v); }
  void U16(uint16_t v) { for (int i = 0; i < 2; ++i) bytes.push_back(uint8_t(v >> (8 * i))); }
  void U32(uint32_t v) { for (int i = 0; i < 4; ++i) bytes.push_back(uint8_t(v >> (8 * i))); }
  void F32(float v);
  void Append(const std::vector<uint8_t>& b) { bytes.insert(bytes.end(), b.begin(), b.end()); }
};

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

// A section: [type u8][index u8][payload][crc32 u32 of all preceding bytes] (spec A.2.2).
std::vector<uint8_t> FrameSection(uint8_t type, uint8_t index, const std::vector<uint8_t>& payload);

struct SectionView {
  uint8_t type = 0;
  uint8_t index = 0;
  const uint8_t* payload = nullptr;
  size_t payload_size = 0;
};
// Checks framing and CRC. Returns 0 or a negative mpk_result code; message gets details.
int ParseSection(const uint8_t* data, size_t size, SectionView* out, std::string* message);

// HEADER section payload (spec A.3).
struct StreamHeader {
  uint8_t version_major = kVersionMajor;
  uint8_t version_minor = kVersionMinor;
  uint16_t flags = 0;  // kFlagConnectivity or 0
  uint32_t vertex_count = 0;
  uint32_t triangle_count = 0;
  uint32_t frame_count = 0;
  uint32_t basis_count = 0;
  uint32_t level_count = 0;
  float step = 0.0f;
  std::vector<uint32_t> level_vertex_counts;  // vertices removed at step 1..n
  bool has_connectivity() const { return (flags & kFlagConnectivity) != 0; }
  bool has_static_tables() const { return (flags & kFlagStaticTables) != 0; }
  // Sections of a complete stream: HEADER, [CONNECTIVITY], BASIS, GROUPING, COARSE, n LEVEL.
  uint32_t section_count() const { return 4 + (has_connectivity() ? 1 : 0) + level_count; }
};

std::vector<uint8_t> WriteHeaderSection(const StreamHeader& h);
// Parses and range-checks a HEADER section (framing included).
int ReadHeaderSection(const uint8_t* data, size_t size, StreamHeader* h, std::string* message);

}  // namespace morphpack
