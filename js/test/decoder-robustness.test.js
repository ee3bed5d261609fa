// The WebAssembly decoder on damaged input, built from the decoder vectors of conformance/vectors:
// every truncation prefix of every section, corrupted bytes (with and without the CRC fixed),
// sections out of order, trailing bytes, a future version, headers declaring sizes above the
// memory bound; a thrown MorphpackError with the right code every time, never a trap, and the
// stream still usable after a failed section. The same through decodeAsync in worker threads
// (a rejected promise; the worker answers the next job), and a worker that dies.
// Needs the wasm built (bash scripts/build-wasm.sh); nothing outside the repository.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { MorphpackDecoder, MorphpackError, MorphpackResult as R } from '../morphpack_decoder.js';
import { readVectors, parseContainer, fnv1a64 } from './helpers/vectors.js';

await MorphpackDecoder.ready;
const vectors = readVectors();

// CRC-32 (IEEE, reflected), to rebuild a section's trailer after changing its bytes.
const CRC_TABLE = new Uint32Array(256).map((_, n) => {
  let c = n;
  for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
  return c;
});
function withCrc(section) {
  const out = section.slice();
  let c = 0xffffffff;
  for (let i = 0; i < out.length - 4; i++) c = CRC_TABLE[(c ^ out[i]) & 0xff] ^ (c >>> 8);
  c = (c ^ 0xffffffff) >>> 0;
  new DataView(out.buffer).setUint32(out.length - 4, c, true);
  return out;
}

function expectError(fn, codes, what) {
  try {
    fn();
  } catch (e) {
    assert.ok(e instanceof MorphpackError, `${what}: threw ${e && e.stack}`);
    assert.ok(codes.includes(e.code), `${what}: ${e.message} (code ${e.code}, expected one of ${codes})`);
    return e;
  }
  assert.fail(`${what}: no error`);
}

// A stream with sections [0, upto) added.
function streamUpTo(c, upto) {
  const s = MorphpackDecoder.createStream(c.sections[0], c.triangles);
  for (let i = 1; i < upto; i++) s.addSection(c.sections[i]);
  return s;
}

function finish(s, c, from) {
  for (let i = from; i < c.sections.length; i++) s.addSection(c.sections[i]);
  return s.getQuantized();
}

