// morphpack_reference.js: a reference decoder of the EXT_morph_pca_compression bitstream
// (spec/bitstream.md, Appendix A, versions 1.0, 1.1 and 1.2; spec/connectivity.md).
//
// Written from the spec text alone, as a second implementation beside the C++ decoder. It is
// meant to be read next to the spec: every function names the section it implements. It is
// short and plain, not fast (quadratic steps are left where the spec's pseudocode has them).
//
// Exactness with JavaScript numbers (IEEE binary64, exact for integers below 2^53):
// - Range decoder (A.4): range, code are u32 kept as non-negative numbers (>>> 0). The bound
//   (range >>> 12) * p0 is below 2^20 * 2^12 = 2^32; range is shifted left only while it is
//   below 2^24 (A.4.3), so range * 256 < 2^32. code << 8 is taken mod 2^32 as the spec says.
// - Bit models (A.4.2) are u16 in a Uint16Array; their updates never leave [0, 65536).
// - Integers (A.4.5): |value| <= 14 + 2^28 - 1; the direct bits are at most 27.
// - BASIS (A.5.2): |x| <= 2^28, so the order-2 prediction 2 x[f-1] - x[f-2] is below 2^30.
// - Quantized coefficients (A.8.2): |q| <= 2^24. A residual accepted with its vertex is
//   |q - pred| <= 2^24 + 3 * 2^24 = 2^26 (the largest prediction is a parallelogram, A.7.2).
// - PARALLELOGRAM (A.7.2): each term q_a + q_b - q_c is below 3 * 2^24 in magnitude, so S with
//   m terms is below 3 * 2^24 * m, and 2 S + m < 2^53 while m < 2^26. m is the number of gate
//   triangles of one vertex (at most its incident triangles); beyond 2^26 (never met: A.9
//   bounds T by 2^25 at full resolution) the sum is done in BigInt.
// - LEVEL prediction (A.8.3): |a| <= 32 * 2^24 = 2^29, |c| <= 32 * 2^25, so
//   |8 a - 2 alpha c + 4 m| < 2^35. The neighbourhood average na(N_s(u)) sums at most V <= 2^24
//   values of 2^24: below 2^48.
// - Neighbourhood class (A.8.4): the sum of |residual| is only compared with 3 nref, so it is
//   accumulated only until it exceeds 3 nref (no bound needed).
// - floordiv(a, b) is computed as Math.floor(a / b) and then corrected by one step each way
//   with exact products, so it is exact for |a|, |b| * |result| below 2^53.
// - Static tables (A.16): the rANS state x < 2^32, freq * (x >>> 12) + slot - start < 2^32;
//   raw bit fields are at most 28 bits.
// - CRC-32 (A.2.2) in u32 with >>> 0. Connectivity (spec/connectivity.md): indices below 2^24,
//   a + d below 2^24 + 2^28 + 14.
// Floating point: binary32 where the spec rounds to binary32 (Math.fround): the dequantized
// basis (A.5.3, one rounding of an exact binary64 product) and the positions, evaluated as the
// A.13 text describes for the reference decoder (mean + sum_k f32(q) * f32(B * step), in f32).

// ---------------------------------------------------------------------------------------------
// Errors (A.11): every rejection carries the rule id of the spec and the result-code name.

export class MorphpackError extends Error {
  constructor(rule, code, message) {
    super(`${rule} (${code}): ${message}`);
    this.name = 'MorphpackError';
    this.rule = rule;
    this.code = code;
  }
}

const TRUNCATED = 'MPK_ERROR_TRUNCATED', MAGIC = 'MPK_ERROR_MAGIC', VERSION = 'MPK_ERROR_VERSION';
const CHECKSUM = 'MPK_ERROR_CHECKSUM', CORRUPT = 'MPK_ERROR_CORRUPT', TOPOLOGY = 'MPK_ERROR_TOPOLOGY';
const LIMIT = 'MPK_ERROR_LIMIT', TRAILING = 'MPK_ERROR_TRAILING', ORDER = 'MPK_ERROR_ORDER';
const ARGUMENT = 'MPK_ERROR_ARGUMENT';

// Counts of the decoder paths taken (for measuring what the vectors cover; see coverage.mjs).
export const coverage = new Map();
const hit = (path) => coverage.set(path, (coverage.get(path) || 0) + 1);

function fail(rule, code, message) {
  throw new MorphpackError(rule, code, message);
}

// Section types (A.2.1).
export const SECTION = { HEADER: 1, BASIS: 2, GROUPING: 3, COARSE: 4, LEVEL: 5, CONNECTIVITY: 6 };
const SECTION_NAME = ['?', 'HEADER', 'BASIS', 'GROUPING', 'COARSE', 'LEVEL', 'CONNECTIVITY'];

// ---------------------------------------------------------------------------------------------
// Small helpers (A.1.3).

function floordiv(a, b) {
  let q = Math.floor(a / b);
  if (q * b > a) q -= 1;
  else if ((q + 1) * b <= a) q += 1;
  return q;
}

function u16(b, o) {
  return b[o] | (b[o + 1] << 8);
}

function u32(b, o) {
  return (b[o] | (b[o + 1] << 8) | (b[o + 2] << 16) | (b[o + 3] << 24)) >>> 0;
}

function f32Bits(b, o) {
  return u32(b, o);
}

function f32FromBits(bits) {
  const v = new DataView(new ArrayBuffer(4));
  v.setUint32(0, bits, true);
  return v.getFloat32(0, true);
}

// A.3-10 / A.5-2: positive and finite, judged on the binary32 encoding.
function isPositiveFiniteBits(bits) {
  return (bits >>> 31) === 0 && ((bits >>> 23) & 0xff) !== 255 && (bits & 0x7fffffff) !== 0;
}

// ---------------------------------------------------------------------------------------------
// CRC-32/ISO-HDLC (A.2.2).

const CRC_TABLE = (() => {
  const t = new Uint32Array(256);
  for (let i = 0; i < 256; i++) {
    let c = i;
    for (let j = 0; j < 8; j++) c = c & 1 ? (0xedb88320 ^ (c >>> 1)) >>> 0 : c >>> 1;
    t[i] = c;
  }
  return t;
})();

export function crc32(bytes) {
  let c = 0xffffffff;
  for (let i = 0; i < bytes.length; i++) c = (CRC_TABLE[(c ^ bytes[i]) & 0xff] ^ (c >>> 8)) >>> 0;
  return (c ^ 0xffffffff) >>> 0;
}

// Section framing (A.2.2): returns { type, index, payload } after A.2-5, A.2-6, A.2-7.
function unframe(bytes) {
  if (!(bytes instanceof Uint8Array)) fail('A.2-5', ARGUMENT, 'a section must be a Uint8Array');
  const S = bytes.length;
  if (S < 6) fail('A.2-5', TRUNCATED, `section of ${S} bytes, fewer than 6`);
  const stored = u32(bytes, S - 4), computed = crc32(bytes.subarray(0, S - 4));
  if (stored !== computed) {
    fail('A.2-6', CHECKSUM, `section CRC 0x${stored.toString(16)} differs from 0x${computed.toString(16)}`);
  }
  const type = bytes[0];
  if (type < 1 || type > 6) fail('A.2-7', CORRUPT, `section type ${type} is not 1 .. 6`);
  return { type, index: bytes[1], payload: bytes.subarray(2, S - 4) };
}

// ---------------------------------------------------------------------------------------------
// Range decoder (A.4).

