// Tests of the reference decoder (js/reference/morphpack_reference.js) against the spec's own
// examples, every decoder vector in conformance/vectors and every stream of the conformance
// corpus. Run from the repository root: node --test js/test/reference.test.js
// Data-driven: every *.json in conformance/vectors and every case of conformance/corpus.json is
// picked up. Needs nothing outside the repository.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync, existsSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import {
  MorphpackError, crc32, readHeader, createDecoder, parseContainer, decodeContainer, internals,
} from '../reference/morphpack_reference.js';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const VECTORS = join(ROOT, 'conformance', 'vectors');
const CONFORMANCE = join(ROOT, 'conformance');

const hex = (s) => Uint8Array.from(s.trim().split(/\s+/), (x) => parseInt(x, 16));

function fnv1a64(u8) {
  let h = 0xcbf29ce484222325n;
  for (const b of u8) h = ((h ^ BigInt(b)) * 0x100000001b3n) & 0xffffffffffffffffn;
  return h.toString(16).padStart(16, '0');
}

const bytesOf = (typed) => new Uint8Array(typed.buffer, typed.byteOffset, typed.byteLength);

function withCrc(section) {
  const s = section.slice();
  const c = crc32(s.subarray(0, s.length - 4));
  new DataView(s.buffer).setUint32(s.length - 4, c, true);
  return s;
}

function assertRejects(fn, rule, message) {
  assert.throws(fn, (e) => {
    assert.ok(e instanceof MorphpackError, `${message}: not a MorphpackError: ${e && e.stack}`);
    if (rule) assert.equal(e.rule, rule, `${message}: ${e.message}`);
    return true;
  }, message);
}

// ---------------------------------------------------------------------------------------------
// The spec's own examples.

test('CRC-32 check value of A.2.2', () => {
  assert.equal(crc32(new TextEncoder().encode('123456789')), 0xcbf43926);
});

test('HEADER example of A.3 reads as its fields', () => {
  const h = readHeader(hex(`01 00 4D 50 4B 1A 01 00 00 00 06 00 00 00 08 00 00 00 02 00 00 00
    03 00 01 00 00 00 80 3E 01 00 00 00 09 BF 0B 93`));
  assert.deepEqual(
    [h.vertexCount, h.triangleCount, h.frameCount, h.basisCount, h.levelCount, h.step, h.levelVertexCounts],
    [6, 8, 2, 3, 1, 0.25, [1]]);
});

test('HEADER rules: each edit behind a recomputed CRC gives its rule', () => {
  const good = hex(`01 00 4D 50 4B 1A 01 00 00 00 06 00 00 00 08 00 00 00 02 00 00 00
    03 00 01 00 00 00 80 3E 01 00 00 00 09 BF 0B 93`);
  const edit = (offset, value) => { const s = good.slice(); s[offset] = value; return withCrc(s); };
  assertRejects(() => readHeader(good.subarray(0, 5)), 'A.2-5', 'short');
  assertRejects(() => readHeader(edit(10, 7).map((x, i) => (i === 10 ? 6 : x))), 'A.2-6', 'CRC');
  assertRejects(() => readHeader(edit(0, 7)), 'A.2-7', 'type 7');
  assertRejects(() => readHeader(edit(0, 2)), 'A.2-1', 'type BASIS');
  assertRejects(() => readHeader(edit(2, 0x4e)), 'A.3-2', 'magic');
  assertRejects(() => readHeader(edit(6, 2)), 'A.3-4', 'version 2');
  assertRejects(() => readHeader(edit(8, 4)), 'A.3-5', 'flag bit 2');
  assertRejects(() => readHeader(edit(25, 1)), 'A.3-5', 'reserved');
  assertRejects(() => readHeader(edit(10, 0)), 'A.3-6', 'V = 0');
  assertRejects(() => readHeader(edit(18, 0)), 'A.3-7', 'F = 0');
  assertRejects(() => readHeader(edit(22, 7)), 'A.3-8', 'K > 3F');
  assertRejects(() => readHeader(edit(24, 33)), 'A.3-9', 'n = 33');
  assertRejects(() => readHeader(edit(29, 0xff).map((x, i) => x)), 'A.3-10', 'negative step');
  assertRejects(() => readHeader(edit(30, 0)), 'A.3-12', 'c_1 = 0');
  assertRejects(() => readHeader(edit(30, 6)), 'A.3-13', 'c_1 = V');
  // A subnormal step is valid (A.3-10).
  const sub = good.slice(); sub.set([1, 0, 0, 0], 26);
  assert.ok(readHeader(withCrc(sub)).step > 0);
});