for (const v of vectors) {
  const c = parseContainer(v.mpk);

  test(`${v.name}: every truncation prefix of every section is refused, the stream still decodes`, () => {
    for (let i = 1; i < c.sections.length; i++) {
      const s = streamUpTo(c, i);
      const sec = c.sections[i];
      for (let n = 0; n < sec.length; n++) {
        const e = expectError(() => s.addSection(sec.subarray(0, n)), [R.MPK_ERROR_TRUNCATED, R.MPK_ERROR_CHECKSUM],
          `section ${i} cut to ${n} of ${sec.length} bytes`);
        assert.equal(e.code, n < 6 ? R.MPK_ERROR_TRUNCATED : R.MPK_ERROR_CHECKSUM);
        assert.equal(s.sectionsDone, i);
      }
      assert.deepEqual(finish(s, c, i), v.quantized, `after the failures at section ${i}`);
      s.dispose();
    }
    // The HEADER too.
    for (let n = 0; n < c.sections[0].length; n++) {
      expectError(() => MorphpackDecoder.createStream(c.sections[0].subarray(0, n), c.triangles),
        [R.MPK_ERROR_TRUNCATED, R.MPK_ERROR_CHECKSUM], `HEADER cut to ${n}`);
    }
  });

  test(`${v.name}: corrupted bytes: CHECKSUM without the CRC fixed; with it, an error or a valid decode`, () => {
    const codes = Object.values(R).filter((x) => x < 0 && x !== R.MPK_ERROR_MEMORY && x !== R.MPK_ERROR_WORKER);
    let refused = 0;
    for (let i = 1; i < c.sections.length; i++) {
      let s = streamUpTo(c, i);
      const sec = c.sections[i];
      // Every byte of short sections, 64 positions spread over longer ones.
      const step = Math.max(1, Math.floor(sec.length / 64));
      for (let at = 0; at < sec.length; at += step) {
        for (const mask of [0x01, 0x80, 0xff]) {
          const bad = sec.slice();
          bad[at] ^= mask;
          expectError(() => s.addSection(bad), [R.MPK_ERROR_CHECKSUM], `section ${i} byte ${at} ^ ${mask}`);
          assert.equal(s.sectionsDone, i);
          if (at >= sec.length - 4) continue;
          try {
            s.addSection(withCrc(bad));
            // A different section that is still valid: the stream moved on, so start again.
            s.dispose();
            s = streamUpTo(c, i);
          } catch (e) {
            if (!(e instanceof MorphpackError)) throw e;
            assert.ok(codes.includes(e.code), e.message);
            assert.equal(s.sectionsDone, i);
            refused++;
          }
        }
      }
      assert.deepEqual(finish(s, c, i), v.quantized, `after the failures at section ${i}`);
      s.dispose();
    }
    assert.ok(refused > 0, 'some corrupted section with a fixed CRC is refused');
  });

  test(`${v.name}: sections out of order, repeated or after the last are MPK_ERROR_ORDER`, () => {
    const n = c.sections.length;
    for (let i = 1; i < n; i++) {
      const s = streamUpTo(c, i);
      for (let j = 1; j < n; j++) {
        if (j === i) continue;
        const sameKind = c.sections[j][0] === c.sections[i][0]; // another LEVEL: its index is wrong
        const e = expectError(() => s.addSection(c.sections[j]), [R.MPK_ERROR_ORDER], `section ${j} where ${i} is due`);
        assert.ok(sameKind ? /level/.test(e.detail) : /expected/.test(e.detail), e.message);
      }
      // A HEADER again.
      expectError(() => s.addSection(c.sections[0]), [R.MPK_ERROR_ORDER], 'a second HEADER');
      s.dispose();
    }
    const done = streamUpTo(c, n);
    expectError(() => done.addSection(c.sections[n - 1]), [R.MPK_ERROR_ORDER], 'a section after the last');
    assert.deepEqual(done.getQuantized(), v.quantized);
    done.dispose();
  });

  test(`${v.name}: trailing bytes`, () => {
    // After a section's last symbol, CRC recomputed: MPK_ERROR_TRAILING (A.4-4, A.16-6) or,
    // where the bytes change the range coder's final state, MPK_ERROR_CORRUPT.
    for (let i = 1; i < c.sections.length; i++) {
      const s = streamUpTo(c, i);
      const sec = c.sections[i];
      const longer = new Uint8Array(sec.length + 3);
      longer.set(sec.subarray(0, sec.length - 4));
      longer.set([0x5a, 0xa5, 0x33], sec.length - 4);
      const e = expectError(() => s.addSection(withCrc(longer)),
        [R.MPK_ERROR_TRAILING, R.MPK_ERROR_CORRUPT, R.MPK_ERROR_TOPOLOGY], `section ${i} + 3 bytes`);
      assert.equal(s.sectionsDone, i, e.message);
      s.dispose();
    }
    // After the container's last section.
    const longer = new Uint8Array(v.mpk.length + 1);
    longer.set(v.mpk);
    expectError(() => MorphpackDecoder.decodeContainer(longer), [R.MPK_ERROR_TRAILING], 'container + 1 byte');
    expectError(() => MorphpackDecoder.decodeContainer(v.mpk.subarray(0, v.mpk.length - 1)), [R.MPK_ERROR_TRUNCATED],
      'container - 1 byte');
  });

  test(`${v.name}: a future major version is MPK_ERROR_VERSION`, () => {
    const h = c.sections[0].slice();
    h[2 + 4] = 2; // payload: magic (4), versionMajor
    const e = expectError(() => MorphpackDecoder.readHeader(withCrc(h)), [R.MPK_ERROR_VERSION], 'version 2');
    assert.equal(e.section, 'HEADER');
    expectError(() => MorphpackDecoder.createStream(withCrc(h), c.triangles), [R.MPK_ERROR_VERSION], 'version 2');
  });
}

// A HEADER with the given fields (spec A.3), flags 1 (CONNECTIVITY: no triangle list needed).
function header({ V, T, F, K, n = 0, step = 0.01, flags = 1, minor = 1 }) {
  const payload = new Uint8Array(28 + 4 * n);
  const dv = new DataView(payload.buffer);
  payload.set([0x4d, 0x50, 0x4b, 0x1a]); // 'MPK\x1a'
  payload[4] = 1;
  payload[5] = minor;
  dv.setUint16(6, flags, true);
  dv.setUint32(8, V, true);
  dv.setUint32(12, T, true);
  dv.setUint32(16, F, true);
  dv.setUint16(20, K, true);
  payload[22] = n;
  dv.setFloat32(24, step, true);
  for (let i = 0; i < n; i++) dv.setUint32(28 + 4 * i, 1, true);
  const section = new Uint8Array(payload.length + 6);
  section[0] = 1;
  section.set(payload, 2);
  return withCrc(section);
}

test('the HEADER builder of this test matches the vectors\' layout', () => {
  const c = parseContainer(vectors.find((v) => v.name.includes('connectivity')).mpk);
  const info = MorphpackDecoder.readHeader(c.sections[0]);
  const h = header({ V: info.vertexCount, T: info.triangleCount, F: info.frameCount, K: info.basisCount,
    n: info.levelCount, step: info.coefficientStep, minor: info.versionMinor });
  assert.deepEqual(MorphpackDecoder.readHeader(h), { ...info });
});

