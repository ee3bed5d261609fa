// Study (bench/study/README.md): static-table rANS with two interleaved states and 12-bit
// frequencies on a recorded (context, residual) stream of a COARSE section, against the
// bitstream's adaptive binary coder on the same stream. Token = min(|r|, 15) from the
// context's table; sign and Exp-Golomb escape bits raw; tables estimated at 12 bits per used
// symbol plus 16 per table. Prints sizes and the best of 9 decode times (tokens only).
//
//   rans_study STREAM [MODE]   MODE 0: the 768 contexts, 1: kind x class x nb, 2: class x nb
#include "entropy/range_decoder.h"
#include "entropy/range_encoder.h"
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <vector>
using namespace morphpack;
using clk = std::chrono::steady_clock;
constexpr int N = 16, SCALE = 12;
constexpr uint32_t M = 1u << SCALE, L = 1u << 23;
struct Table { uint16_t freq[N], start[N]; uint8_t lut[M]; };
int main(int argc, char** argv) {
  const int mode = argc > 2 ? atoi(argv[2]) : 0;  // 0: 768 contexts, 1: kind*class*nb (192), 2: class*nb (64)
  FILE* f = fopen(argv[1], "rb");
  std::vector<uint16_t> ctx; std::vector<int32_t> val; uint16_t c; int32_t v;
  while (fread(&c, 2, 1, f) == 1 && fread(&v, 4, 1, f) == 1) { ctx.push_back(c); val.push_back(v); }
  fclose(f);
  const size_t n = ctx.size();
  // context index = kind*256 + class*16 + prev*4 + nb
  auto map = [&](uint16_t x) -> int {
    int kind = x / 256, cls = (x / 16) % 16, nb = x % 4;
    if (mode == 0) return x;
    if (mode == 1) return (kind * 16 + cls) * 4 + nb;
    return cls * 4 + nb;
  };
  std::vector<int> cm(n); int C = 0;
  for (size_t i = 0; i < n; ++i) { cm[i] = map(ctx[i]); C = std::max(C, cm[i] + 1); }
  std::vector<uint8_t> tok(n);
  for (size_t i = 0; i < n; ++i) { uint32_t a = uint32_t(std::abs(val[i])); tok[i] = uint8_t(a < 15 ? a : 15); }
  // Tables.
  std::vector<std::vector<uint32_t>> cnt(C, std::vector<uint32_t>(N, 0));
  for (size_t i = 0; i < n; ++i) cnt[cm[i]][tok[i]]++;
  std::vector<Table> tab(C);
  size_t table_bits = 0;
  for (int k = 0; k < C; ++k) {
    uint64_t tot = 0; for (int s = 0; s < N; ++s) tot += cnt[k][s];
    Table& t = tab[k];
    if (!tot) { for (int s = 0; s < N; ++s) t.freq[s] = s == 0 ? M : 0; }
    else {
      int used = 0, big = 0; uint32_t sum = 0;
      for (int s = 0; s < N; ++s) { t.freq[s] = cnt[k][s] ? std::max<uint32_t>(1, uint32_t(std::llround(double(cnt[k][s]) * M / double(tot)))) : 0; sum += t.freq[s]; if (cnt[k][s]) used++; if (t.freq[s] > t.freq[big]) big = s; }
      t.freq[big] = uint16_t(int(t.freq[big]) + int(M) - int(sum));
      table_bits += 16 + size_t(used) * 12;  // header + 12 bits per used symbol (an estimate)
    }
    uint32_t st = 0; for (int s = 0; s < N; ++s) { t.start[s] = uint16_t(st); for (uint32_t j = 0; j < t.freq[s]; ++j) t.lut[st + j] = uint8_t(s); st += t.freq[s]; }
  }
  // Raw bits: sign and escape (Exp-Golomb of |r| - 15), into a separate bit stream.
  std::vector<uint8_t> raw; uint64_t acc = 0; int accn = 0; size_t rawbits = 0;
  auto put = [&](uint32_t b, int k) { for (int i = k - 1; i >= 0; --i) { acc = (acc << 1) | ((b >> i) & 1); if (++accn == 8) { raw.push_back(uint8_t(acc)); acc = 0; accn = 0; } } rawbits += size_t(k); };
  for (size_t i = 0; i < n; ++i) {
    uint32_t a = uint32_t(std::abs(val[i]));
    if (tok[i] == 15) { uint32_t rest = a - 15 + 1; int b = 0; while ((rest >> (b + 1)) != 0) ++b; put(1u, 1); for (int j = 0; j < b; ++j) put(1, 1); put(0, 1); put(rest & ((1u << b) - 1), b); }
    if (a) put(val[i] < 0, 1);
  }
  // Two interleaved rANS states: symbol i uses state i & 1; encode backwards.
  std::vector<uint8_t> buf; uint32_t x[2] = {L, L};
  for (size_t ii = n; ii-- > 0;) {
    const Table& t = tab[cm[ii]]; uint32_t fr = t.freq[tok[ii]], sta = t.start[tok[ii]]; uint32_t& s = x[ii & 1];
    const uint32_t xmax = ((L >> SCALE) << 8) * fr;
    while (s >= xmax) { buf.push_back(uint8_t(s)); s >>= 8; }
    s = ((s / fr) << SCALE) + (s % fr) + sta;
  }
  for (int j = 1; j >= 0; --j) for (int b = 0; b < 4; ++b) { buf.push_back(uint8_t(x[j] >> 0)); x[j] >>= 8; }
  std::reverse(buf.begin(), buf.end());
  // Binary reference.
  std::vector<uint8_t> bin;
  { RangeEncoder e(&bin); std::vector<IntegerContext> ic(768); for (size_t i = 0; i < n; ++i) EncodeInteger(&e, &ic[ctx[i]], val[i]); e.Finish(); }
  std::vector<uint8_t> out(n);
  double tr = 1e9, tb = 1e9; std::vector<int32_t> outb(n);
  for (int rep = 0; rep < 9; ++rep) {
    auto t0 = clk::now();
    const uint8_t* p = buf.data(); uint32_t s[2];
    for (int j = 0; j < 2; ++j) { s[j] = 0; for (int b = 0; b < 4; ++b) s[j] = (s[j] << 8) | *p++; }
    for (size_t i = 0; i < n; ++i) {
      const Table& t = tab[cm[i]]; uint32_t& st = s[i & 1];
      const uint32_t slot = st & (M - 1); const uint8_t sym = t.lut[slot];
      st = t.freq[sym] * (st >> SCALE) + slot - t.start[sym];
      while (st < L) st = (st << 8) | *p++;
      out[i] = sym;
    }
    auto t1 = clk::now();
    { RangeDecoder d(bin.data(), bin.size()); std::vector<IntegerContext> ic(768); for (size_t i = 0; i < n; ++i) DecodeInteger(&d, &ic[ctx[i]], &outb[i]); }
    auto t2 = clk::now();
    tr = std::min(tr, std::chrono::duration<double>(t1 - t0).count() * 1e3);
    tb = std::min(tb, std::chrono::duration<double>(t2 - t1).count() * 1e3);
  }
  for (size_t i = 0; i < n; ++i) if (out[i] != tok[i]) { printf("rans mismatch %zu\n", i); return 1; }
  const size_t total = buf.size() + (rawbits + 7) / 8 + (table_bits + 7) / 8;
  printf("%s mode %d (%d contexts): binary %zu B %.2f ms | rANS tokens %zu B + raw %zu B + tables ~%zu B = %zu B (%+.1f%%), token decode %.2f ms\n",
         argv[1], mode, C, bin.size(), tb, buf.size(), (rawbits + 7) / 8, (table_bits + 7) / 8, total,
         100.0 * (double(total) / double(bin.size()) - 1), tr);
}
