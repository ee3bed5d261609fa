// Tests of the reference decoder (js/reference/morphpack_reference.js) against the spec's own
// examples, every decoder vector in conformance/vectors and every stream of the conformance
// corpus. Run from the repository root: node --test js/test/reference.test.js
// Data-driven: every *.json in conformance/vectors, every entry of
// conformance/vectors/manifests/invalid.json and every case of conformance/corpus.json is
// picked up. Needs nothing outside the repository.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync, existsSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import {
  MorphpackError, crc32, readHeader, createDecoder, parseContainer, decodeContainer, internals,
} from '../reference/morphpack_reference.js';
import { parseGltf, decodeGltfStreams, meshViolations, bufferViolations } from '../reference/gltf.js';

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
  assertRejects(() => readHeader(edit(18, 0)), 'A.3-14', 'F = 0');
  assertRejects(() => readHeader(edit(1, 1)), 'A.2-3', 'HEADER index 1');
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
// The corpus: every valid file decodes, matches its decoded form and passes R20, R22, R23 and
// R26 to R29; every case of those rules is found broken by its check; every STREAM_INVALID case
// is rejected.

function loadGltf(path) {
  return parseGltf(new Uint8Array(readFileSync(path)), (uri) => new Uint8Array(readFileSync(join(dirname(path), uri))));
}

const corpus = existsSync(join(CONFORMANCE, 'corpus.json')) ? JSON.parse(readFileSync(join(CONFORMANCE, 'corpus.json'), 'utf8')).cases : [];

test('conformance/corpus.json lists cases', () => {
  assert.ok(corpus.length > 0);
});

// The rules gltf.js checks on a decoded file (spec/README.md section 6).
const CHECKED = new Set(['R20', 'R22', 'R23', 'R26', 'R27', 'R28', 'R29']);
const ruleOfCode = new Map(corpus.filter((c) => c.code && c.rule).map((c) => [c.code, c.rule]));

function violations(g) {
  let v = bufferViolations(g);
  const meshes = decodeGltfStreams(g);
  for (const m of meshes) v = v.concat(meshViolations(g, m));
  return { meshes, v };
}

for (const c of corpus) {
  if (c.valid) {
    test(`corpus ${c.file}: decodes, decoded form matches, R20 R22 R23 R26-R29 hold`, () => {
      const g = loadGltf(join(CONFORMANCE, c.file));
      const { meshes, v } = violations(g);
      assert.ok(meshes.length > 0, 'no compressed mesh');
      for (const m of meshes) {
        assert.ok(m.decoder.complete);
        assert.equal(m.progressive.length, m.decoder.header.levelCount + 1);
      }
      assert.deepEqual(v, []);
    });
  } else if (CHECKED.has(c.rule)) {
    test(`corpus ${c.file}: the stream decodes, ${c.rule} ${c.code} found`, () => {
      const g = loadGltf(join(CONFORMANCE, c.file));
      const { v } = violations(g);
      const found = new Set(v.map((x) => x.rule));
      assert.ok(found.has(c.rule), `${c.rule} not found; found ${JSON.stringify(v.slice(0, 3))}`);
      // Nothing beyond the case's own rule and those it lists as also broken.
      const allowed = new Set([c.rule, ...(c.also || []).map((x) => ruleOfCode.get(x) ?? x)]);
      for (const x of v) assert.ok(allowed.has(x.rule), `unexpected ${x.rule}: ${x.message}`);
    });
  } else if (c.code === 'STREAM_INVALID') {
    test(`corpus ${c.file}: stream rejected (${c.note})`, () => {
      const g = loadGltf(join(CONFORMANCE, c.file));
      // The note names the rule broken when it is one of Appendix A (A.x-y).
      const named = /\bA\.\d+-\d+a?\b/.exec(c.note || '');
      assertRejects(() => decodeGltfStreams(g), named ? named[0] : null, c.file);
    });
  }
}

test('corpus: every case of R20, R22, R23, R26-R29 is checked, and the valid files too', () => {
  const byRule = (r) => corpus.filter((c) => !c.valid && c.rule === r).length;
  for (const r of ['R20', 'R22', 'R23', 'R26', 'R27', 'R28', 'R29']) assert.ok(byRule(r) > 0, `no corpus case of ${r}`);
  assert.ok(corpus.some((c) => c.valid && !/earlier-form/.test(c.file)) && corpus.some((c) => c.valid && /earlier-form/.test(c.file)), 'valid files of both forms');
});

// ---------------------------------------------------------------------------------------------
// Invalid decoder vectors (conformance/vectors/manifests/invalid.json): each rejected with its
// rule (or one of otherRules; for A.15-1 the connectivityRule named in the message), with its
// code or the spec's (specCode), at its stage: for stage 'section' every section before it is
// accepted and section `section` is rejected.

const INVALID_MANIFEST = join(VECTORS, 'manifests', 'invalid.json');
const invalidVectors = existsSync(INVALID_MANIFEST) ? JSON.parse(readFileSync(INVALID_MANIFEST, 'utf8')).vectors : [];