test('range decoder test vector of A.4.5', () => {
  const { RangeDecoder, newModels, INT_MODELS } = internals;
  const rc = new RangeDecoder(hex('00 51 1E BF E0 46 58 D6 0C 6E 6B 2A 36'), 'test');
  const ctx = newModels(INT_MODELS), m = newModels(1);
  const got = [0, 1, -3, 20, 0, 0, 1000].map(() => rc.integer(ctx, 0));
  assert.deepEqual(got, [0, 1, -3, 20, 0, 0, 1000]);
  assert.deepEqual([rc.bit(m, 0), rc.bit(m, 0), rc.direct(3)], [1, 0, 5]);
  rc.finish();
});

test('octahedron example of A.6.3 and its coarse traversal (A.7.1)', () => {
  const { ReplayMesh, traverseCoarse } = internals;
  const tris = [0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1, 5, 2, 1, 5, 3, 2, 5, 4, 3, 5, 1, 4];
  const mesh = new ReplayMesh(tris, 6);
  const p0 = mesh.planRemoval(0);
  assert.deepEqual(p0, { cycle: [1, 2, 3, 4], fill: [[4, 1, 2], [2, 3, 4]] });
  mesh.applyRemoval(0, p0, 1);
  const p5 = mesh.planRemoval(5);
  assert.deepEqual(p5, { cycle: [1, 4, 3, 2], fill: [[3, 2, 1], [1, 4, 3]] });
  mesh.applyRemoval(5, p5, 1);
  assert.deepEqual([...mesh.trianglesAt(1)], [4, 1, 2, 2, 3, 4, 3, 2, 1, 1, 4, 3]);
  const order = traverseCoarse(mesh);
  assert.deepEqual(order, [
    { vertex: 1, predictor: 'FIRST', refs: [] },
    { vertex: 2, predictor: 'DELTA', refs: [1] },
    { vertex: 4, predictor: 'AVERAGE', refs: [1, 2] },
    { vertex: 3, predictor: 'PARALLELOGRAM', refs: [4, 2, 1, 2, 1, 4, 1, 4, 2] },
  ]);
});

// ---------------------------------------------------------------------------------------------
// Decoder vectors (A.13), data-driven over conformance/vectors/*.json.

// A.13 item 5: the position tolerance, from the decoder's own mean, basis, step and q.
function positionBound(d, q, f) {
  const h = d.header, { mean, basis } = d.basis(), F = h.frameCount, K = h.basisCount;
  const V = h.vertexCount, exact = new Float64Array(3 * V), bound = new Float64Array(3 * V);
  for (let v = 0; v < V; v++) {
    for (let a = 0; a < 3; a++) {
      const j = a * F + f;
      let p = mean[j], mag = Math.abs(mean[j]);
      for (let k = 0; k < K; k++) {
        const t = q[v * K + k] * h.step * basis[k * 3 * F + j];
        p += t;
        mag += Math.abs(t);
      }
      exact[3 * v + a] = p;
      bound[3 * v + a] = (K + 2) * (2 ** -23 * mag + 2 ** -149);
    }
  }
  return { exact, bound };
}

const vectorFiles = existsSync(VECTORS) ? readdirSync(VECTORS).filter((f) => f.endsWith('.json')).sort() : [];

