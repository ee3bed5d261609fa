// The bitstream's shared vocabulary (spec A.2, A.3): versions, section types, HEADER flags
// and fields, section framing sizes and the decoder's limits (A.9). The reading half is
// section_decoder.h, the writing half section_encoder.h.
#pragma once

#include <cstddef>
#include <cstdint>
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

// A section: [type u8][index u8][payload][crc32 u32 of all preceding bytes] (spec A.2.2).
constexpr size_t kSectionFramingBytes = 6;

struct SectionView {
  uint8_t type = 0;
  uint8_t index = 0;
  const uint8_t* payload = nullptr;
  size_t payload_size = 0;
};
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

// The HEADER payload starts with this magic (spec A.3).
constexpr uint8_t kStreamMagic[4] = {'M', 'P', 'K', 0x1A};
// Bytes of a framed HEADER section with n levels (spec A.3): 28 fixed payload bytes, one
// u32 per level, the framing.
constexpr size_t HeaderSectionSize(uint32_t level_count) { return kSectionFramingBytes + 28 + 4 * size_t(level_count); }

}  // namespace morphpack