test('a header declaring a huge stream is refused before anything is allocated', () => {
  const before = MorphpackDecoder._internals.memoryBytes();
  // Within the C decoder's limits (V*K = 2^28), far above the memory bound.
  const h = header({ V: 1 << 24, T: 1 << 25, F: 1 << 16, K: 16 });
  assert.equal(MorphpackDecoder.readHeader(h).vertexCount, 1 << 24);
  const e = expectError(() => MorphpackDecoder.createStream(h, null), [R.MPK_ERROR_LIMIT], 'huge header');
  assert.match(e.message, /memory limit/);
  assert.equal(e.section, 'HEADER');
  expectError(() => MorphpackDecoder.decode(h, []), [R.MPK_ERROR_LIMIT], 'huge header, decode');
  assert.equal(MorphpackDecoder._internals.memoryBytes(), before, 'the wasm memory did not grow');
  // The C decoder's own limits come first where they apply (spec A.9).
  expectError(() => MorphpackDecoder.createStream(header({ V: 1 << 24, T: 1 << 25, F: 4, K: 1024 }), null),
    [R.MPK_ERROR_LIMIT], 'V*K above 2^28');
});

test('the streams alive together are bounded: MPK_ERROR_MEMORY, then room again after dispose()', () => {
  const c = parseContainer(vectors[0].mpk);
  const info = MorphpackDecoder.readHeader(c.sections[0]);
  const one = MorphpackDecoder.estimateMemory(info);
  const saved = MorphpackDecoder.memoryLimit;
  try {
    MorphpackDecoder.memoryLimit = 2.5 * one;
    const a = MorphpackDecoder.createStream(c.sections[0], c.triangles);
    const b = MorphpackDecoder.createStream(c.sections[0], c.triangles);
    expectError(() => MorphpackDecoder.createStream(c.sections[0], c.triangles), [R.MPK_ERROR_MEMORY], 'third');
    a.dispose();
    const d = MorphpackDecoder.createStream(c.sections[0], c.triangles);
    assert.deepEqual(finish(d, c, 1), vectors[0].quantized);
    d.dispose();
    b.dispose();
    MorphpackDecoder.memoryLimit = one - 1;
    expectError(() => MorphpackDecoder.createStream(c.sections[0], c.triangles), [R.MPK_ERROR_LIMIT], 'above limit');
  } finally {
    MorphpackDecoder.memoryLimit = saved;
  }
});

test('a trap (an allocation the engine refuses) is MPK_ERROR_MEMORY; the decoder works afterwards', () => {
  const c = parseContainer(vectors[0].mpk);
  const old = MorphpackDecoder.createStream(c.sections[0], c.triangles);
  // Leave the allocator room for the copy of the next section only: grow the memory to the
  // maximum the engine gives and fill it but for that.
  const grown = MorphpackDecoder._internals.exhaustMemory(c.sections[1].length + 16);
  assert.ok(grown, 'the memory could be grown to its maximum');
  const e = expectError(() => finish(old, c, 1), [R.MPK_ERROR_MEMORY], 'decode with no memory left');
  assert.match(e.message, /trapped/);
  // The instance was replaced: the old stream is lost, a new one decodes.
  const lost = expectError(() => old.getQuantized(), [R.MPK_ERROR_ARGUMENT], 'a stream of the old instance');
  assert.match(lost.message, /allocation failure; the stream is lost/);
  old.dispose();
  const s = MorphpackDecoder.createStream(c.sections[0], c.triangles);
  assert.deepEqual(finish(s, c, 1), vectors[0].quantized);
  s.dispose();
});

test('decodeAsync in workers: the right rejection for damaged input, then the next job decodes', async () => {
  await MorphpackDecoder.useWorkers(2);
  try {
    for (const v of vectors.slice(0, 4)) {
      const c = parseContainer(v.mpk);
      const bad = c.sections.slice(1);
      bad[1] = bad[1].subarray(0, bad[1].length - 1);
      await assert.rejects(MorphpackDecoder.decodeAsync(c.sections[0], bad, c.triangles),
        (e) => e instanceof MorphpackError && e.code === R.MPK_ERROR_CHECKSUM &&
          e.section === (c.version === 2 ? 'BASIS' : 'GROUPING'));
      const swapped = [c.sections[2], c.sections[1], ...c.sections.slice(3)];
      await assert.rejects(MorphpackDecoder.decodeAsync(c.sections[0], swapped, c.triangles),
        (e) => e instanceof MorphpackError && e.code === R.MPK_ERROR_ORDER);
      const huge = header({ V: 1 << 24, T: 1 << 25, F: 1 << 16, K: 16 });
      await assert.rejects(MorphpackDecoder.decodeAsync(huge, []), (e) => e.code === R.MPK_ERROR_LIMIT);
      // Several at once over both workers, all right.
      const results = await Promise.all(
        [0, 1, 2, 3].map(() => MorphpackDecoder.decodeAsync(c.sections[0], c.sections.slice(1), c.triangles)),
      );
      for (const r of results) assert.equal(fnv1a64(r.quantized), v.json.quantizedHashFnv1a64.at(-1));
    }
  } finally {
    await MorphpackDecoder.useWorkers(0);
  }
});