test('conformance/vectors holds decoder vectors', () => {
  assert.ok(vectorFiles.length > 0, `no *.json in ${VECTORS}`);
});

for (const file of vectorFiles) {
  const j = JSON.parse(readFileSync(join(VECTORS, file), 'utf8'));
  const stream = () => new Uint8Array(readFileSync(join(VECTORS, j.stream)));
  const expectsRejection = j.valid === false || j.rule !== undefined || j.expectedRule !== undefined;

  if (expectsRejection) {
    test(`vector ${file}: rejected with its rule`, () => {
      const rule = j.rule ?? j.expectedRule;
      assert.throws(() => decodeContainer(stream()), (e) => {
        assert.ok(e instanceof MorphpackError, e && e.stack);
        if (rule) assert.equal(e.rule, rule, e.message);
        const code = j.code ?? j.result;
        if (typeof code === 'string' && code.startsWith('MPK_')) assert.equal(e.code, code, e.message);
        return true;
      });
    });
    continue;
  }
  if (!j.quantizedHashFnv1a64) {
    test(`vector ${file}: known kind`, { skip: 'neither a valid vector (quantizedHashFnv1a64) nor an invalid one (rule)' }, () => {});
    continue;
  }

  test(`vector ${file}: q after every prefix, triangles, positions`, () => {
    const hashes = [], counts = [];
    const d = decodeContainer(stream(), (dec) => {
      const h = dec.header;
      if (dec.sectionsDecoded < h.sectionCount - h.levelCount) {
        assertRejects(() => dec.quantized(), null, 'q before COARSE');
        return;
      }
      hashes.push(fnv1a64(bytesOf(dec.quantized())));
      counts.push(dec.triangles().length / 3);
    });
    const h = d.header;
    assert.equal(h.vertexCount, j.vertexCount);
    assert.equal(h.frameCount, j.frameCount);
    assert.equal(h.basisCount, j.basisCount);
    assert.equal(h.levelCount, j.levelCount);
    assert.ok(d.complete);
    assert.deepEqual(hashes, j.quantizedHashFnv1a64, 'FNV-1a 64 of q after COARSE and each LEVEL');
    // q.bin: the final q, V x K little-endian i32 (format inferred from the data, see notes).
    const qref = new Uint8Array(readFileSync(join(VECTORS, j.quantized)));
    const q = d.quantized();
    assert.deepEqual(bytesOf(q), qref, 'q.bin');
    // Triangles: M_(s*) after r levels has T - 2 (c_1 + .. + c_s*) triangles (A.6.2: each
    // removal replaces m by m - 2), the full list at the end.
    const c = h.levelVertexCounts;
    const expected = [];
    for (let r = 0; r <= h.levelCount; r++) {
      let removed = 0;
      for (let s = 0; s < h.levelCount - r; s++) removed += c[s];
      expected.push(h.triangleCount - 2 * removed);
    }
    assert.deepEqual(counts, expected);
    assert.deepEqual(d.triangles(), d.fullTriangles());
    if (j.trianglesHashFnv1a64) {
      assert.equal(d.fullTriangles().length, 3 * j.triangleCount);
      assert.equal(fnv1a64(bytesOf(d.fullTriangles())), j.trianglesHashFnv1a64);
    }
    // Positions: pos.bin holds binary32 xyz per vertex, frame after frame of positionFrames.
    const pos = new Float32Array(new Uint8Array(readFileSync(join(VECTORS, j.positions))).buffer);
    const V = h.vertexCount;
    assert.equal(pos.length, 3 * V * j.positionFrames.length);
    j.positionFrames.forEach((f, i) => {
      const p = d.positions(f);
      const { exact, bound } = positionBound(d, q, f);
      for (let e = 0; e < 3 * V; e++) {
        const ref = pos[i * 3 * V + e];
        assert.ok(Math.abs(p[e] - exact[e]) <= bound[e], `frame ${f} element ${e}: ${p[e]} vs exact ${exact[e]}`);
        assert.ok(Math.abs(ref - exact[e]) <= bound[e], `pos.bin frame ${f} element ${e}: ${ref} vs exact ${exact[e]}`);
        if (j.positionTolerance !== undefined) assert.ok(Math.abs(p[e] - ref) <= j.positionTolerance);
      }
    });
  });

  test(`vector ${file}: every prefix of every section fails and leaves the state`, () => {
    const c = parseContainer(stream());
    const d = createDecoder(c.sections[0], c.triangles);
    for (let L = 0; L < c.sections[0].length; L++) assertRejects(() => readHeader(c.sections[0].subarray(0, L)), null, `HEADER prefix ${L}`);
    for (let i = 1; i < c.sections.length; i++) {
      const s = c.sections[i];
      for (let L = 0; L < s.length; L++) assertRejects(() => d.addSection(s.subarray(0, L)), null, `section ${i} prefix ${L}`);
      // With the CRC recomputed the prefix reaches the payload rules.
      for (let L = 6; L < s.length; L += Math.max(1, Math.floor(s.length / 24))) {
        assertRejects(() => d.addSection(withCrc(s.subarray(0, L + 0).slice(0, L))), null, `section ${i} prefix ${L}, CRC recomputed`);
      }
      d.addSection(s);
    }
    assert.ok(d.complete);
    assertRejects(() => d.addSection(c.sections[c.sections.length - 1]), 'A.2-1', 'a section after the last');
  });

  test(`vector ${file}: altered bytes behind a recomputed CRC never crash`, () => {
    const c = parseContainer(stream());
    let d = createDecoder(c.sections[0], c.triangles);
    for (let i = 1; i < c.sections.length; i++) {
      const s = c.sections[i];
      const step = Math.max(1, Math.floor((s.length - 4) / 12));
      for (let o = 0; o < s.length - 4; o += step) {
        const bad = s.slice();
        bad[o] ^= o < 2 ? 0x01 : 0x5a;
        try {
          d.addSection(withCrc(bad));
          // Accepted (a tail byte, A.4.4 note): start again up to section i - 1.
          d = createDecoder(c.sections[0], c.triangles);
          for (let k = 1; k < i; k++) d.addSection(c.sections[k]);
        } catch (e) {
          assert.ok(e instanceof MorphpackError, `section ${i} byte ${o}: ${e.stack}`);
        }
      }
      d.addSection(s);
    }
    assert.ok(d.complete);
  });
}

