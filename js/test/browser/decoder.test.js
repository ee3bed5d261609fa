// The wasm decoder in Chromium, bit for bit: every decoder vector of conformance/vectors (q
// after COARSE and after each LEVEL against the vector's FNV-1a hashes, the final q against
// q.bin, triangles, positions against pos.bin within the vector's tolerance) and every valid
// stream of the conformance corpus (q, triangles and positions against the project's
// independent JS reference decoder, js/reference), on the main thread and in a Worker
// (MorphpackDecoder.decodeAsync after useWorkers). Needs only the repository's data.

import { test, assert, fetchBytes, fetchJson } from './harness.js';
import { MorphpackDecoder } from 'morphpack';
import * as Reference from '../../reference/morphpack_reference.js';
import { compressedMeshes, fnv1a64, bytesOf } from './gltf-data.js';

const VECTORS = '/repo/conformance/vectors/';
const vectorFiles = (await fetchJson(VECTORS)).filter((f) => f.endsWith('.json'));
const corpus = (await fetchJson('/repo/conformance/corpus.json')).cases;

test('conformance/vectors and the corpus are listed', () => {
  assert.ok(vectorFiles.length > 0, 'no decoder vectors');
  assert.ok(corpus.some((c) => c.valid), 'no valid corpus case');
});

function checkPositions(actual, expected, tolerance, what) {
  assert.equal(actual.length, expected.length, `${what}: length`);
  for (let e = 0; e < actual.length; e++) {
    if (!(Math.abs(actual[e] - expected[e]) <= tolerance))
      throw new Error(`${what}: element ${e} is ${actual[e]}, expected ${expected[e]} (tolerance ${tolerance})`);
  }
}

async function inWorker(header, sections, triangles) {
  await MorphpackDecoder.useWorkers(1);
  try {
    return await MorphpackDecoder.decodeAsync(header, sections, triangles);
  } finally {
    await MorphpackDecoder.useWorkers(0);
  }
}

for (const file of vectorFiles) {
  test(`vector ${file}`, async () => {
    await MorphpackDecoder.ready;
    const j = await fetchJson(VECTORS + file);
    const mpk = await fetchBytes(VECTORS + j.stream);
    const c = Reference.parseContainer(mpk);
    const s = MorphpackDecoder.createStream(c.sections[0], c.triangles);
    try {
      assert.equal(s.info.vertexCount, j.vertexCount, 'vertexCount');
      assert.equal(s.info.frameCount, j.frameCount, 'frameCount');
      assert.equal(s.info.basisCount, j.basisCount, 'basisCount');
      assert.equal(s.info.levelCount, j.levelCount, 'levelCount');
      const hashes = [];
      const first = c.sections.length - j.levelCount - 1; // index of COARSE
      for (let i = 1; i < c.sections.length; i++) {
        s.addSection(c.sections[i]);
        if (i >= first) hashes.push(fnv1a64(bytesOf(s.getQuantized())));
      }
      assert.equal(JSON.stringify(hashes), JSON.stringify(j.quantizedHashFnv1a64), 'FNV-1a 64 of q after COARSE and each LEVEL');
      const q = s.getQuantized();
      assert.arraysEqual(bytesOf(q), await fetchBytes(VECTORS + j.quantized), 'q.bin');
      if (j.trianglesHashFnv1a64) assert.equal(fnv1a64(bytesOf(s.getIndices())), j.trianglesHashFnv1a64, 'triangles');
      assert.arraysEqual(s.getTriangles(), s.getIndices(), 'triangles after the last level');
      const pos = new Float32Array((await fetchBytes(VECTORS + j.positions)).buffer);
      const V = j.vertexCount;
      j.positionFrames.forEach((f, i) => checkPositions(s.getPositions(f), pos.subarray(i * 3 * V, (i + 1) * 3 * V), j.positionTolerance, `pos.bin frame ${f}`));
      // The one-shot calls give the same q: decodeContainer, decode, decodeAsync in a Worker.
      const whole = MorphpackDecoder.decodeContainer(mpk);
      try {
        assert.arraysEqual(whole.getQuantized(), q, 'decodeContainer q');
      } finally {
        whole.dispose();
      }
      const once = MorphpackDecoder.decode(c.sections[0], c.sections.slice(1), c.triangles);
      assert.arraysEqual(once.quantized, q, 'decode q');
      const w = await inWorker(c.sections[0], c.sections.slice(1), c.triangles);
      assert.arraysEqual(w.quantized, q, 'decodeAsync (Worker) q');
      assert.arraysEqual(w.basis, once.basis, 'decodeAsync (Worker) basis');
      assert.arraysEqual(w.coefficients, once.coefficients, 'decodeAsync (Worker) coefficients');
    } finally {
      s.dispose();
    }
  });
}