// Bit models live in a Uint16Array, two entries (fast, slow) per model (A.4.2).
function newModels(count) {
  return new Uint16Array(2 * count).fill(0x8000);
}

// An integer context (A.4.5) is 45 consecutive models: zero, sign, unary[14], escape[29].
const INT_MODELS = 45;

class RangeDecoder {
  constructor(data, section) {
    this.data = data;
    this.section = section;
    this.pos = 0;
    this.range = 0xffffffff;
    this.code = 0;
    this.failRule = null; // the rule of the first failure (A.4-1, A.4-2, A.4-3)
    this.truncated = false; // A.4-3 happened: the code of any failure is TRUNCATED (A.4.1)
    if (this.nextByte() !== 0) this.setFailed('A.4-1');
    for (let i = 0; i < 4; i++) this.code = ((this.code << 8) | this.nextByte()) >>> 0;
    if (this.code === 0xffffffff) this.setFailed('A.4-2');
  }

  get failed() {
    return this.failRule !== null;
  }

  setFailed(rule) {
    if (this.failRule === null) this.failRule = rule;
  }

  nextByte() {
    if (this.pos < this.data.length) return this.data[this.pos++];
    this.truncated = true;
    this.setFailed('A.4-3');
    return 0;
  }

  normalise() {
    while (this.range < 0x1000000) {
      this.range = this.range * 256;
      this.code = ((this.code << 8) | this.nextByte()) >>> 0;
    }
  }

  // A.4.3 with the model at index m of models.
  bit(models, m) {
    const fast = models[2 * m], slow = models[2 * m + 1];
    let p = (fast + slow) >>> 5;
    p = Math.min(Math.max(p, 1), 4095);
    const bound = (this.range >>> 12) * p;
    let bit;
    if (this.code < bound) {
      this.range = bound;
      bit = 0;
      models[2 * m] = fast + ((65536 - fast) >> 4);
      models[2 * m + 1] = slow + ((65536 - slow) >> 7);
    } else {
      this.code -= bound;
      this.range -= bound;
      bit = 1;
      models[2 * m] = fast - (fast >> 4);
      models[2 * m + 1] = slow - (slow >> 7);
    }
    this.normalise();
    if (this.code >= this.range) this.setFailed('A.4-2');
    return bit;
  }

  direct(count) {
    let value = 0;
    for (let i = 0; i < count; i++) {
      this.range = this.range >>> 1;
      const bit = this.code >= this.range ? 1 : 0;
      if (bit) this.code -= this.range;
      value = value * 2 + bit;
      this.normalise();
      if (this.code >= this.range) this.setFailed('A.4-2');
    }
    return value;
  }

  // A.4.5; ctx is the index of the context's first model. A failure during a value that is
  // not zero is reported here (A.4.1: the reference tests `failed` after such a value).
  integer(models, ctx) {
    if (this.bit(models, ctx) === 0) return 0;
    const negative = this.bit(models, ctx + 1);
    let i = 0;
    while (i < 14 && this.bit(models, ctx + 2 + i) === 1) i++;
    let magnitude = i;
    if (i === 14) {
      hit('integer escape');
      let e = 0;
      while (this.bit(models, ctx + 16 + e) === 1) {
        e++;
        if (e > 27) {
          fail('A.4-5', this.truncated ? TRUNCATED : CORRUPT, `${this.section}: integer escape prefix of 28 ones`);
        }
      }
      const rest = 2 ** e + this.direct(e);
      magnitude = 14 + rest - 1;
    }
    this.check();
    return negative ? -(magnitude + 1) : magnitude + 1;
  }

  check() {
    // A.4.1: TRUNCATED once a byte was read past the end, CORRUPT for A.4-1 / A.4-2 alone.
    if (this.failed) {
      fail(this.failRule, this.truncated ? TRUNCATED : CORRUPT, `${this.section}: range decoder failed (${this.failRule})`);
    }
  }