// ---------------------------------------------------------------------------------------------
// The corpus: every valid file decodes and matches its decoded-form data; every STREAM_INVALID
// case is rejected.

function loadGltf(path) {
  const u8 = new Uint8Array(readFileSync(path));
  let json, bin = null;
  if (u8.length >= 12 && u8[0] === 0x67 && u8[1] === 0x6c && u8[2] === 0x54 && u8[3] === 0x46) {
    const dv = new DataView(u8.buffer, u8.byteOffset);
    let o = 12;
    while (o + 8 <= u8.length) {
      const len = dv.getUint32(o, true), type = dv.getUint32(o + 4, true);
      const chunk = u8.subarray(o + 8, o + 8 + len);
      if (type === 0x4e4f534a) json = JSON.parse(new TextDecoder().decode(chunk));
      else if (type === 0x004e4942) bin = chunk;
      o += 8 + len;
    }
  } else json = JSON.parse(new TextDecoder().decode(u8));
  const buffers = (json.buffers || []).map((b, i) => {
    if (b.uri === undefined) return i === 0 ? bin : null;
    const m = /^data:[^;,]*;base64,(.*)$/.exec(b.uri);
    if (m) return new Uint8Array(Buffer.from(m[1], 'base64'));
    return new Uint8Array(readFileSync(join(dirname(path), decodeURIComponent(b.uri))));
  });
  const view = (i) => {
    const bv = json.bufferViews[i];
    return buffers[bv.buffer].subarray(bv.byteOffset || 0, (bv.byteOffset || 0) + bv.byteLength);
  };
  const NCOMP = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4 };
  const SIZE = { 5121: 1, 5123: 2, 5125: 4, 5126: 4 };
  // Accessor values as numbers (null without bufferView).
  const accessor = (i) => {
    const acc = json.accessors[i];
    if (acc.bufferView === undefined) return null;
    const bv = json.bufferViews[acc.bufferView], data = view(acc.bufferView);
    const n = NCOMP[acc.type], size = SIZE[acc.componentType], stride = bv.byteStride || n * size;
    const dv = new DataView(data.buffer, data.byteOffset, data.byteLength);
    const out = new Array(acc.count * n);
    for (let e = 0; e < acc.count; e++) {
      for (let c = 0; c < n; c++) {
        const o = (acc.byteOffset || 0) + e * stride + c * size;
        out[e * n + c] = acc.componentType === 5126 ? dv.getFloat32(o, true)
          : acc.componentType === 5125 ? dv.getUint32(o, true)
            : acc.componentType === 5123 ? dv.getUint16(o, true) : dv.getUint8(o);
      }
    }
    return out;
  };
  return { json, view, accessor };
}

