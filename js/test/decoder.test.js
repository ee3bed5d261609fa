// The WebAssembly decoder (morphpack_decoder.js) on the decoder vectors of conformance/vectors
// (spec A.13): quantized coefficients bit-exact after COARSE and after every LEVEL, the decoded
// CONNECTIVITY triangles, positions within the vector's tolerance; and the API's contract.
// Needs the wasm built (bash scripts/build-wasm.sh); nothing outside the repository.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { MorphpackDecoder, MorphpackError, MorphpackStream } from '../morphpack_decoder.js';
import { readVectors, parseContainer, fnv1a64 } from './helpers/vectors.js';

await MorphpackDecoder.ready;
const vectors = readVectors();

test('there are decoder vectors', () => {
  assert.ok(vectors.length >= 8, `${vectors.length} vectors`);
});

for (const v of vectors) {
  test(`vector ${v.name}: q after every section prefix, triangles, positions`, () => {
    const c = parseContainer(v.mpk);
    const info = MorphpackDecoder.readHeader(c.sections[0]);
    assert.equal(info.vertexCount, v.json.vertexCount);
    assert.equal(info.frameCount, v.json.frameCount);
    assert.equal(info.basisCount, v.json.basisCount);
    assert.equal(info.levelCount, v.json.levelCount);
    assert.equal(info.hasConnectivity, c.version === 2);
    const s = MorphpackDecoder.createStream(c.sections[0], c.triangles);
    const coarseAt = c.version === 2 ? 4 : 3;
    const hashes = [];
    for (let i = 1; i < c.sections.length; i++) {
      s.addSection(c.sections[i]);
      assert.equal(s.sectionsDone, i + 1);
      if (i >= coarseAt) {
        hashes.push(fnv1a64(s.getQuantized()));
        assert.equal(s.levelsRefined, i - coarseAt);
      }
    }
    assert.deepEqual(hashes, v.json.quantizedHashFnv1a64);
    assert.deepEqual(s.getQuantized(), v.quantized);
    if (v.json.trianglesHashFnv1a64) {
      assert.equal(fnv1a64(s.getIndices()), v.json.trianglesHashFnv1a64);
    } else {
      assert.deepEqual(s.getIndices(), c.triangles);
    }
    // Every level refined: the current level of detail is the full mesh.
    assert.deepEqual(s.getTriangles(), s.getIndices());
    const V = info.vertexCount;
    const frames = v.json.positionFrames;
    for (let j = 0; j < frames.length; j++) {
      const got = s.getPositions(frames[j]);
      const want = v.positions.subarray(3 * V * j, 3 * V * (j + 1));
      let worst = 0;
      for (let i = 0; i < got.length; i++) worst = Math.max(worst, Math.abs(got[i] - want[i]));
      assert.ok(worst <= v.json.positionTolerance, `frame ${frames[j]}: ${worst} > ${v.json.positionTolerance}`);
    }
    // Coefficients are q * step, as floats.
    const coeff = s.getCoefficients(), q = s.getQuantized();
    for (let i = 0; i < q.length; i++) assert.equal(coeff[i], Math.fround(q[i] * info.coefficientStep));
    const { mean, basis } = s.getBasis();
    assert.equal(mean.length, 3 * info.frameCount);
    assert.equal(basis.length, 3 * info.frameCount * info.basisCount);
    s.dispose();
  });

  test(`vector ${v.name}: decodeContainer and decode agree with the section-by-section stream`, () => {
    const whole = MorphpackDecoder.decodeContainer(v.mpk);
    assert.ok(whole instanceof MorphpackStream);
    assert.deepEqual(whole.getQuantized(), v.quantized);
    const c = parseContainer(v.mpk);
    const r = MorphpackDecoder.decode(c.sections[0], c.sections.slice(1), c.triangles);
    assert.deepEqual(r.quantized, v.quantized);
    assert.deepEqual(r.indices, whole.getIndices());
    assert.deepEqual(r.basis, whole.getBasis().basis);
    assert.deepEqual(r.mean, whole.getBasis().mean);
    assert.deepEqual(r.coefficients, whole.getCoefficients());
    assert.equal(r.levelsRefined, r.info.levelCount);
    whole.dispose();
  });
}

test('a disposed stream throws on use; dispose is idempotent', () => {
  const s = MorphpackDecoder.decodeContainer(vectors[0].mpk);
  s.dispose();
  s.dispose();
  assert.throws(() => s.getQuantized(), (e) => e instanceof MorphpackError && /disposed/.test(e.message));
  assert.throws(() => s.addSection(new Uint8Array(8)), MorphpackError);
});

test('queries before COARSE are refused with MPK_ERROR_ORDER', () => {
  const c = parseContainer(vectors[0].mpk);
  const s = MorphpackDecoder.createStream(c.sections[0], c.triangles);
  assert.throws(() => s.getBasis(), (e) => e.code === -10 && e.codeName === 'MPK_ERROR_ORDER');
  assert.throws(() => s.getQuantized(), (e) => e.code === -10);
  s.dispose();
});

test('the error message has the contract form', () => {
  const c = parseContainer(vectors[0].mpk);
  const s = MorphpackDecoder.createStream(c.sections[0], c.triangles);
  const bad = c.sections[1].slice();
  bad[bad.length - 1] ^= 1; // the CRC
  try {
    s.addSection(bad);
    assert.fail('accepted a section with a wrong CRC');
  } catch (e) {
    assert.ok(e instanceof MorphpackError);
    assert.equal(e.code, -5);
    assert.equal(e.codeName, 'MPK_ERROR_CHECKSUM');
    assert.equal(e.section, c.version === 2 ? 'CONNECTIVITY' : 'BASIS');
    assert.ok(e.detail.length > 0);
    assert.equal(e.message, `${e.section}: MPK_ERROR_CHECKSUM: ${e.detail}`);
  }
  s.dispose();
});

test('instantiate() from a file: URL, bytes or a compiled module decodes the same', async () => {
  const url = new URL('../morphpack_decoder.wasm', import.meta.url);
  const { readFileSync } = await import('node:fs');
  const bytes = readFileSync(url);
  for (const source of [url, bytes, new WebAssembly.Module(bytes)]) {
    assert.equal(await MorphpackDecoder.instantiate(source), MorphpackDecoder);
    const s = MorphpackDecoder.decodeContainer(vectors[0].mpk);
    assert.deepEqual(s.getQuantized(), vectors[0].quantized);
    s.dispose();
  }
  await assert.rejects(MorphpackDecoder.instantiate({}), TypeError);
});