for (const c of corpus.filter((x) => x.valid)) {
  test(`corpus ${c.file}`, async () => {
    await MorphpackDecoder.ready;
    const bytes = await fetchBytes(`/repo/conformance/${c.file}`);
    const meshes = await compressedMeshes(bytes, new URL(`/repo/conformance/${c.file}`, location.href));
    assert.ok(meshes.length > 0, 'no compressed mesh');
    for (const m of meshes) {
      const what = `${c.file} mesh ${m.mesh}`;
      const ref = Reference.createDecoder(m.header, m.triangles);
      const s = MorphpackDecoder.createStream(m.header, m.triangles);
      try {
        const coarse = m.sections.length - m.ext.levelCount; // sections after the HEADER up to COARSE
        m.sections.forEach((sec, i) => {
          s.addSection(sec);
          ref.addSection(sec);
          if (i + 1 >= coarse) {
            assert.arraysEqual(s.getQuantized(), ref.quantized(), `${what}: q after section ${i + 1}`);
            assert.arraysEqual(s.getTriangles(), ref.triangles(), `${what}: triangles after section ${i + 1}`);
          }
        });
        assert.arraysEqual(s.getIndices(), ref.fullTriangles(), `${what}: full triangle list`);
        const F = s.info.frameCount;
        for (const f of new Set([0, F >> 1, F - 1])) {
          const p = s.getPositions(f);
          let peak = 1;
          const r = ref.positions(f);
          for (const x of r) peak = Math.max(peak, Math.abs(x));
          // conformance/vectors.cpp's position tolerance: sums of K products in another order.
          checkPositions(p, r, 1e-5 * peak, `${what}: frame ${f}`);
        }
        const w = await inWorker(m.header, m.sections, m.triangles);
        assert.arraysEqual(w.quantized, s.getQuantized(), `${what}: decodeAsync (Worker) q`);
      } finally {
        s.dispose();
      }
    }
  });
}

test('decodeAsync in a Worker rejects a corrupted stream with its code, and the worker keeps working', async () => {
  await MorphpackDecoder.ready;
  const j = await fetchJson(VECTORS + vectorFiles[0]);
  const c = Reference.parseContainer(await fetchBytes(VECTORS + j.stream));
  const bad = c.sections.map((x) => x.slice());
  const last = bad[bad.length - 1];
  last[last.length >> 1] ^= 0x40; // the CRC of the last section no longer holds
  await MorphpackDecoder.useWorkers(1);
  try {
    const e = await assert.rejects(MorphpackDecoder.decodeAsync(bad[0], bad.slice(1), c.triangles));
    assert.ok(e && typeof e.code === 'number' && e.code < 0, `expected a MorphpackError with a negative code, got ${e}`);
    assert.ok(/^MPK_ERROR_/.test(e.codeName), `codeName ${e.codeName}`);
    const ok = await MorphpackDecoder.decodeAsync(c.sections[0], c.sections.slice(1), c.triangles);
    assert.equal(ok.quantized.length, j.vertexCount * j.basisCount, 'q after the failed job');
  } finally {
    await MorphpackDecoder.useWorkers(0);
  }
});
