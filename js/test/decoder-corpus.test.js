// The WebAssembly decoder on the conformance corpus (conformance/corpus.json), against the
// native decoder of the same sources:
// - every valid file: each stream is extracted from the glTF (buffer views of the extension's
//   sections, the triangle list of spec/README.md section 4) and decoded; after COARSE and after
//   every LEVEL the quantized coefficients equal, bit for bit, the target values that
//   `morphpack unpack --level L` writes (spec section 2: target 3k+a holds q on axis a); the
//   base positions match within section 10's tolerance; CONNECTIVITY streams give the indices
//   unpack writes;
// - every STREAM_INVALID file: the decoder throws a MorphpackError with the code and the section
//   that the native validator (morphpack-validate) reports.
// Needs build/gltf-tools/morphpack and build/conformance/morphpack-validate (the release build
// of scripts/test.sh; MORPHPACK_BUILD=dir to use another): the tests skip, saying so, without them.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, existsSync, mkdtempSync, rmSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { tmpdir } from 'node:os';
import { join, dirname } from 'node:path';
import { MorphpackDecoder, MorphpackError, MorphpackResult } from '../morphpack_decoder.js';
import { parseGltf, morphStreams, readAccessor } from './helpers/gltf.js';
import { ROOT, CONFORMANCE } from './helpers/vectors.js';

await MorphpackDecoder.ready;

const BUILD = process.env.MORPHPACK_BUILD || join(ROOT, 'build');
const MORPHPACK = join(BUILD, 'gltf-tools', 'morphpack');
const VALIDATE = join(BUILD, 'conformance', 'morphpack-validate');
const native = existsSync(MORPHPACK) && existsSync(VALIDATE);
const skip = native ? false : `no native build at ${BUILD} (run scripts/test.sh, or set MORPHPACK_BUILD)`;

const corpus = JSON.parse(readFileSync(join(CONFORMANCE, 'corpus.json'), 'utf8')).cases;
const load = (file) => {
  const path = join(CONFORMANCE, file);
  return parseGltf(readFileSync(path), { loadUri: (uri) => new Uint8Array(readFileSync(join(dirname(path), uri))) });
};

test('the corpus has valid files and STREAM_INVALID files', () => {
  assert.ok(corpus.filter((c) => c.valid).length >= 10);
  assert.ok(corpus.filter((c) => c.code === 'STREAM_INVALID').length >= 10);
});

function unpack(file, level, dir) {
  const out = join(dir, `unpacked-${level}.glb`);
  execFileSync(MORPHPACK, ['unpack', join(CONFORMANCE, file), '-o', out, '--level', String(level)], { stdio: 'pipe' });
  return parseGltf(readFileSync(out));
}

// Compares the wasm decoder's q with unpack's decoded form of the same stream. Target 3k + a
// holds q_vk * 2^e_a on axis a and 0 elsewhere (spec section 2; e_a = 0 in the earlier form);
// unpack writes no extension, so e_a is taken from the first non-zero pair and then every value
// of every target of that axis must be exactly q * 2^e_a. Returns which codec vertices a glTF
// vertex maps to (`seen`), so the caller can check that every one was compared.
function compareQuantized(unpacked, stream, K, V, got, label) {
  const mesh = unpacked.json.meshes[stream.mesh];
  const seen = new Uint8Array(V);
  const scale = [0, 0, 0];
  mesh.primitives.forEach((prim, i) => {
    assert.equal(prim.targets.length, 3 * K + 3, `primitive ${i}: 3K + 3 targets`);
    const map = stream.vertexMaps[i];
    for (let k = 0; k < K; k++) {
      for (let a = 0; a < 3; a++) {
        const t = readAccessor(unpacked, prim.targets[3 * k + a].POSITION);
        for (let j = 0; j < map.length; j++) {
          const v = map[j], value = t[3 * j + a], q = got[v * K + k];
          for (let b = 0; b < 3; b++) if (b !== a) assert.equal(t[3 * j + b], 0);
          if (!scale[a] && q !== 0) {
            scale[a] = value / q;
            const e = Math.log2(Math.abs(scale[a]));
            assert.ok(scale[a] > 0 && Number.isInteger(e), `${label}: axis ${a}: target/q = ${scale[a]} is not a power of two`);
          }
          const want = q * (scale[a] || 1);
          if (value !== want && !(q === 0 && value === 0)) {
            assert.fail(`${label}: target ${3 * k + a} vertex ${j} (codec ${v}): ${value}, the wasm decoder's q ${q} gives ${want}`);
          }
        }
      }
    }
    for (const v of map) seen[v] = 1;
  });
  return seen;
}

