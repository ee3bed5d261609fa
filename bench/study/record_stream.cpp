// Study (bench/study/README.md): decodes a .mpk container through the C API, every section,
// nothing else. Linked with a decoder built with record_residuals.patch, it leaves the
// (context, residual) stream in $DUMP.
//
//   DUMP=stream.bin record_stream FILE.mpk
#include "morphpack/morphpack.h"
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>
int main(int argc, char** argv) {
  std::ifstream f(argv[1], std::ios::binary);
  std::vector<unsigned char> b((std::istreambuf_iterator<char>(f)), {});
  uint32_t ver, V, T, C; memcpy(&ver, &b[4], 4); memcpy(&V, &b[8], 4); memcpy(&T, &b[12], 4); memcpy(&C, &b[16], 4);
  std::vector<uint32_t> sz(C); memcpy(sz.data(), &b[20], 4*C);
  size_t off = 20 + 4*C; std::vector<uint32_t> idx(ver == 1 ? 3*T : 0); memcpy(idx.data(), &b[off], idx.size()*4); off += idx.size()*4;
  mpk_decoder* d = nullptr;
  mpk_decoder_create(&b[off], sz[0], idx.empty() ? nullptr : idx.data(), idx.size(), &d); off += sz[0];
  for (uint32_t i = 1; i < C; ++i) { if (mpk_decoder_add_section(d, &b[off], sz[i])) return 1; off += sz[i]; }
  printf("section bytes:");
  for (uint32_t i = 0; i < C; ++i) printf(" %u", sz[i]);
  printf("\n");
  mpk_decoder_destroy(d);
}