const EXT = 'EXT_morph_pca_compression';

// Decodes every compressed mesh of a file; returns per mesh { mesh, ext, decoder, maps }.
function decodeFile(g) {
  const out = [];
  for (const mesh of g.json.meshes || []) {
    const ext = mesh.extensions && mesh.extensions[EXT];
    if (!ext) continue;
    const sec = ext.sections;
    // spec/README.md section 4: vertex maps and the derived triangle list.
    const maps = [];
    let offset = 0;
    const tris = [];
    mesh.primitives.forEach((p, i) => {
      const N = g.json.accessors[p.attributes.POSITION].count;
      const e = ext.primitives[i] || {};
      const map = e.vertexMap !== undefined ? g.accessor(e.vertexMap) : Array.from({ length: N }, (_, j) => offset + j);
      offset += N;
      maps.push(map);
      if (sec.connectivity !== undefined) return;
      const idx = p.indices !== undefined ? g.accessor(p.indices) : Array.from({ length: N }, (_, j) => j);
      for (let t = 0; t + 2 < idx.length; t += 3) {
        const a = map[idx[t]], b = map[idx[t + 1]], c = map[idx[t + 2]];
        if (a !== b && b !== c && c !== a) tris.push(a, b, c);
      }
    });
    const order = [sec.header];
    if (sec.connectivity !== undefined) order.push(sec.connectivity);
    order.push(sec.basis, sec.grouping, sec.coarse, ...sec.levels);
    const d = createDecoder(g.view(order[0]), sec.connectivity !== undefined ? null : Uint32Array.from(tris));
    const progressive = [];
    for (const v of order.slice(1)) {
      d.addSection(g.view(v));
      if (d.sectionsDecoded > d.header.sectionCount - d.header.levelCount - 1) progressive.push(d.quantized());
    }
    assert.ok(d.complete);
    out.push({ mesh, ext, d, maps, progressive });
  }
  return out;
}

const within = (x, y, M) => Math.abs(x - y) <= 2 ** -16 * (1 + M);