for (const c of corpus.filter((x) => x.valid)) {
  test(`corpus ${c.file}: bit-exact with the native decoder after every section prefix`, { skip }, () => {
    const gltf = load(c.file);
    const streams = morphStreams(gltf);
    assert.ok(streams.length >= 1, 'a mesh with the extension');
    const dir = mkdtempSync(join(tmpdir(), 'morphpack-corpus-'));
    try {
      const levelCount = Math.max(...streams.map((s) => s.ext.levelCount));
      const unpacked = [];
      for (let L = 0; L <= levelCount; L++) unpacked.push(unpack(c.file, L, dir));
      for (const st of streams) {
        const s = MorphpackDecoder.createStream(st.header, st.triangles);
        try {
          const { vertexCount: V, basisCount: K, levelCount: n } = s.info;
          assert.equal(V, st.ext.vertexCount);
          assert.equal(K, st.ext.basisCount);
          const first = st.sections.length - n; // sections up to COARSE
          for (let i = 0; i < st.sections.length; i++) {
            s.addSection(st.sections[i]);
            if (i + 1 < first) continue;
            const L = i + 1 - first;
            assert.equal(s.levelsRefined, L);
            const got = s.getQuantized();
            const seen = compareQuantized(unpacked[Math.min(L, levelCount)], st, K, V, got, `mesh ${st.mesh} level ${L}`);
            let covered = 0;
            for (let v = 0; v < V; v++) covered += seen[v];
            assert.equal(covered, V, 'every codec vertex is compared');
          }
          // The rest pose (base POSITION plus the rest weights times the targets: frame 0 + c
          // moved back by the mean targets, spec section 2) is the decoded frame 0 within
          // 2^-16 (1 + M) (spec section 10).
          const frame0 = s.getPositions(0);
          const mesh = unpacked[levelCount].json.meshes[st.mesh];
          const rest = mesh.weights || [];
          mesh.primitives.forEach((prim, i) => {
            const p = Float64Array.from(readAccessor(unpacked[levelCount], prim.attributes.POSITION));
            prim.targets.forEach((target, t) => {
              if (!rest[t]) return;
              const d = readAccessor(unpacked[levelCount], target.POSITION);
              for (let x = 0; x < p.length; x++) p[x] += rest[t] * d[x];
            });
            const map = st.vertexMaps[i];
            let M = 0;
            for (const x of p) M = Math.max(M, Math.abs(x));
            const tol = 2 ** -16 * (1 + M);
            for (let j = 0; j < map.length; j++) {
              for (let a = 0; a < 3; a++) {
                const d = Math.abs(frame0[3 * map[j] + a] - p[3 * j + a]);
                if (d > tol) assert.fail(`primitive ${i} vertex ${j} axis ${a}: ${d} > ${tol}`);
              }
            }
          });
          if (st.triangles === null) {
            const prim = mesh.primitives[0];
            assert.deepEqual(s.getIndices(), Uint32Array.from(readAccessor(unpacked[levelCount], prim.indices)));
          } else {
            assert.deepEqual(s.getIndices(), st.triangles);
          }
        } finally {
          s.dispose();
        }
      }
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  });
}

// The section and code of the native validator's STREAM_INVALID message:
// "COARSE section (bufferViews[6]): MPK_ERROR_TRAILING: ...".
function nativeStreamError(file) {
  let out;
  try {
    out = execFileSync(VALIDATE, ['--no-khronos', '--json', join(CONFORMANCE, file)], { stdio: 'pipe' });
  } catch (e) {
    out = e.stdout; // exit code 1: the file is invalid
  }
  const report = JSON.parse(out.toString());
  const m = report.issues.messages.find((x) => x.code === 'STREAM_INVALID');
  assert.ok(m, `${file}: the native validator reports STREAM_INVALID`);
  const parts = /^(.*?) section \(bufferViews\[\d+\]\): (MPK_ERROR_[A-Z]+):/.exec(m.message);
  assert.ok(parts, `unexpected validator message: ${m.message}`);
  return { section: parts[1], codeName: parts[2] };
}

for (const c of corpus.filter((x) => x.code === 'STREAM_INVALID')) {
  test(`corpus ${c.file} (STREAM_INVALID): the same code and section as the native decoder`, { skip }, async () => {
    const want = nativeStreamError(c.file);
    const [st] = morphStreams(load(c.file));
    let error = null;
    try {
      MorphpackDecoder.decode(st.header, st.sections, st.triangles);
    } catch (e) {
      error = e;
    }
    assert.ok(error instanceof MorphpackError, `${c.file}: decode threw ${error}`);
    assert.equal(error.codeName, want.codeName, error.message);
    assert.equal(error.section, want.section, error.message);
    assert.equal(error.code, MorphpackResult[want.codeName]);
    // The same through decodeAsync on this thread: a rejected promise, not a throw.
    await assert.rejects(MorphpackDecoder.decodeAsync(st.header, st.sections, st.triangles), (e) => {
      return e instanceof MorphpackError && e.codeName === want.codeName;
    });
  });
}

test('every STREAM_INVALID file through decodeAsync in two workers: rejected with the native code', { skip }, async () => {
  const cases = corpus.filter((x) => x.code === 'STREAM_INVALID');
  const valid = morphStreams(load(corpus.find((x) => x.valid).file))[0];
  await MorphpackDecoder.useWorkers(2);
  try {
    const jobs = cases.map(async (c) => {
      const want = nativeStreamError(c.file);
      const [st] = morphStreams(load(c.file));
      await assert.rejects(MorphpackDecoder.decodeAsync(st.header, st.sections, st.triangles), (e) => {
        assert.ok(e instanceof MorphpackError, `${c.file}: ${e}`);
        assert.equal(e.codeName, want.codeName, `${c.file}: ${e.message}`);
        assert.equal(e.section, want.section, `${c.file}: ${e.message}`);
        return true;
      });
    });
    await Promise.all(jobs);
    // The workers are alive and decode a valid stream afterwards.
    const r = await MorphpackDecoder.decodeAsync(valid.header, valid.sections, valid.triangles);
    assert.deepEqual(r.quantized, MorphpackDecoder.decode(valid.header, valid.sections, valid.triangles).quantized);
  } finally {
    await MorphpackDecoder.useWorkers(0);
  }
});
