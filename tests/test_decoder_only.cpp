// A loader's build: this program links morphpack_decoder alone and includes only its public
// headers (morphpack/morphpack.h, morphpack/decoder.hpp): no GoogleTest, no encoder, no
// Eigen. It decodes the committed conformance vectors (spec A.13) through the C API and
// through DecodeContainer and compares them with the vectors' expected coefficients and
// positions, then damages a container and checks that the message names the section and the
// cause. Usage: test_decoder_only DIR (conformance/vectors).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "morphpack/decoder.hpp"
#include "morphpack/morphpack.h"

namespace {

int failures = 0;

void Check(bool ok, const std::string& what) {
  if (!ok) {
    std::fprintf(stderr, "FAIL: %s\n", what.c_str());
    ++failures;
  }
}

std::vector<uint8_t> ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "FAIL: cannot read %s\n", path.c_str());
    std::exit(1);
  }
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

uint32_t U32(const uint8_t* p) {
  return uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24);
}

// CRC-32 (ISO-HDLC) of spec A.2.2, bit by bit: the test re-frames a section it alters so that
// the damage reaches the section's codec instead of its checksum.
uint32_t Crc32(const uint8_t* p, size_t n) {
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int b = 0; b < 8; ++b) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

// Offsets of the sections of a container (spec A.10).
std::vector<size_t> SectionOffsets(const std::vector<uint8_t>& c, std::vector<uint32_t>* sizes) {
  const uint32_t version = U32(&c[4]), T = U32(&c[12]), n = U32(&c[16]);
  size_t at = 20 + 4 * size_t(n) + (version == 1 ? 12 * size_t(T) : 0);
  std::vector<size_t> offsets;
  for (uint32_t i = 0; i < n; ++i) {
    sizes->push_back(U32(&c[20 + 4 * i]));
    offsets.push_back(at);
    at += sizes->back();
  }
  return offsets;
}

double Tolerance(const std::string& json) {
  const char* key = std::strstr(json.c_str(), "\"positionTolerance\":");
  return key ? std::strtod(key + std::strlen("\"positionTolerance\":"), nullptr) : 0.0;
}

void DecodesVector(const std::string& dir, const std::string& name) {
  const std::vector<uint8_t> bytes = ReadFile(dir + "/" + name + ".mpk");
  const std::vector<uint8_t> q_bytes = ReadFile(dir + "/" + name + ".q.bin");
  const std::vector<uint8_t> pos_bytes = ReadFile(dir + "/" + name + ".pos.bin");
  const std::vector<uint8_t> json = ReadFile(dir + "/" + name + ".json");
  const double tol = Tolerance(std::string(json.begin(), json.end()));
  Check(tol > 0, name + ": positionTolerance in the manifest");

  mpk_decoder* d = nullptr;
  char message[256] = "x";
  mpk_result r = mpk_decode_container_message(bytes.data(), bytes.size(), &d, message, sizeof message);
  Check(r == MPK_OK && d != nullptr, name + ": mpk_decode_container_message");
  Check(message[0] == '\0', name + ": no message on success");
  if (d == nullptr) return;
  mpk_info info;
  Check(mpk_decoder_get_info(d, &info) == MPK_OK, name + ": info");
  const size_t V = info.vertex_count, K = info.basis_count, F = info.frame_count;
  std::vector<int32_t> q(V * K);
  Check(mpk_decoder_get_quantized(d, q.data(), q.size()) == MPK_OK, name + ": quantized");
  Check(q_bytes.size() == q.size() * 4 && std::memcmp(q.data(), q_bytes.data(), q_bytes.size()) == 0,
        name + ": coefficients equal NAME.q.bin");
  mpk_decoder_destroy(d);

  // DecodeContainer: the C++ convenience of decoder.hpp, positions of frames 0 and F - 1.
  morphpack::DynamicMesh mesh;
  morphpack::Status st = morphpack::DecodeContainer(bytes, &mesh);
  Check(st.ok(), name + ": DecodeContainer: " + st.message);
  if (!st.ok()) return;
  Check(mesh.vertex_count == V && mesh.frame_count == F, name + ": DecodeContainer sizes");
  Check(pos_bytes.size() == 2 * V * 3 * 4, name + ": NAME.pos.bin holds two frames");
  const uint32_t frames[2] = {0, uint32_t(F - 1)};
  double worst = 0;
  for (int i = 0; i < 2; ++i) {
    for (size_t j = 0; j < V * 3; ++j) {
      float expected;
      std::memcpy(&expected, pos_bytes.data() + (i * V * 3 + j) * 4, 4);
      worst = std::fmax(worst, std::fabs(double(mesh.frame(frames[i])[j]) - double(expected)));
    }
  }
  Check(worst <= tol, name + ": positions within positionTolerance of NAME.pos.bin");
  std::printf("%s: V %zu K %zu F %zu decoded, coefficients exact, positions within %.3g (bound %.3g)\n",
              name.c_str(), V, K, F, worst, tol);
}