test('a worker that stops rejects its jobs with MPK_ERROR_WORKER; the pool never hangs and recovers', async () => {
  const c = parseContainer(vectors[0].mpk);
  const saved = MorphpackDecoder.workerUrl;
  try {
    MorphpackDecoder.workerUrl = new URL('./helpers/stopping_worker.js', import.meta.url);
    await MorphpackDecoder.useWorkers(1);
    await assert.rejects(MorphpackDecoder.decodeAsync(c.sections[0], c.sections.slice(1), c.triangles),
      (e) => e instanceof MorphpackError && e.code === R.MPK_ERROR_WORKER && /code 7/.test(e.message));
    // Replacements stop too; after three in a row the pool gives up and says so, not hanging.
    for (let i = 0; i < 4; i++) {
      await assert.rejects(MorphpackDecoder.decodeAsync(c.sections[0], c.sections.slice(1), c.triangles),
        (e) => e instanceof MorphpackError && e.code === R.MPK_ERROR_WORKER);
    }
    // A script that does not load at all.
    MorphpackDecoder.workerUrl = new URL('./helpers/no-such-worker.js', import.meta.url);
    await MorphpackDecoder.useWorkers(0);
    await MorphpackDecoder.useWorkers(1);
    await assert.rejects(MorphpackDecoder.decodeAsync(c.sections[0], c.sections.slice(1), c.triangles),
      (e) => e instanceof MorphpackError && e.code === R.MPK_ERROR_WORKER);
    // The real worker again.
    MorphpackDecoder.workerUrl = saved;
    await MorphpackDecoder.useWorkers(0);
    await MorphpackDecoder.useWorkers(1);
    const r = await MorphpackDecoder.decodeAsync(c.sections[0], c.sections.slice(1), c.triangles);
    assert.deepEqual(r.quantized, vectors[0].quantized);
  } finally {
    MorphpackDecoder.workerUrl = saved;
    await MorphpackDecoder.useWorkers(0);
  }
});

test('the memory bound of a header is above what each vector really takes', async () => {
  const { readFileSync } = await import('node:fs');
  const wasm = readFileSync(new URL('../morphpack_decoder.wasm', import.meta.url));
  try {
    for (const v of vectors) {
      await MorphpackDecoder.instantiate(wasm); // a fresh heap: its growth is the stream's peak
      const before = MorphpackDecoder._internals.memoryBytes();
      const s = MorphpackDecoder.decodeContainer(v.mpk);
      s.getBasis();
      s.getCoefficients();
      s.getPositions(0);
      s.getTriangles();
      const used = MorphpackDecoder._internals.memoryBytes() - before;
      assert.ok(used < MorphpackDecoder.estimateMemory(s.info), `${v.name}: ${used} bytes`);
      s.dispose();
    }
  } finally {
    await MorphpackDecoder.instantiate(wasm);
  }
});

test('decodeAsync in a worker copies its input: the caller\'s Node Buffers stay usable', async () => {
  const { Buffer } = await import('node:buffer');
  const c = parseContainer(vectors[0].mpk);
  // Buffers sharing one ArrayBuffer, as readFileSync and its subarrays give (Buffer.alloc: not
  // from Node's pool, whose ArrayBuffers postMessage copies instead of moving).
  const whole = Buffer.alloc(vectors[0].mpk.length);
  whole.set(vectors[0].mpk);
  const offset = (u8) => u8.byteOffset - vectors[0].mpk.byteOffset;
  const header = whole.subarray(offset(c.sections[0]), offset(c.sections[0]) + c.sections[0].length);
  const sections = c.sections.slice(1).map((s) => whole.subarray(offset(s), offset(s) + s.length));
  await MorphpackDecoder.useWorkers(1);
  try {
    const r = await MorphpackDecoder.decodeAsync(header, sections, c.triangles);
    assert.deepEqual(r.quantized, vectors[0].quantized);
    assert.ok(whole.buffer.byteLength > 0, 'the caller\'s buffer is not detached');
    assert.deepEqual(new Uint8Array(whole), vectors[0].mpk);
  } finally {
    await MorphpackDecoder.useWorkers(0);
  }
});
