// fuzz_sections: the fuzzer's bytes replace the payload of one section of a valid stream,
// re-framed with a correct CRC-32 (FrameSection), so that mutations reach the inner decoders
// (basis, grouping replay, coarse traversal, level refinement) instead of the checksum.
//
// Input: byte 0 selects the section (bits 0-2, modulo the stream's section count), the seed
// stream (bits 3-4), with bit 5 set, hands the rest unframed to the decoder as the whole
// section (to fuzz the framing itself), and with bit 6 set takes the seed stream's variant
// with a CONNECTIVITY section (bitstream 1.1, spec A.15: the triangle list in the stream,
// section 1; the decoder is then created without triangles), and with bit 7 set the variant
// with static-table coding (bitstream 1.2, spec A.16). The rest is the payload.
//
// Beyond "no crash", it checks the C API's contract that a failed section leaves the decoder
// as it was: when the mutated section is rejected, the original section must then be accepted,
// and a stream completed that way must decode to exactly the original coefficients.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "bitstream/section_encoder.h"
#include "fuzz_query.h"
#include "morphpack/morphpack.h"
#include "seed_streams.h"

namespace {

struct Reference {
  morphpack_fuzz::SeedStream seed;
  std::vector<int32_t> quantized;  // the decoded coefficients of the unaltered stream
};

// The triangle list mpk_decoder_create takes: none when the stream carries its own.
bool InStream(const morphpack_fuzz::SeedStream& s) {
  return s.encoded.sections.size() > 1 && s.encoded.sections[1].kind == morphpack::SectionKind::kConnectivity;
}

const Reference& GetReference(int i, bool connectivity, bool static_tables) {
  static std::unique_ptr<Reference> refs[2][2][morphpack_fuzz::kSeedStreamCount];
  std::unique_ptr<Reference>& slot = refs[connectivity ? 1 : 0][static_tables ? 1 : 0][i];
  if (!slot) {
    auto r = std::make_unique<Reference>();
    r->seed = morphpack_fuzz::MakeSeedStream(i, connectivity, static_tables);
    morphpack_fuzz::Check(InStream(r->seed) == connectivity);
    const auto& secs = r->seed.encoded.sections;
    const std::vector<uint32_t> none;
    const auto& tris = connectivity ? none : r->seed.mesh.triangles;
    mpk_decoder* d = nullptr;
    morphpack_fuzz::Check(mpk_decoder_create(secs[0].bytes.data(), secs[0].bytes.size(), tris.data(),
                                             tris.size(), &d) == MPK_OK);
    for (size_t s = 1; s < secs.size(); ++s) {
      morphpack_fuzz::Check(mpk_decoder_add_section(d, secs[s].bytes.data(), secs[s].bytes.size()) == MPK_OK);
    }
    mpk_info info{};
    mpk_decoder_get_info(d, &info);
    r->quantized.resize(size_t(info.vertex_count) * info.basis_count + 1);
    morphpack_fuzz::Check(mpk_decoder_get_quantized(d, r->quantized.data(), r->quantized.size()) == MPK_OK);
    r->quantized.resize(size_t(info.vertex_count) * info.basis_count);
    if (connectivity) {
      // The CONNECTIVITY section gives back exactly the encoder's triangles.
      std::vector<uint32_t> idx(tris.size() + r->seed.encoded.triangles.size());
      size_t count = 0;
      morphpack_fuzz::Check(mpk_decoder_get_indices(d, idx.data(), idx.size() / 3, &count) == MPK_OK);
      idx.resize(count * 3);
      morphpack_fuzz::Check(idx == r->seed.encoded.triangles);
    }
    mpk_decoder_destroy(d);
    slot = std::move(r);
  }
  return *slot;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const uint8_t selector = data[0];
  const bool connectivity = (selector & 0x40) != 0;
  const bool static_tables = (selector & 0x80) != 0;
  const Reference& ref = GetReference((selector >> 3) & 3, connectivity, static_tables);
  const auto& secs = ref.seed.encoded.sections;
  static const std::vector<uint32_t> kNone;
  const auto& tris = connectivity ? kNone : ref.seed.mesh.triangles;
  const size_t which = (selector & 7) % secs.size();
  const bool raw = (selector & 0x20) != 0;

  std::vector<uint8_t> mutated;
  if (raw) {
    mutated.assign(data + 1, data + size);
  } else {
    const std::vector<uint8_t>& orig = secs[which].bytes;
    mutated = morphpack::FrameSection(orig[0], orig[1], std::vector<uint8_t>(data + 1, data + size));
  }
  // A null pointer with size 0 is a valid "empty section" argument; keep a real pointer.
  const uint8_t* mp = mutated.empty() ? data : mutated.data();

  mpk_decoder* d = nullptr;
  if (which == 0) {
    mpk_result r = mpk_decoder_create(mp, mutated.size(), tris.data(), tris.size(), &d);
    if (r != MPK_OK) {
      morphpack_fuzz::Check(d == nullptr);
      return 0;
    }
  } else {
    morphpack_fuzz::Check(mpk_decoder_create(secs[0].bytes.data(), secs[0].bytes.size(), tris.data(),
                                             tris.size(), &d) == MPK_OK);
  }
  bool all_original = true;  // every section now in the decoder is the original one
  bool failed = false;       // a section (after the mutated one) was rejected
  for (size_t s = 1; s < secs.size() && !failed; ++s) {
    if (s == which) {
      mpk_result r = mpk_decoder_add_section(d, mp, mutated.size());
      if (r == MPK_OK) {
        all_original = mutated == secs[s].bytes;
      } else {
        // Rejected: the decoder must be as it was, so the original section fits.
        morphpack_fuzz::QueryAll(d);
        morphpack_fuzz::Check(mpk_decoder_add_section(d, secs[s].bytes.data(), secs[s].bytes.size()) == MPK_OK);
      }
      continue;
    }
    if (mpk_decoder_add_section(d, secs[s].bytes.data(), secs[s].bytes.size()) != MPK_OK) {
      // Only possible after an accepted, altered section (or an altered header).
      morphpack_fuzz::Check(!all_original || which == 0);
      failed = true;
    }
  }
  morphpack_fuzz::QueryAll(d);
  if (all_original && which != 0 && !failed) {
    std::vector<int32_t> q(ref.quantized.size() + 1);
    morphpack_fuzz::Check(mpk_decoder_get_quantized(d, q.data(), q.size()) == MPK_OK);
    morphpack_fuzz::Check(std::memcmp(q.data(), ref.quantized.data(), ref.quantized.size() * sizeof(int32_t)) == 0);
  }
  // Adding anything after the last section is an error, never a crash.
  mpk_info info{};
  mpk_decoder_get_info(d, &info);
  const bool complete = mpk_decoder_sections_done(d) == 4 + info.has_connectivity + info.level_count;
  mpk_result extra = mpk_decoder_add_section(d, mp, mutated.size());
  if (complete) morphpack_fuzz::Check(extra != MPK_OK);
  mpk_decoder_destroy(d);
  return 0;
}