// The message of a damaged container names the section (position and name) and the cause,
// and the C++ DecodeContainer carries it.
void ReportsTheSection(const std::string& dir) {
  const std::vector<uint8_t> good = ReadFile(dir + "/blob-3-levels.mpk");
  std::vector<uint32_t> sizes;
  const std::vector<size_t> at = SectionOffsets(good, &sizes);
  // Stream order: HEADER, BASIS, GROUPING, COARSE, LEVEL 3, LEVEL 2, LEVEL 1.
  Check(sizes.size() == 7, "blob-3-levels has 7 sections");
  if (sizes.size() != 7) return;

  struct Case {
    size_t section;
    bool reframe;  // recompute the CRC so that the codec sees the damage
    const char* expect_prefix;
    const char* expect_cause;
  } cases[] = {
      {5, false, "section 5 (LEVEL 2): ", "CRC-32"},
      {3, true, "section 3 (COARSE): ", ""},
      {2, true, "section 2 (GROUPING): ", ""},
  };
  for (const Case& c : cases) {
    std::vector<uint8_t> bad = good;
    const size_t begin = at[c.section], size = sizes[c.section];
    // Every payload byte past the first two of the payload inverted: no coder accepts it.
    for (size_t i = begin + 4; i + 4 < begin + size; ++i) bad[i] = uint8_t(~bad[i]);
    if (c.reframe) {
      const uint32_t crc = Crc32(bad.data() + begin, size - 4);
      for (int i = 0; i < 4; ++i) bad[begin + size - 4 + size_t(i)] = uint8_t(crc >> (8 * i));
    }
    mpk_decoder* d = nullptr;
    char message[256];
    const mpk_result r = mpk_decode_container_message(bad.data(), bad.size(), &d, message, sizeof message);
    const std::string m = message;
    Check(r != MPK_OK && d == nullptr, "damaged section " + std::to_string(c.section) + " rejected");
    Check(m.compare(0, std::strlen(c.expect_prefix), c.expect_prefix) == 0 &&
              m.size() > std::strlen(c.expect_prefix) + 8 && m.find(c.expect_cause) != std::string::npos,
          "message names the section and the cause: \"" + m + "\"");
    // The earlier entry point gives the same result code.
    mpk_decoder* d2 = nullptr;
    Check(mpk_decode_container(bad.data(), bad.size(), &d2) == r && d2 == nullptr, "mpk_decode_container agrees");
    morphpack::DynamicMesh mesh;
    const morphpack::Status st = morphpack::DecodeContainer(bad, &mesh);
    Check(!st.ok() && st.message.find(c.expect_prefix) != std::string::npos,
          "DecodeContainer's message carries it: \"" + st.message + "\"");
    std::printf("damaged section %zu: %s (%s)\n", c.section, mpk_result_name(r), m.c_str());
  }
  // A short buffer: the message is cut and still terminated.
  std::vector<uint8_t> bad = good;
  bad[at[5] + 10] ^= 0xFF;
  char tiny[8];
  mpk_decoder* d = nullptr;
  mpk_decode_container_message(bad.data(), bad.size(), &d, tiny, sizeof tiny);
  Check(std::strlen(tiny) == sizeof tiny - 1 && std::strncmp(tiny, "section", 7) == 0, "message cut to its buffer");
  // A container field, not a section.
  bad = good;
  bad[4] = 9;  // version
  char message[256];
  Check(mpk_decode_container_message(bad.data(), bad.size(), &d, message, sizeof message) == MPK_ERROR_VERSION &&
            std::strstr(message, "version 9") != nullptr,
        std::string("container version named: \"") + message + "\"");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: test_decoder_only conformance/vectors\n");
    return 2;
  }
  const std::string dir = argv[1];
  for (const char* name : {"blob-3-levels", "blob-3-levels-connectivity", "blob-3-levels-static"}) {
    DecodesVector(dir, name);
  }
  ReportsTheSection(dir);
  if (failures) std::fprintf(stderr, "%d failure(s)\n", failures);
  return failures ? 1 : 0;
}