  // A.4-4: exact consumption after the last symbol.
  finish() {
    this.check();
    if (this.pos < this.data.length) {
      fail('A.4-4', TRAILING, `${this.section}: ${this.data.length - this.pos} bytes left after the last symbol`);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Static-table payloads (A.16).

class BitReader {
  constructor(data, rule, section) {
    this.data = data;
    this.bitPos = 0;
    this.rule = rule;
    this.section = section;
  }

  read(n) {
    let v = 0;
    for (let i = 0; i < n; i++) {
      const byte = this.bitPos >>> 3;
      if (byte >= this.data.length) fail(this.rule, TRUNCATED, `${this.section}: bits read past the end of their part`);
      v = v * 2 + ((this.data[byte] >>> (7 - (this.bitPos & 7))) & 1);
      this.bitPos++;
    }
    return v;
  }

  // A.16-3, A.16-7: no byte without a bit, padding bits 0.
  finish(sizeRule, sizeCode, what) {
    const used = Math.ceil(this.bitPos / 8);
    if (used !== this.data.length) fail(sizeRule, sizeCode, `${this.section}: ${what} holds ${this.data.length} bytes, its bits ${used}`);
    if (this.bitPos & 7) {
      const last = this.data[used - 1], padBits = 8 - (this.bitPos & 7);
      if (last & ((1 << padBits) - 1)) fail(sizeRule, sizeCode, `${this.section}: ${what} padding bits are not 0`);
    }
  }
}

class StaticDecoder {
  constructor(payload, contexts, section) {
    this.section = section;
    if (payload.length < 8) fail('A.16-1', TRUNCATED, `${section}: static-table payload of ${payload.length} bytes`);
    const tsize = u32(payload, 0), rsize = u32(payload, 4);
    if (tsize + rsize > payload.length - 8) fail('A.16-1', TRUNCATED, `${section}: tsize + rsize exceed the payload`);
    // A.16.2 tables.
    const tr = new BitReader(payload.subarray(8, 8 + tsize), 'A.16-3', section);
    this.freq = [];
    this.start = [];
    for (let c = 0; c < contexts; c++) {
      const freq = new Array(16).fill(0);
      if (tr.read(1) === 0) {
        freq[0] = 4096;
        hit('static: context without table');
      } else {
        const mask = tr.read(16);
        if (mask === 0) fail('A.16-2', CORRUPT, `${section}: table ${c} has an empty mask`);
        let last = 15;
        while (!(mask & (1 << last))) last--;
        let sum = 0;
        for (let t = 0; t < 16; t++) {
          if (!(mask & (1 << t))) continue;
          if (t === last) freq[t] = 4096 - sum;
          else {
            freq[t] = tr.read(12);
            if (freq[t] === 0 || sum + freq[t] >= 4096) fail('A.16-2', CORRUPT, `${section}: table ${c} frequency ${freq[t]} of token ${t}`);
          }
          sum += freq[t];
        }
      }
      const start = new Array(16);
      let s = 0;
      for (let t = 0; t < 16; t++) {
        start[t] = s;
        s += freq[t];
      }
      this.freq.push(freq);
      this.start.push(start);
    }
    tr.finish('A.16-3', CORRUPT, 'the tables part');
    // A.16.3 rANS part: four states, then 16-bit words.
    if (rsize < 16 || rsize & 1) fail('A.16-6', CORRUPT, `${section}: rsize ${rsize} is below 16 or odd`);
    this.rans = payload.subarray(8 + tsize, 8 + tsize + rsize);
    this.x = [0, 1, 2, 3].map((i) => u32(this.rans, 4 * i));
    for (const x of this.x) if (x < 65536) fail('A.16-6', CORRUPT, `${section}: rANS state ${x} below 2^16`);
    this.wordPos = 16;
    this.raw = new BitReader(payload.subarray(8 + tsize + rsize), 'A.16-5', section);
    this.j = 0;
  }

  token(c) {
    const freq = this.freq[c], start = this.start[c], i = this.j & 3;
    let x = this.x[i];
    const slot = x % 4096;
    let t = 0;
    while (!(start[t] <= slot && slot < start[t] + freq[t])) t++;
    x = freq[t] * Math.floor(x / 4096) + slot - start[t];
    if (x < 65536) {
      if (this.wordPos + 2 > this.rans.length) fail('A.16-5', TRUNCATED, `${this.section}: rANS word read past the end`);
      x = x * 65536 + u16(this.rans, this.wordPos);
      this.wordPos += 2;
    }
    this.x[i] = x;
    this.j++;
    return t;
  }

  value(c) {
    const t = this.token(c);
    let m;
    if (t <= 7) m = t;
    else if (t <= 14) {
      hit('static: token 8..14');
      const n = t - 5;
      m = 2 ** n + this.raw.read(n);
    } else {
      hit('static: token 15');
      const e = this.raw.read(5);
      if (e > 28) fail('A.16-4', CORRUPT, `${this.section}: escape length ${e} above 28`);
      m = 1024 + (2 ** e + this.raw.read(e)) - 1;
    }
    if (m === 0) return 0;
    return this.raw.read(1) ? -m : m;
  }

  finish() {
    for (const x of this.x) if (x !== 65536) fail('A.16-6', CORRUPT, `${this.section}: final rANS state ${x} is not 2^16`);
    if (this.wordPos !== this.rans.length) fail('A.16-7', TRAILING, `${this.section}: rANS words left`);
    this.raw.finish('A.16-7', TRAILING, 'the raw part');
  }
}

// ---------------------------------------------------------------------------------------------
// HEADER (A.3).

export function readHeader(section) {
  const { type, index, payload } = unframe(section);
  if (type !== SECTION.HEADER) fail('A.2-1', ORDER, `the first section has type ${type} (${SECTION_NAME[type]}), not HEADER`);
  if (index !== 0) fail('A.2-3', CORRUPT, `HEADER section with index ${index}`);
  const p = payload;
  if (p.length < 4) fail('A.3-1', TRUNCATED, `HEADER payload of ${p.length} bytes`);
  if (p[0] !== 0x4d || p[1] !== 0x50 || p[2] !== 0x4b || p[3] !== 0x1a) fail('A.3-2', MAGIC, 'HEADER magic is not 4D 50 4B 1A');
  if (p.length < 28) fail('A.3-3', TRUNCATED, `HEADER payload of ${p.length} bytes, fewer than 28`);
  const h = {
    versionMajor: p[4],
    versionMinor: p[5],
    flags: u16(p, 6),
    vertexCount: u32(p, 8),
    triangleCount: u32(p, 12),
    frameCount: u32(p, 16),
    basisCount: u16(p, 20),
    levelCount: p[22],
    reserved: p[23],
    stepBits: f32Bits(p, 24),
  };
  if (h.versionMajor !== 1) fail('A.3-4', VERSION, `versionMajor ${h.versionMajor}`);
  if (h.flags & ~3 || h.reserved !== 0) fail('A.3-5', CORRUPT, `flags 0x${h.flags.toString(16)}, reserved ${h.reserved}`);
  const V = h.vertexCount, T = h.triangleCount, F = h.frameCount, K = h.basisCount, n = h.levelCount;
  if (V === 0) fail('A.3-6', CORRUPT, 'vertexCount is 0');
  // A.3-7 and A.3-14 in the order A.3 gives: the bound on V, F = 0, the bounds on T and F.
  if (V > 2 ** 24) fail('A.3-7', LIMIT, `vertexCount ${V} above 2^24`);
  if (F === 0) fail('A.3-14', CORRUPT, 'frameCount is 0');
  if (T > 2 ** 25 || F > 2 ** 16) fail('A.3-7', LIMIT, `T ${T}, F ${F}`);
  if (K > 1024 || K > 3 * F || K * 3 * F > 2 ** 24 || K * V > 2 ** 28) fail('A.3-8', LIMIT, `K ${K} with V ${V}, F ${F}`);
  if (n > 32) fail('A.3-9', LIMIT, `levelCount ${n}`);
  if (!isPositiveFiniteBits(h.stepBits)) fail('A.3-10', CORRUPT, `step ${f32FromBits(h.stepBits)}`);
  if (p.length < 28 + 4 * n) fail('A.3-11', TRUNCATED, `HEADER payload of ${p.length} bytes, ${28 + 4 * n} expected`);
  if (p.length > 28 + 4 * n) fail('A.3-11', TRAILING, `HEADER payload of ${p.length} bytes, ${28 + 4 * n} expected`);
  h.levelVertexCounts = [];
  let sum = 0;
  for (let s = 0; s < n; s++) {
    const c = u32(p, 28 + 4 * s);
    if (c === 0) fail('A.3-12', CORRUPT, `c_${s + 1} is 0`);
    h.levelVertexCounts.push(c);
    sum += c;
  }
  if (sum >= V) fail('A.3-13', CORRUPT, `the levels remove ${sum} of ${V} vertices`);
  h.step = f32FromBits(h.stepBits);
  h.hasConnectivity = (h.flags & 1) !== 0;
  h.staticTables = (h.flags & 2) !== 0;
  h.sectionCount = 4 + (h.hasConnectivity ? 1 : 0) + n;
  return h;
}

// ---------------------------------------------------------------------------------------------
// CONNECTIVITY (A.15, spec/connectivity.md sections 2 to 6).

function decodeConnectivity(payload, V, T) {
  const rc = new RangeDecoder(payload, 'CONNECTIVITY');
  const failC = (rule, message) => fail('A.15-1', CORRUPT, `CONNECTIVITY: ${rule}: ${message}`);
  // Models (section 3), numbered consecutively.
  const EXISTS = 0, SLOT = 20, FRESH = 90, DEEP = 125, SEED_FRESH = 127, NMODELS = 130;
  const models = newModels(NMODELS);
  const ints = newModels(2 * INT_MODELS);
  const EXPLICIT_CTX = 0, SEED_CTX = INT_MODELS;
  const integer = (ctx) => {
    try {
      return rc.integer(ints, ctx);
    } catch (e) {
      if (e instanceof MorphpackError) failC(e.rule === 'A.4-5' ? 'C-5' : 'C-6', e.message);
      throw e;
    }
  };
  const SEED = 0, NEW = 1, RIGHT = 2, LEFT = 3, CLOSE = 4, DEEPC = 5, EXPLICIT = 6;
  const S_NONE = 0, S_RIGHT = 1, S_LEFT = 2, S_BOTH = 3, S_SAME = 4;
  // Gates (4.0): arrays by gate number; per-vertex out- and in-lists as doubly linked lists,
  // newest first.
  const gFrom = [], gTo = [], gOpen = [], outNext = [], outPrev = [], inNext = [], inPrev = [];
  const outHead = new Int32Array(V).fill(-1), inHead = new Int32Array(V).fill(-1);
  const stack = [];
  const createGate = (from, to) => {
    const g = gFrom.length;
    gFrom.push(from); gTo.push(to); gOpen.push(true);
    outPrev.push(-1); outNext.push(outHead[from]);
    if (outHead[from] >= 0) outPrev[outHead[from]] = g;
    outHead[from] = g;
    inPrev.push(-1); inNext.push(inHead[to]);
    if (inHead[to] >= 0) inPrev[inHead[to]] = g;
    inHead[to] = g;
    stack.push(g);
  };
  const closeGate = (g) => {
    gOpen[g] = false;
    if (outPrev[g] >= 0) outNext[outPrev[g]] = outNext[g]; else outHead[gFrom[g]] = outNext[g];
    if (outNext[g] >= 0) outPrev[outNext[g]] = outPrev[g];
    if (inPrev[g] >= 0) inNext[inPrev[g]] = inNext[g]; else inHead[gTo[g]] = inNext[g];
    if (inNext[g] >= 0) inPrev[inNext[g]] = inPrev[g];
  };
  const out = new Uint32Array(3 * T);
  let next = 0, count = 0, prev = SEED, prevFound = 1;
  const emit = (x, y, z) => {
    out[3 * count] = x; out[3 * count + 1] = y; out[3 * count + 2] = z;
    count++;
  };
  while (count < T) {
    if (rc.failed) failC('C-6', `range decoder failed (${rc.failRule})`);
    let g = -1;
    while (stack.length) {
      const h = stack.pop();
      if (gOpen[h]) { g = h; break; }
    }
    if (g < 0) {
      // Seed triangle (4.1).
      const v = [0, 0, 0];
      for (let i = 0; i < 3; i++) {
        if (rc.bit(models, SEED_FRESH + i) === 1) {
          if (next === V) failC('C-1', 'a new vertex beyond V');
          v[i] = next++;
        } else {
          const d = integer(SEED_CTX);
          if (d < 0 || d >= next) failC('C-2', `seed vertex reference ${d} with ${next} vertices`);
          v[i] = next - 1 - d;
        }
      }
      emit(v[0], v[1], v[2]);
      hit(v[0] !== v[1] && v[1] !== v[2] && v[2] !== v[0] ? 'connectivity: seed' : 'connectivity: degenerate seed');
      if (v[0] !== v[1] && v[1] !== v[2] && v[2] !== v[0]) {
        createGate(v[2], v[0]);
        createGate(v[1], v[2]);
        createGate(v[0], v[1]);
      }
      prev = SEED;
      continue;
    }
    const a = gFrom[g], b = gTo[g];
    closeGate(g);
    let repeat = 0;
    while (count < T) {
      // 4.1 tests the failure once per gate; testing it per triangle rejects the same streams
      // (C-6) and bounds the work a failed payload can cause.
      if (rc.failed) failC('C-6', `range decoder failed (${rc.failRule})`);
      // Candidates and shape (4.2): slot gates and vertices; -1 when the gate is absent.
      const sg = [outHead[b], inHead[a], -1, -1];
      sg[2] = sg[0] >= 0 ? outNext[sg[0]] : -1;
      sg[3] = sg[1] >= 0 ? inNext[sg[1]] : -1;
      const sv = sg.map((gg, i) => (gg < 0 ? -1 : i === 0 || i === 2 ? gTo[gg] : gFrom[gg]));
      const usable = [false, false, false, false];
      for (let i = 0; i < 4; i++) {
        if (sg[i] < 0 || sv[i] === a || sv[i] === b) continue;
        let dup = false;
        for (let j = 0; j < i; j++) if (usable[j] && sv[j] === sv[i]) dup = true;
        usable[i] = !dup;
      }
      let shape;
      if (usable[0] && sg[1] >= 0 && sv[1] === sv[0]) shape = S_SAME;
      else if (usable[0] && usable[1]) shape = S_BOTH;
      else if (usable[0]) shape = S_RIGHT;
      else if (usable[1]) shape = S_LEFT;
      else shape = S_NONE;
      const f = repeat ? 1 : prevFound;
      const found = rc.bit(models, EXISTS + (repeat * 2 + f) * 5 + shape);
      if (repeat === 0) prevFound = found;
      if (found === 0) break;
      // The third vertex (4.3).
      let c, cls;
      if (usable[0] && rc.bit(models, SLOT + (0 * 7 + prev) * 5 + shape) === 1) {
        c = sv[0]; cls = shape === S_SAME ? CLOSE : RIGHT;
      } else if (usable[1] && rc.bit(models, SLOT + (1 * 7 + prev) * 5 + shape) === 1) {
        c = sv[1]; cls = LEFT;
      } else if (rc.bit(models, FRESH + prev * 5 + shape) === 1) {
        if (next === V) failC('C-1', 'a new vertex beyond V');
        c = next++; cls = NEW;
      } else if (usable[2] && rc.bit(models, DEEP + 0) === 1) {
        c = sv[2]; cls = DEEPC;
      } else if (usable[3] && rc.bit(models, DEEP + 1) === 1) {
        c = sv[3]; cls = DEEPC;
      } else {
        const d = integer(EXPLICIT_CTX);
        c = a + d;
        if (c < 0 || c >= next) failC('C-3', `explicit vertex ${c} with ${next} vertices`);
        let named = c === a || c === b;
        for (let i = 0; i < 4; i++) if (usable[i] && sv[i] === c) named = true;
        if (named) failC('C-4', `explicit vertex ${c} is named by a shorter symbol`);
        cls = EXPLICIT;
      }
      emit(b, a, c);
      hit(`connectivity: ${['SEED', 'NEW', 'RIGHT', 'LEFT', 'CLOSE', 'DEEP', 'EXPLICIT'][cls]}${repeat ? ' (repeat query)' : ''}`);
      // Attach (4.4).
      const right = sg[0] >= 0 && sv[0] === c ? sg[0] : sg[2] >= 0 && sv[2] === c ? sg[2] : -1;
      const left = sg[1] >= 0 && sv[1] === c ? sg[1] : sg[3] >= 0 && sv[3] === c ? sg[3] : -1;
      if (right >= 0) closeGate(right);
      if (left >= 0) closeGate(left);
      if (right < 0) createGate(c, b);
      if (left < 0) createGate(a, c);
      prev = cls;
      repeat = 1;
    }
  }
  // 4.5 / C-6 / C-7: exact end.
  if (rc.failed) failC('C-6', `range decoder failed (${rc.failRule})`);
  if (rc.pos < payload.length) failC('C-7', `${payload.length - rc.pos} bytes left after the last triangle`);
  return out;
}

// ---------------------------------------------------------------------------------------------
// BASIS (A.5).

function vectorClass(i) {
  if (i === 0) return 0;
  const k = i - 1;
  if (k < 2) return 1;
  if (k < 4) return 2;
  if (k < 8) return 3;
  if (k < 16) return 4;
  if (k < 32) return 5;
  return 6;
}

function previousClass(r) {
  const a = Math.abs(r);
  return a === 0 ? 0 : a === 1 ? 1 : a <= 4 ? 2 : 3;
}

function decodeBasis(payload, h) {
  const K = h.basisCount, F = h.frameCount, F3 = 3 * F;
  if (payload.length < 5 * (K + 1)) fail('A.5-1', TRUNCATED, `BASIS payload of ${payload.length} bytes, fewer than ${5 * (K + 1)}`);
  const stepBits = [], steps = [], orders = [];
  for (let i = 0; i <= K; i++) {
    const bits = f32Bits(payload, 5 * i);
    if (!isPositiveFiniteBits(bits)) fail('A.5-2', CORRUPT, `BASIS step of vector ${i} is ${f32FromBits(bits)}`);
    const order = payload[5 * i + 4];
    if (order > 2) fail('A.5-3', CORRUPT, `BASIS predictor order of vector ${i} is ${order}`);
    hit(`basis: order ${order}`);
    stepBits.push(bits);
    steps.push(f32FromBits(bits));
    orders.push(order);
  }
  const rest = payload.subarray(5 * (K + 1));
  const values = new Int32Array((K + 1) * F3);
  let read;
  let end;
  if (h.staticTables) {
    const sd = new StaticDecoder(rest, 7, 'BASIS');
    read = (i) => sd.value(vectorClass(i));
    end = () => sd.finish();
  } else {
    const rc = new RangeDecoder(rest, 'BASIS');
    const ctx = newModels(28 * INT_MODELS);
    read = (i, previous) => rc.integer(ctx, (vectorClass(i) * 4 + previousClass(previous)) * INT_MODELS);
    end = () => rc.finish();
  }
  for (let i = 0; i <= K; i++) {
    for (let a = 0; a < 3; a++) {
      const base = (3 * i + a) * F;
      let previous = 0;
      for (let f = 0; f < F; f++) {
        const r = read(i, previous);
        let pred = 0;
        if (orders[i] !== 0 && f > 0) {
          pred = orders[i] === 1 || f === 1 ? values[base + f - 1] : 2 * values[base + f - 1] - values[base + f - 2];
        }
        const v = pred + r;
        if (v > 2 ** 28 || v < -(2 ** 28)) fail('A.5-4', CORRUPT, `BASIS value ${v} of vector ${i} out of range`);
        values[base + f] = v;
        previous = r;
      }
    }
  }
  end();
  // A.5.3: one rounding of the exact binary64 product.
  const deq = new Float32Array((K + 1) * F3);
  for (let i = 0; i <= K; i++) for (let j = 0; j < F3; j++) deq[i * F3 + j] = values[i * F3 + j] * steps[i];
  // A.5-5: a product beyond the binary32 range rounds to an infinity.
  for (let j = 0; j < deq.length; j++) {
    if (!Number.isFinite(deq[j])) fail('A.5-5', CORRUPT, `BASIS: dequantized value ${j % F3} of vector ${Math.floor(j / F3)} is ${deq[j]}`);
  }
  return { steps, stepBits, orders, values, mean: deq.subarray(0, F3), basis: deq.subarray(F3) };
}

// Energy classes (A.8.4), by the exact integer evaluation on the binary32 encodings.
function mantExp(bits) {
  let e = (bits >>> 23) & 0xff, m = bits & 0x7fffff;
  if (e === 0) {
    e = 1;
    while (!(m & 0x800000)) { m *= 2; e--; }
  } else m |= 0x800000;
  return [m, e - 127];
}

function energyClasses(basis, K) {
  const cls = new Array(K);
  if (K === 0) return cls;
  const [m0, e0] = mantExp(basis.stepBits[1]);
  for (let k = 0; k < K; k++) {
    const [mk, ek] = mantExp(basis.stepBits[k + 1]);
    const l = ek - e0 - (mk < m0 ? 1 : 0);
    cls[k] = Math.min(Math.max(l, 0), 15);
  }
  return cls;
}

// ---------------------------------------------------------------------------------------------
// GROUPING and the replay mesh (A.6).

class ReplayMesh {
  constructor(triangles, V) {
    this.V = V;
    this.tri = []; // slot t: corners at 3t .. 3t+2
    this.birth = [];
    this.death = []; // 0: unset (steps are >= 1)
    this.alive = new Array(V).fill(true);
    this.incident = Array.from({ length: V }, () => new Set());
    for (let t = 0; 3 * t < triangles.length; t++) this.addSlot(triangles[3 * t], triangles[3 * t + 1], triangles[3 * t + 2], 0);
  }

  addSlot(x, y, z, birth) {
    const t = this.birth.length;
    this.tri.push(x, y, z);
    this.birth.push(birth);
    this.death.push(0);
    this.incident[x].add(t);
    this.incident[y].add(t);
    this.incident[z].add(t);
    return t;
  }

  corners(t) {
    return [this.tri[3 * t], this.tri[3 * t + 1], this.tri[3 * t + 2]];
  }

  degree(u) {
    const ws = new Set();
    for (const t of this.incident[u]) for (const w of this.corners(t)) if (w !== u) ws.add(w);
    return ws.size;
  }

  hasEdge(a, b) {
    if (a === b) return false;
    for (const t of this.incident[a]) if (this.corners(t).includes(b)) return true;
    return false;
  }

  // A.6.1 and A.6.2.
  planRemoval(v) {
    const fan = [...this.incident[v]];
    const m = fan.length;
    if (m < 3 || m > 32) return null;
    const from = [], to = [];
    for (const t of fan) {
      const c = this.corners(t);
      const at = c[0] === v ? 0 : c[1] === v ? 1 : 2;
      const f = c[(at + 1) % 3], o = c[(at + 2) % 3];
      if (f === v || o === v || f === o) return null;
      from.push(f);
      to.push(o);
    }
    if (new Set(from).size !== m || new Set(to).size !== m) return null;
    let start = 0;
    for (let i = 1; i < m; i++) if (from[i] < from[start]) start = i;
    const cycle = [];
    let cur = start;
    for (let r = 0; r < m; r++) {
      cycle.push(from[cur]);
      const j = from.indexOf(to[cur]);
      if (j < 0) return null;
      cur = j;
    }
    if (cur !== start) return null;
    if (new Set(cycle).size !== m) return null;
    // Ear cutting (A.6.2).
    const poly = cycle.slice();
    const deg = poly.map((u) => this.degree(u) - 1);
    const fill = [];
    while (poly.length > 3) {
      const p = poly.length;
      let best = -1, bestScore = 0;
      for (let i = 0; i < p; i++) {
        const l = (i + p - 1) % p, r = (i + 1) % p;
        if (this.hasEdge(poly[l], poly[r])) continue;
        const score = deg[i] - deg[l] - deg[r];
        if (best < 0 || score > bestScore || (score === bestScore && poly[i] < poly[best])) {
          best = i;
          bestScore = score;
        }
      }
      if (best < 0) { hit('grouping: no ear candidate'); return null; }
      const l = (best + p - 1) % p, r = (best + 1) % p;
      fill.push([poly[l], poly[best], poly[r]]);
      deg[l]++;
      deg[r]++;
      poly.splice(best, 1);
      deg.splice(best, 1);
    }
    if (m === 3) {
      for (const t of this.incident[poly[0]]) {
        const c = this.corners(t);
        if (c.includes(v)) continue;
        let hits = 0;
        for (const x of c) if (x === poly[1] || x === poly[2]) hits++;
        if (hits === 2) { hit('grouping: n = 3 face rule'); return null; }
      }
    }
    fill.push([poly[0], poly[1], poly[2]]);
    return { cycle, fill };
  }

  applyRemoval(v, plan, s) {
    for (const t of [...this.incident[v]]) {
      this.death[t] = s;
      for (const u of this.corners(t)) this.incident[u].delete(t);
    }
    this.alive[v] = false;
    for (const [x, y, z] of plan.fill) this.addSlot(x, y, z, s);
  }

  // The triangles of M_s (A.6.0, A.8.5), in ascending slot order.
  trianglesAt(s) {
    const out = [];
    for (let t = 0; t < this.birth.length; t++) {
      if (this.birth[t] <= s && (this.death[t] === 0 || this.death[t] > s)) out.push(...this.corners(t));
    }
    return Uint32Array.from(out);
  }

  // N_s(u) for every vertex (A.8.3).
  neighboursAt(s) {
    const nb = Array.from({ length: this.V }, () => new Set());
    for (let t = 0; t < this.birth.length; t++) {
      if (!(this.birth[t] <= s && (this.death[t] === 0 || this.death[t] > s))) continue;
      const c = this.corners(t);
      for (const u of c) for (const w of c) if (w !== u) nb[u].add(w);
    }
    return nb;
  }
}

function decodeGrouping(payload, h, triangles) {
  const mesh = new ReplayMesh(triangles, h.vertexCount);
  const rc = new RangeDecoder(payload, 'GROUPING');
  const models = newModels(16);
  const removed = [], links = [];
  for (let s = 1; s <= h.levelCount; s++) {
    const locked = new Uint8Array(h.vertexCount);
    const rs = [], ls = [];
    for (let v = 0; v < h.vertexCount; v++) {
      if (!mesh.alive[v] || locked[v]) continue;
      const plan = mesh.planRemoval(v);
      if (!plan) continue;
      const m = plan.cycle.length;
      const bit = rc.bit(models, 4 * Math.min(s - 1, 3) + Math.min(m - 3, 3));
      rc.check();
      if (bit === 0) continue;
      for (const u of plan.cycle) locked[u] = 1;
      hit(m === 3 ? 'grouping: removal of degree 3' : 'grouping: removal of degree > 3');
      rs.push(v);
      ls.push(plan.cycle);
      mesh.applyRemoval(v, plan, s);
    }
    if (rs.length !== h.levelVertexCounts[s - 1]) {
      fail('A.6-1', TOPOLOGY, `GROUPING: level ${s} removes ${rs.length} vertices, the header declares ${h.levelVertexCounts[s - 1]}`);
    }
    removed.push(rs);
    links.push(ls);
  }
  rc.finish();
  return { mesh, removed, links }; // removed[s-1], links[s-1]
}

// ---------------------------------------------------------------------------------------------
// COARSE traversal (A.7.1).

const FIRST = 'FIRST', DELTA = 'DELTA', AVERAGE = 'AVERAGE', PARALLELOGRAM = 'PARALLELOGRAM';

function traverseCoarse(mesh) {
  const V = mesh.V;
  const decoded = new Uint8Array(V);
  const sortedIncident = (x) => [...mesh.incident[x]].sort((p, q) => p - q);
  const isHub = (x) => mesh.incident[x].size > 64;

  function gates(x) {
    let P = 0, G = 0, fallback = null;
    const refs = [];
    for (const t of sortedIncident(x)) {
      const c = mesh.corners(t);
      const at = c[0] === x ? 0 : c[1] === x ? 1 : 2;
      const a = c[(at + 1) % 3], b = c[(at + 2) % 3];
      if (a === x || b === x || a === b || !decoded[a] || !decoded[b]) continue;
      if (G === 0) fallback = [a, b];
      G++;
      let partner = -1, pc = -1;
      for (const o of mesh.incident[a]) {
        if (o === t || (partner >= 0 && o > partner)) continue;
        const oc = mesh.corners(o);
        if (!oc.includes(b)) continue;
        const third = oc.find((y) => y !== a && y !== b);
        if (third === undefined || third === x || !decoded[third]) continue;
        partner = o;
        pc = third;
      }
      if (partner >= 0) {
        P++;
        refs.push(a, b, pc);
      }
    }
    return { P, G, refs, fallback };
  }

  const order = [];
  let previousRoot = -1;
  // Cached P and G of undecoded non-hub vertices; re-evaluated in the 2-ring of each decoded
  // vertex, which holds every vertex whose gates(x) can change (a, b are neighbours of x, c a
  // neighbour of a).
  // `frontier` holds the undecoded non-hub vertices with G > 0, `hubs` the undecoded hubs with a
  // decoded neighbour: the candidates of the greedy growth.
  const P = new Int32Array(V), G = new Int32Array(V), frontier = new Set(), hubs = new Set();
  const neighbours = (u) => {
    const s = new Set();
    for (const t of mesh.incident[u]) for (const w of mesh.corners(t)) if (w !== u) s.add(w);
    return s;
  };
  const decode = (u, predictor, refs) => {
    order.push({ vertex: u, predictor, refs });
    hit(`coarse: ${predictor}${predictor === FIRST ? (refs.length ? ' after a root' : ' (first)') : ''}`);
    decoded[u] = 1;
    frontier.delete(u);
    hubs.delete(u);
    const ring1 = neighbours(u);
    const ring2 = new Set(ring1);
    for (const w of ring1) for (const y of neighbours(w)) ring2.add(y);
    for (const x of ring1) if (isHub(x) && !decoded[x]) hubs.add(x);
    for (const x of ring2) {
      if (decoded[x] || isHub(x)) continue;
      const g = gates(x);
      P[x] = g.P;
      G[x] = g.G;
      if (g.G > 0) frontier.add(x);
      else frontier.delete(x);
    }
  };

  for (let root = 0; root < V; root++) {
    if (!mesh.alive[root] || decoded[root]) continue;
    if (mesh.incident[root].size === 0) {
      hit('coarse: isolated vertex');
      decode(root, FIRST, previousRoot < 0 ? [] : [previousRoot]);
      previousRoot = root;
      continue;
    }
    const t0 = Math.min(...mesh.incident[root]);
    let c = mesh.corners(t0);
    while (c[0] !== root) c = [c[1], c[2], c[0]];
    const known = [];
    for (const u of c) {
      if (decoded[u]) { known.push(u); continue; }
      if (known.length === 0) {
        decode(u, FIRST, previousRoot < 0 ? [] : [previousRoot]);
        previousRoot = u;
      } else if (known.length === 1) decode(u, DELTA, [known[0]]);
      else decode(u, AVERAGE, [known[0], known[1]]);
      known.push(u);
    }
    for (;;) {
      let best = -1, hub = -1;
      for (const x of frontier) {
        if (best < 0 || P[x] > P[best] || (P[x] === P[best] && (G[x] > G[best] || (G[x] === G[best] && x < best)))) best = x;
      }
      for (const x of hubs) if (hub < 0 || x < hub) hub = x;
      const x = best >= 0 ? best : hub;
      if (x < 0) break;
      if (x === hub) hit('coarse: hub chosen');
      const g = gates(x);
      if (g.P > 0) decode(x, PARALLELOGRAM, g.refs);
      else if (g.G > 0) decode(x, AVERAGE, g.fallback);
      else decode(x, DELTA, [Math.min(...[...neighbours(x)].filter((w) => decoded[w]))]);
    }
  }
  return order;
}

// ---------------------------------------------------------------------------------------------
// Coefficient coding (A.7.2, A.8).

const KIND_COARSE = 0, KIND_FINEST = 1, KIND_LEVEL = 2;

function na(q, K, W, k) {
  let sum = 0;
  for (const u of W) sum += q[u * K + k];
  return floordiv(2 * sum + W.length, 2 * W.length);
}

function coarsePrediction(q, K, predictor, refs, k) {
  if (predictor === FIRST) return refs.length ? q[refs[0] * K + k] : 0;
  if (predictor === DELTA) return q[refs[0] * K + k];
  if (predictor === AVERAGE) return floordiv(q[refs[0] * K + k] + q[refs[1] * K + k] + 1, 2);
  const m = refs.length / 3;
  if (m >= 2 ** 26) {
    let S = 0n;
    for (let i = 0; i < refs.length; i += 3) S += BigInt(q[refs[i] * K + k] + q[refs[i + 1] * K + k] - q[refs[i + 2] * K + k]);
    const num = 2n * S + BigInt(m), den = 2n * BigInt(m);
    let d = num / den;
    if (d * den > num) d -= 1n;
    return Number(d);
  }
  let S = 0;
  for (let i = 0; i < refs.length; i += 3) S += q[refs[i] * K + k] + q[refs[i + 1] * K + k] - q[refs[i + 2] * K + k];
  return floordiv(2 * S + m, 2 * m);
}

function nbClass(residual, K, refs, k) {
  const nref = refs.length;
  if (nref === 0) return 0;
  let sum = 0;
  for (const u of refs) {
    sum += Math.abs(residual[u * K + k]);
    if (sum > 3 * nref) break;
  }
  if (sum === 0) return 0;
  if (2 * sum <= nref) return 1;
  if (2 * sum <= 3 * nref) return 2;
  return 3;
}

// Reads one vertex's K residuals (A.8.4 decode_residuals, or A.16.5).
function makeResidualReader(h, classes, payload, section, models) {
  const K = h.basisCount;
  if (h.staticTables) {
    const sd = new StaticDecoder(payload, 64, section);
    return {
      read(kind, residual, refs, out) {
        for (let k = 0; k < K; k++) out[k] = sd.value(classes[k] * 4 + nbClass(residual, K, refs, k));
      },
      finish: () => sd.finish(),
    };
  }
  const rc = new RangeDecoder(payload, section);
  return {
    read(kind, residual, refs, out) {
      for (let k = 0; k < K; k++) {
        const prev = k === 0 ? 3 : out[k - 1] === 0 ? 0 : Math.abs(out[k - 1]) === 1 ? 1 : 2;
        const ctx = ((kind * 16 + classes[k]) * 4 + prev) * 4 + nbClass(residual, K, refs, k);
        out[k] = rc.integer(models, ctx * INT_MODELS);
      }
    },
    finish: () => rc.finish(),
  };
}

function storeVertex(q, residual, K, v, pred, r, section) {
  for (let k = 0; k < K; k++) {
    const x = pred[k] + r[k];
    if (x > 2 ** 24 || x < -(2 ** 24)) fail('A.8-1', CORRUPT, `${section}: coefficient ${k} of vertex ${v} is ${x}`);
  }
  for (let k = 0; k < K; k++) {
    q[v * K + k] = pred[k] + r[k];
    residual[v * K + k] = r[k];
  }
}

// A.8.5: zero-residual predictions of the levels first .. 1.
function predictUnrefined(q, K, grouping, first) {
  for (let s = first; s >= 1; s--) {
    const rs = grouping.removed[s - 1], ls = grouping.links[s - 1];
    for (let i = 0; i < rs.length; i++) for (let k = 0; k < K; k++) q[rs[i] * K + k] = na(q, K, ls[i], k);
  }
}

// ---------------------------------------------------------------------------------------------
// The decoder: createDecoder(header, triangles | null), then addSection() per section.

export function createDecoder(header, triangles = null) {
  const h = readHeader(header);
  const V = h.vertexCount, T = h.triangleCount, K = h.basisCount, n = h.levelCount;
  if (K === 0) hit('header: K = 0');
  if (((h.stepBits >>> 23) & 0xff) === 0) hit('header: subnormal step');
  hit(`header: ${h.hasConnectivity ? 'CONNECTIVITY' : 'carrier triangles'}, ${h.staticTables ? 'static tables' : 'range coded'}`);
  let fullTriangles = null;
  // A.9-2 depends on the HEADER alone; it holds for streams with a CONNECTIVITY section too
  // (their list is the full-resolution list of A.9.2, A.15), so it is checked first for both.
  if (!h.hasConnectivity && triangles != null && (triangles.length % 3 !== 0 || triangles.length !== 3 * T)) {
    fail('A.9-1', TOPOLOGY, `${triangles.length} indices for ${T} triangles`);
  }
  if (V > 3 * T + 3) fail('A.9-2', TOPOLOGY, `V = ${V} > 3T + 3 = ${3 * T + 3}`);
  if (h.hasConnectivity) {
    if (triangles != null) fail('A.3', ARGUMENT, 'the HEADER has a CONNECTIVITY section (flag bit 0); no triangle list may be given');
  } else {
    if (triangles == null) fail('A.9-1', ARGUMENT, 'the HEADER has no CONNECTIVITY section; a triangle list is required');
    const len = triangles.length;
    for (let i = 0; i < len; i++) if (!(triangles[i] < V)) fail('A.9-3', TOPOLOGY, `index ${i} is ${triangles[i]}, V = ${V}`);
    fullTriangles = Uint32Array.from(triangles);
  }

  // Decoder state; a section that fails leaves it as it was (A.11).
  let position = 1; // sections accepted so far, the HEADER included
  let basis = null, classes = null, grouping = null;
  let q = null, residual = null, models = null, levelsDone = 0, f32cache = null;
  const expected = [];
  if (h.hasConnectivity) expected.push(SECTION.CONNECTIVITY);
  expected.push(SECTION.BASIS, SECTION.GROUPING, SECTION.COARSE);
  for (let s = n; s >= 1; s--) expected.push(SECTION.LEVEL);

  function addSection(bytes) {
    const { type, index, payload } = unframe(bytes);
    const i = position - 1;
    if (i >= expected.length) fail('A.2-1', ORDER, `${SECTION_NAME[type]} section after the last section`);
    if (type !== expected[i]) fail('A.2-1', ORDER, `${SECTION_NAME[type]} section where ${SECTION_NAME[expected[i]]} is expected`);
    if (type !== SECTION.LEVEL && index !== 0) fail('A.2-3', CORRUPT, `${SECTION_NAME[type]} section with index ${index}`);
    if (type === SECTION.LEVEL && index !== n - levelsDone) fail('A.2-2', ORDER, `LEVEL section ${index} where LEVEL ${n - levelsDone} is expected`);
    switch (type) {
      case SECTION.CONNECTIVITY:
        fullTriangles = decodeConnectivity(payload, V, T);
        break;
      case SECTION.BASIS:
        basis = decodeBasis(payload, h);
        classes = energyClasses(basis, K);
        break;
      case SECTION.GROUPING:
        grouping = decodeGrouping(payload, h, fullTriangles);
        break;
      case SECTION.COARSE: {
        const order = traverseCoarse(grouping.mesh);
        const nq = new Int32Array(V * K), nr = new Int32Array(V * K);
        const nm = h.staticTables ? null : newModels(768 * INT_MODELS);
        const reader = makeResidualReader(h, classes, payload, 'COARSE', nm);
        const pred = new Array(K), r = new Array(K);
        for (const { vertex, predictor, refs } of order) {
          for (let k = 0; k < K; k++) pred[k] = coarsePrediction(nq, K, predictor, refs, k);
          reader.read(KIND_COARSE, nr, refs, r);
          storeVertex(nq, nr, K, vertex, pred, r, 'COARSE');
        }
        reader.finish();
        predictUnrefined(nq, K, grouping, n);
        q = nq; residual = nr; models = nm;
        break;
      }
      case SECTION.LEVEL: {
        const s = index;
        if (payload.length === 0) fail('A.8-2', TRUNCATED, `LEVEL ${s}: empty payload`);
        const alpha = payload[0];
        if (alpha > 4) fail('A.8-3', CORRUPT, `LEVEL ${s}: correction ${alpha} above 4`);
        hit(`level: alpha ${alpha}`);
        const nq = q.slice(), nr = residual.slice(), nm = models ? models.slice() : null;
        const reader = makeResidualReader(h, classes, payload.subarray(1), `LEVEL ${s}`, nm);
        const nbs = alpha > 0 ? grouping.mesh.neighboursAt(s).map((set) => [...set]) : null;
        const rs = grouping.removed[s - 1], ls = grouping.links[s - 1];
        const pred = new Array(K), r = new Array(K);
        for (let i = 0; i < rs.length; i++) {
          const L = ls[i], m = L.length;
          for (let k = 0; k < K; k++) {
            if (alpha === 0) { pred[k] = na(nq, K, L, k); continue; }
            let a = 0, c = 0;
            for (const u of L) {
              a += nq[u * K + k];
              if (nbs[u].length === 0) continue;
              c += na(nq, K, nbs[u], k) - nq[u * K + k];
            }
            pred[k] = floordiv(8 * a - 2 * alpha * c + 4 * m, 8 * m);
          }
          reader.read(s === 1 ? KIND_FINEST : KIND_LEVEL, nr, L, r);
          storeVertex(nq, nr, K, rs[i], pred, r, `LEVEL ${s}`);
        }
        reader.finish();
        predictUnrefined(nq, K, grouping, s - 1);
        q = nq; residual = nr; models = nm;
        levelsDone++;
        break;
      }
    }
    position++;
    f32cache = null;
  }

  const needCoarse = (what) => {
    if (!q) fail('A.11', ORDER, `${what} before the COARSE section`);
  };

  return {
    header: h,
    addSection,
    get sectionsDecoded() { return position; },
    get levelsDecoded() { return levelsDone; },
    get complete() { return position === h.sectionCount; },
    // Full-resolution triangle list (A.9.2, or A.15): null until known.
    fullTriangles() {
      return fullTriangles ? fullTriangles.slice() : null;
    },
    // Quantized and dequantized basis (A.5.2, A.5.3).
    basis() {
      if (!basis) fail('A.11', ORDER, 'basis before the BASIS section');
      return { steps: basis.steps.slice(), orders: basis.orders.slice(), quantized: basis.values.slice(), mean: basis.mean.slice(), basis: basis.basis.slice() };
    },
    // q (V x K, vertex-major) of the progressive state (A.8.5).
    quantized() {
      needCoarse('coefficients');
      return q.slice();
    },
    // Triangles of M_(s*), s* = n - levels decoded (A.8.5).
    triangles() {
      needCoarse('triangles');
      return grouping.mesh.trianglesAt(n - levelsDone);
    },
    // Positions of frame f (A.1.1, as A.13 item 5 describes), 3V binary32 values, xyz per vertex.
    positions(f) {
      needCoarse('positions');
      const F = h.frameCount;
      if (!(Number.isInteger(f) && f >= 0 && f < F)) fail('A.11', ARGUMENT, `frame ${f} outside 0 .. ${F - 1}`);
      if (!f32cache) {
        const B = new Float32Array(K * 3 * F);
        for (let i = 0; i < B.length; i++) B[i] = basis.basis[i] * h.step;
        f32cache = B;
      }
      const out = new Float32Array(3 * V), fr = Math.fround;
      for (let v = 0; v < V; v++) {
        for (let a = 0; a < 3; a++) {
          const j = a * F + f;
          let p = basis.mean[j];
          for (let k = 0; k < K; k++) p = fr(p + fr(q[v * K + k] * f32cache[k * 3 * F + j]));
          out[3 * v + a] = p;
        }
      }
      return out;
    },
  };
}

// ---------------------------------------------------------------------------------------------
// Standalone container (A.10).

export function parseContainer(u8) {
  const N = u8.length;
  if (N < 4) fail('A.10-1', TRUNCATED, `container of ${N} bytes`);
  if (u32(u8, 0) !== 0x434b504d) fail('A.10-2', MAGIC, 'container magic is not "MPKC"');
  if (N < 20) fail('A.10-3', TRUNCATED, 'container ends within its fixed fields');
  const version = u32(u8, 4), V = u32(u8, 8), T = u32(u8, 12), C = u32(u8, 16);
  if (version !== 1 && version !== 2) fail('A.10-4', VERSION, `container version ${version}`);
  const v = version === 2 ? 1 : 0;
  if (C < 4 + v || C > 36 + v || T > 2 ** 25) fail('A.10-5', LIMIT, `sectionCount ${C}, triangleCount ${T}`);
  if (N < 20 + 4 * C) fail('A.10-6', TRUNCATED, 'container ends within sectionSizes');
  const sizes = [];
  let sum = 0;
  for (let i = 0; i < C; i++) {
    sizes.push(u32(u8, 20 + 4 * i));
    sum += sizes[i];
  }
  const I = version === 1 ? 12 * T : 0;
  const after = N - (20 + 4 * C);
  if (after < I + sum) fail('A.10-7', TRUNCATED, `container holds ${after} bytes after sectionSizes, ${I + sum} needed`);
  if (after > I + sum) fail('A.10-7', TRAILING, `container holds ${after} bytes after sectionSizes, ${I + sum} needed`);
  let o = 20 + 4 * C;
  let triangles = null;
  if (version === 1) {
    triangles = new Uint32Array(3 * T);
    for (let i = 0; i < 3 * T; i++) triangles[i] = u32(u8, o + 4 * i);
    o += I;
  }
  const sections = [];
  for (const s of sizes) {
    sections.push(u8.subarray(o, o + s));
    o += s;
  }
  return { version, vertexCount: V, triangleCount: T, triangles, sections };
}

// Decodes a whole .mpk container. onSection(decoder, i), when given, is called after each
// section i (0 = HEADER) has been added, so that a caller can look at every progressive state.
export function decodeContainer(u8, onSection = null) {
  const c = parseContainer(u8);
  const h = readHeader(c.sections[0]);
  if (h.hasConnectivity !== (c.version === 2) || (c.version === 2 && h.triangleCount !== c.triangleCount)) {
    fail('A.10-7a', CORRUPT, `container version ${c.version} with HEADER flags ${h.flags}, triangleCount ${h.triangleCount} / ${c.triangleCount}`);
  }
  const d = createDecoder(c.sections[0], c.triangles);
  if (c.vertexCount !== h.vertexCount) fail('A.10-8', CORRUPT, `container vertexCount ${c.vertexCount}, HEADER ${h.vertexCount}`);
  if (onSection) onSection(d, 0);
  for (let i = 1; i < c.sections.length; i++) {
    d.addSection(c.sections[i]);
    if (onSection) onSection(d, i);
  }
  if (c.sections.length < h.sectionCount) fail('A.10-9', TRUNCATED, `${c.sections.length} sections, the HEADER needs ${h.sectionCount}`);
  return d;
}

// Internals, exported for the tests of the spec's worked examples (not part of the API).
export const internals = { RangeDecoder, newModels, INT_MODELS, ReplayMesh, traverseCoarse, decodeConnectivity, StaticDecoder };