test('conformance/vectors/manifests/invalid.json lists invalid vectors', () => {
  assert.ok(invalidVectors.length > 0, `no vectors in ${INVALID_MANIFEST}`);
});

function checkRejection(e, v) {
  assert.ok(e instanceof MorphpackError, `${v.file}: not a MorphpackError: ${e && e.stack}`);
  const rules = [v.rule, ...(v.otherRules || [])];
  assert.ok(rules.includes(e.rule), `${v.file}: rule ${e.rule}, expected ${rules.join(' or ')}: ${e.message}`);
  if (v.connectivityRule) assert.match(e.message, new RegExp(`\\b${v.connectivityRule}\\b`), `${v.file}: ${e.message}`);
  const codes = [v.code, v.specCode].filter(Boolean);
  assert.ok(codes.includes(e.code), `${v.file}: code ${e.code}, expected ${codes.join(' or ')}`);
  return true;
}

for (const v of invalidVectors) {
  test(`invalid vector ${v.file}: rejected with ${v.rule} at ${v.stage}${v.stage === 'section' ? ` ${v.section}` : ''}`, () => {
    const u8 = new Uint8Array(readFileSync(join(VECTORS, v.file)));
    assert.throws(() => decodeContainer(u8), (e) => checkRejection(e, v));
    if (v.stage === 'container') return;
    const c = parseContainer(u8);
    if (v.stage === 'header' || v.stage === 'create') {
      if (v.stage === 'create') readHeader(c.sections[0]);
      assert.throws(() => createDecoder(c.sections[0], c.triangles), (e) => checkRejection(e, v));
      return;
    }
    assert.equal(v.stage, 'section');
    const d = createDecoder(c.sections[0], c.triangles);
    for (let i = 1; i < v.section; i++) d.addSection(c.sections[i]);
    assert.throws(() => d.addSection(c.sections[v.section]), (e) => checkRejection(e, v));
  });
}

// ---------------------------------------------------------------------------------------------
// Container (A.10) and creation rules, on the first vector of each container version.

const firstVector = (pred) => vectorFiles.map((f) => JSON.parse(readFileSync(join(VECTORS, f), 'utf8')))
  .filter((j) => j.quantizedHashFnv1a64).map((j) => new Uint8Array(readFileSync(join(VECTORS, j.stream))))
  .find((u8) => pred(parseContainer(u8)));

test('container rules A.10: prefixes, trailing byte, version, counts', () => {
  const u8 = firstVector((c) => c.version === 1);
  assert.ok(u8, 'no version 1 container among the vectors');
  const expect = (bytes, rule) => assertRejects(() => decodeContainer(bytes), rule, rule);
  expect(u8.subarray(0, 3), 'A.10-1');
  expect(u8.subarray(0, 19), 'A.10-3');
  expect(u8.subarray(0, 22), 'A.10-6');
  expect(u8.subarray(0, u8.length - 1), 'A.10-7');
  const longer = new Uint8Array(u8.length + 1); longer.set(u8);
  expect(longer, 'A.10-7');
  const edit = (offset, value) => { const c = u8.slice(); new DataView(c.buffer).setUint32(offset, value, true); return c; };
  expect(edit(0, 0x434b504e), 'A.10-2');
  expect(edit(4, 3), 'A.10-4');
  expect(edit(16, 3), 'A.10-5');
  expect(edit(16, 37), 'A.10-5');
  expect(edit(12, 2 ** 25 + 1), 'A.10-5');
  expect(edit(8, parseContainer(u8).vertexCount + 1), 'A.10-8');
  for (let L = 0; L < Math.min(u8.length, 400); L++) assertRejects(() => decodeContainer(u8.subarray(0, L)), null, `prefix ${L}`);
});

test('A.9-2 applies to a stream with a CONNECTIVITY section, at creation', () => {
  const u8 = firstVector((c) => c.version === 2);
  assert.ok(u8, 'no version 2 container among the vectors');
  const header = parseContainer(u8).sections[0];
  const h = readHeader(header);
  const withV = (V) => { const s = header.slice(); new DataView(s.buffer).setUint32(2 + 8, V, true); return withCrc(s); };
  createDecoder(withV(3 * h.triangleCount + 3), null);
  assertRejects(() => createDecoder(withV(3 * h.triangleCount + 4), null), 'A.9-2', 'V = 3T + 4');
  assertRejects(() => createDecoder(header, new Uint32Array(3 * h.triangleCount)), null, 'a triangle list with flag bit 0');
});

test('A.9 rules on the triangle list given by the carrier', () => {
  const u8 = firstVector((c) => c.version === 1);
  const c = parseContainer(u8);
  assertRejects(() => createDecoder(c.sections[0], c.triangles.subarray(0, c.triangles.length - 3)), 'A.9-1', 'T - 1 triangles');
  const bad = c.triangles.slice(); bad[7] = c.vertexCount;
  assertRejects(() => createDecoder(c.sections[0], bad), 'A.9-3', 'index V');
  assertRejects(() => createDecoder(c.sections[0], null), null, 'no triangle list');
});
