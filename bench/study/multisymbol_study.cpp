// Study (bench/study/README.md): an adaptive 16-symbol range coder on a recorded
// (context, residual) stream of a COARSE section, against the bitstream's adaptive binary
// coder (spec A.4.5) on the same stream and contexts. Prints both sizes and the best of 9
// decode times of the entropy decoding alone. Token = min(|r|, 15), escape length as a second
// symbol, sign and escape bits direct. The CDF update (AV1-style, toward per-symbol floors)
// keeps every interval at least 1/32768 wide without a clamp.
//
//   multisymbol_study STREAM [RATE0 RATE1 RATE2]
#include "entropy/range_decoder.h"
#include "entropy/range_encoder.h"
#include <chrono>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>
using namespace morphpack;
using clk = std::chrono::steady_clock;
static int RATE0 = 4, RATE1 = 5, RATE2 = 6;
constexpr int N = 16;
struct Cdf {
  uint16_t c[N + 1];
  uint16_t count = 0;
  Cdf() { for (int i = 0; i <= N; ++i) c[i] = uint16_t((32768 * i) / N); }
  void Update(int s) {
    const int rate = count < 16 ? RATE0 : (count < 64 ? RATE1 : RATE2);
    if (count < 64) ++count;
    int16_t tmp[N];
    for (int i = 0; i < N; ++i) {
      int t = i <= s ? i : 32768 - (N - i);
      int v = c[i];
      v += (t - v) >> rate;   // arithmetic shift, toward target
      tmp[i] = int16_t(v);
    }
    for (int i = 1; i < N; ++i) c[i] = uint16_t(tmp[i]);
  }
};
struct Enc {
  std::vector<uint8_t>* out; uint64_t low = 0; uint32_t range = 0xFFFFFFFFu; uint8_t cache = 0; uint64_t cache_size = 1;
  void ShiftLow() {
    if (uint32_t(low) < 0xFF000000u || (low >> 32) != 0) {
      uint8_t carry = uint8_t(low >> 32); uint8_t temp = cache;
      do { out->push_back(uint8_t(temp + carry)); temp = 0xFF; } while (--cache_size != 0);
      cache = uint8_t(uint32_t(low) >> 24);
    }
    cache_size++; low = (low & 0x00FFFFFFu) << 8;
  }
  void Sym(Cdf& m, int s) {
    uint32_t r = range >> 15;
    uint32_t lo = r * m.c[s];
    uint32_t hi = s == N - 1 ? range : r * m.c[s + 1];
    low += lo; range = hi - lo;
    while (range < (1u << 24)) { range <<= 8; ShiftLow(); }
    m.Update(s);
  }
  void Direct(uint32_t v, int n) {
    for (int i = n - 1; i >= 0; --i) { range >>= 1; if ((v >> i) & 1) low += range; while (range < (1u << 24)) { range <<= 8; ShiftLow(); } }
  }
  void Finish() { for (int i = 0; i < 5; ++i) ShiftLow(); }
};
struct Dec {
  const uint8_t* p; const uint8_t* end; uint32_t range = 0xFFFFFFFFu, code = 0;
  Dec(const uint8_t* d, size_t n) : p(d), end(d + n) { p++; for (int i = 0; i < 4; ++i) code = (code << 8) | Next(); }
  uint8_t Next() { return p < end ? *p++ : 0; }
  int Sym(Cdf& m) {
    uint32_t r = range >> 15;
    int s = 0;
#ifndef LINEAR_SEARCH
    const uint32_t q = code / r;
    for (int i = 1; i < N; ++i) s += m.c[i] <= q;
#else
    while (s < N - 1 && r * m.c[s + 1] <= code) ++s;
#endif
    uint32_t lo = r * m.c[s];
    uint32_t hi = s == N - 1 ? range : r * m.c[s + 1];
    code -= lo; range = hi - lo;
    while (range < (1u << 24)) { range <<= 8; code = (code << 8) | Next(); }
    m.Update(s);
    return s;
  }
  uint32_t Direct(int n) {
    uint32_t v = 0;
    for (int i = 0; i < n; ++i) { range >>= 1; uint32_t b = code >= range; code -= range & (0u - b); v = (v << 1) | b; while (range < (1u << 24)) { range <<= 8; code = (code << 8) | Next(); } }
    return v;
  }
};
struct Ctx { Cdf tok, esc; };
int main(int argc, char** argv) {
  if (argc > 2) { RATE0 = atoi(argv[2]); RATE1 = atoi(argv[3]); RATE2 = atoi(argv[4]); }
  FILE* f = fopen(argv[1], "rb");
  std::vector<uint16_t> ctx; std::vector<int32_t> val;
  uint16_t c; int32_t v;
  while (fread(&c, 2, 1, f) == 1 && fread(&v, 4, 1, f) == 1) { ctx.push_back(c); val.push_back(v); }
  fclose(f);
  const size_t n = ctx.size();
  // Binary (the project's coder).
  std::vector<uint8_t> bin;
  { RangeEncoder e(&bin); std::vector<IntegerContext> ic(768); for (size_t i = 0; i < n; ++i) EncodeInteger(&e, &ic[ctx[i]], val[i]); e.Finish(); }
  // Multi-symbol.
  std::vector<uint8_t> ms;
  { Enc e; e.out = &ms; std::vector<Ctx> mc(768);
    for (size_t i = 0; i < n; ++i) {
      uint32_t a = uint32_t(val[i] < 0 ? -int64_t(val[i]) : val[i]);
      int t = a < 15 ? int(a) : 15;
      e.Sym(mc[ctx[i]].tok, t);
      if (t == 15) { uint32_t rest = a - 15 + 1; int b = 0; while ((rest >> (b + 1)) != 0) ++b; e.Sym(mc[ctx[i]].esc, b); e.Direct(rest & ((1u << b) - 1), b); }
      if (a) e.Direct(val[i] < 0, 1);
    }
    e.Finish(); }
  std::vector<int32_t> out(n);
  double tb = 1e9, tm = 1e9;
  for (int rep = 0; rep < 9; ++rep) {
    auto t0 = clk::now();
    { RangeDecoder d(bin.data(), bin.size()); std::vector<IntegerContext> ic(768); for (size_t i = 0; i < n; ++i) DecodeInteger(&d, &ic[ctx[i]], &out[i]); }
    auto t1 = clk::now();
    for (size_t i = 0; i < n; ++i) if (out[i] != val[i]) { printf("bin mismatch\n"); return 1; }
    auto t2 = clk::now();
    { Dec d(ms.data(), ms.size()); std::vector<Ctx> mc(768);
      for (size_t i = 0; i < n; ++i) {
        int t = d.Sym(mc[ctx[i]].tok);
        uint32_t a = uint32_t(t);
        if (t == 15) { int b = d.Sym(mc[ctx[i]].esc); uint32_t rest = (1u << b) | d.Direct(b); a = 15 + rest - 1; }
        int32_t x = int32_t(a);
        if (a && d.Direct(1)) x = -x;
        out[i] = x;
      } }
    auto t3 = clk::now();
    for (size_t i = 0; i < n; ++i) if (out[i] != val[i]) { printf("ms mismatch at %zu\n", i); return 1; }
    tb = std::min(tb, std::chrono::duration<double>(t1 - t0).count() * 1e3);
    tm = std::min(tm, std::chrono::duration<double>(t3 - t2).count() * 1e3);
  }
  printf("%s: %zu values; binary %zu bytes %.2f ms; multi-symbol %zu bytes (%+.2f%%) %.2f ms (rates %d %d %d)\n", argv[1], n, bin.size(), tb, ms.size(),
         100.0 * (double(ms.size()) / double(bin.size()) - 1), tm, RATE0, RATE1, RATE2);
}
