// make_fuzz_hostile OUTDIR [D]: writes containers built to cost the decoder time rather than
// bytes (findings F1, F2 of fuzz/README.md), with valid framing and CRCs so that they reach
// the replay and the traversal:
//   hub-disc-D.mpk      a disc around one hub vertex of degree D (ring r_i = i, outer ring
//                       D + i, hub 2D): every ring vertex is a removal candidate whose link
//                       holds the hub, and the GROUPING section (4 KiB of zeros: millions of
//                       "keep" decisions) makes the replay evaluate all of them. F1.
//   hub-pendant-D.mpk   a strip of 2(D+1) vertices plus one hub with D triangles (hub, t_i,
//                       y_i) to pendant vertices y_i, no levels: the coarse traversal
//                       re-evaluates the undecoded hub each time a strip vertex is decoded. F2.
//   book-D.mpk          D triangles (h1, h2, p_i) on one edge (a "book" of D pages), no levels:
//                       decoding a page touches every page across the shared edge, and each
//                       page's gate scans the edge's D triangles. F2.
// All are rejected in the end (level count / truncated COARSE); what matters is the time
// spent before.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bitstream/section_encoder.h"

using namespace morphpack;

namespace {

std::vector<uint8_t> Container(const StreamHeader& h, const std::vector<uint32_t>& tri, size_t grouping_bytes) {
  std::vector<std::vector<uint8_t>> secs;
  secs.push_back(WriteHeaderSection(h));
  ByteWriter b;  // BASIS: steps 1.0, order 0, then an all-zero range-coded part (values 0)
  for (uint32_t i = 0; i < h.basis_count + 1; ++i) {
    b.F32(1.0f);
    b.U8(0);
  }
  for (int i = 0; i < 5; ++i) b.U8(0);
  secs.push_back(FrameSection(kSectionBasis, 0, b.bytes));
  secs.push_back(FrameSection(kSectionGrouping, 0, std::vector<uint8_t>(grouping_bytes, 0)));
  secs.push_back(FrameSection(kSectionCoarse, 0, std::vector<uint8_t>(5, 0)));
  for (uint32_t s = h.level_count; s >= 1; --s) secs.push_back(FrameSection(kSectionLevel, uint8_t(s), std::vector<uint8_t>(5, 0)));
  ByteWriter w;
  for (char c : {'M', 'P', 'K', 'C'}) w.U8(uint8_t(c));
  w.U32(1);
  w.U32(h.vertex_count);
  w.U32(h.triangle_count);
  w.U32(uint32_t(secs.size()));
  for (const auto& s : secs) w.U32(uint32_t(s.size()));
  for (uint32_t i : tri) w.U32(i);
  for (const auto& s : secs) w.Append(s);
  return w.bytes;
}

void Write(const std::string& path, const std::vector<uint8_t>& bytes) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size()) {
    std::fprintf(stderr, "make_fuzz_hostile: cannot write %s\n", path.c_str());
    std::exit(1);
  }
  std::fclose(f);
  std::printf("%s (%zu bytes)\n", path.c_str(), bytes.size());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: make_fuzz_hostile OUTDIR [D_DISC [D_PENDANT [D_BOOK]]]\n");
    return 2;
  }
  const std::string out = argv[1];
  const uint32_t d_disc = argc > 2 ? uint32_t(std::atoi(argv[2])) : 2000;
  const uint32_t d_pendant = argc > 3 ? uint32_t(std::atoi(argv[3])) : 20000;
  const uint32_t d_book = argc > 4 ? uint32_t(std::atoi(argv[4])) : 2000;
  {
    const uint32_t D = d_disc, H = 2 * D;
    std::vector<uint32_t> tri;
    for (uint32_t i = 0; i < D; ++i) {
      const uint32_t r = i, rn = (i + 1) % D, s = D + i, sn = D + (i + 1) % D;
      tri.insert(tri.end(), {H, r, rn, r, s, sn, r, sn, rn});
    }
    StreamHeader h;
    h.vertex_count = 2 * D + 1;
    h.triangle_count = uint32_t(tri.size() / 3);
    h.frame_count = 1;
    h.basis_count = 1;
    h.level_count = 1;
    h.step = 1.0f;
    h.level_vertex_counts = {1};
    Write(out + "/hub-disc-" + std::to_string(D) + ".mpk", Container(h, tri, 4096));
  }
  {
    const uint32_t D = d_pendant, H = 3 * D + 2;
    std::vector<uint32_t> tri;
    for (uint32_t i = 0; i < D; ++i) {
      const uint32_t t = i, tn = i + 1, b = D + 1 + i, bn = D + 2 + i;
      tri.insert(tri.end(), {t, b, bn, t, bn, tn});
    }
    for (uint32_t i = 0; i < D; ++i) tri.insert(tri.end(), {H, i, 2 * D + 2 + i});
    StreamHeader h;
    h.vertex_count = 3 * D + 3;
    h.triangle_count = uint32_t(tri.size() / 3);
    h.frame_count = 1;
    h.basis_count = 1;
    h.level_count = 0;
    h.step = 1.0f;
    Write(out + "/hub-pendant-" + std::to_string(D) + ".mpk", Container(h, tri, 5));
  }
  {
    const uint32_t D = d_book;
    std::vector<uint32_t> tri;
    for (uint32_t i = 0; i < D; ++i) tri.insert(tri.end(), {0, 1, 2 + i});
    StreamHeader h;
    h.vertex_count = D + 2;
    h.triangle_count = D;
    h.frame_count = 1;
    h.basis_count = 1;
    h.level_count = 0;
    h.step = 1.0f;
    Write(out + "/book-" + std::to_string(D) + ".mpk", Container(h, tri, 5));
  }
  return 0;
}