// spec/README.md section 2 (decoded form) and rules R22, R23 against the decoded stream.
function checkDecodedForm(g, { mesh, ext, d, maps }) {
  const h = d.header, K = h.basisCount, F = h.frameCount, q = d.quantized();
  const { mean, basis } = d.basis();
  const frame0 = d.positions(0);
  assert.equal(ext.vertexCount, h.vertexCount);
  mesh.primitives.forEach((p, i) => {
    const map = maps[i];
    // Base POSITION: frame 0, min/max (R22) and data (R23) within section 10's tolerance.
    const base = g.json.accessors[p.attributes.POSITION];
    let M = 0;
    for (const v of map) for (let a = 0; a < 3; a++) M = Math.max(M, Math.abs(frame0[3 * v + a]));
    for (let a = 0; a < 3; a++) {
      const vals = map.map((v) => frame0[3 * v + a]);
      assert.ok(within(base.min[a], Math.min(...vals), M), `base min[${a}]`);
      assert.ok(within(base.max[a], Math.max(...vals), M), `base max[${a}]`);
    }
    const baseData = g.accessor(p.attributes.POSITION);
    if (baseData) map.forEach((v, e) => { for (let a = 0; a < 3; a++) assert.ok(within(baseData[3 * e + a], frame0[3 * v + a], M), `base ${e}`); });
    // Targets: q on axis a, exactly; then the three unit mean targets.
    assert.equal(p.targets.length, 3 * K + 3);
    p.targets.forEach((t, ti) => {
      const acc = g.json.accessors[t.POSITION];
      const value = (e, a) => (ti < 3 * K ? (a === ti % 3 ? q[map[e] * K + Math.floor(ti / 3)] : 0) : a === ti - 3 * K ? 1 : 0);
      for (let a = 0; a < 3; a++) {
        const vals = map.map((_, e) => value(e, a));
        assert.equal(acc.min[a], Math.min(...vals), `target ${ti} min[${a}]`);
        assert.equal(acc.max[a], Math.max(...vals), `target ${ti} max[${a}]`);
      }
      const data = g.accessor(t.POSITION);
      if (data) map.forEach((_, e) => { for (let a = 0; a < 3; a++) assert.equal(data[3 * e + a], value(e, a), `target ${ti} element ${e}`); });
    });
    // With sections.connectivity the indices are the decoded triangle list (section 4).
    if (ext.sections.connectivity !== undefined) {
      const acc = g.json.accessors[p.indices];
      assert.equal(acc.count, 3 * h.triangleCount);
      assert.equal(acc.bufferView, undefined);
    }
  });
  // Clip weights (section 2), when the output has data.
  for (const clip of ext.clips) {
    const sampler = g.json.animations[clip.animation].samplers[clip.sampler];
    const w = g.accessor(sampler.output);
    if (!w) continue;
    const expect = [];
    for (let jf = 0; jf < clip.frameCount; jf++) {
      const gf = clip.firstFrame + jf;
      for (let k = 0; k < K; k++) for (let a = 0; a < 3; a++) expect.push(h.step * (basis[k * 3 * F + a * F + gf] - basis[k * 3 * F + a * F]));
      for (let a = 0; a < 3; a++) expect.push(mean[a * F + gf] - mean[a * F]);
    }
    const M = Math.max(0, ...expect.map(Math.abs));
    assert.equal(w.length, expect.length);
    w.forEach((x, e) => assert.ok(within(x, expect[e], M), `clip weight ${e}: ${x} vs ${expect[e]}`));
  }
}

const corpus = existsSync(join(CONFORMANCE, 'corpus.json')) ? JSON.parse(readFileSync(join(CONFORMANCE, 'corpus.json'), 'utf8')).cases : [];

test('conformance/corpus.json lists cases', () => {
  assert.ok(corpus.length > 0);
});

for (const c of corpus) {
  if (c.valid) {
    test(`corpus ${c.file}: decodes, decoded form matches`, () => {
      const g = loadGltf(join(CONFORMANCE, c.file));
      const meshes = decodeFile(g);
      assert.ok(meshes.length > 0, 'no compressed mesh');
      for (const m of meshes) checkDecodedForm(g, m);
    });
  } else if (c.code === 'STREAM_INVALID') {
    test(`corpus ${c.file}: stream rejected (${c.note})`, () => {
      const g = loadGltf(join(CONFORMANCE, c.file));
      // The note names the rule broken when it is one of Appendix A (A.x-y).
      const named = /\bA\.\d+-\d+a?\b/.exec(c.note || '');
      assertRejects(() => decodeFile(g), named ? named[0] : null, c.file);
    });
  }
}
