// Differential check of the reference decoder against the native one (a measurement script,
// not a test): alters bytes of the section views of .glb files behind a recomputed CRC, and
// asks both decoders whether the stream is valid. The native side is `morphpack info`, which
// decodes every stream and reports the first violated rule (spec/README.md section 6).
//
//   node js/reference/differential.mjs [--morphpack build/gltf-tools/morphpack] [--per-section N] FILE.glb...
//
// Prints one line per disagreement and a summary: variants, both reject, both accept,
// disagreements on validity, disagreements on the result code.

import { readFileSync, writeFileSync, mkdtempSync, rmSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { join } from 'node:path';
import { tmpdir } from 'node:os';
import { crc32, createDecoder, MorphpackError } from './morphpack_reference.js';

const args = process.argv.slice(2);
let morphpack = 'build/gltf-tools/morphpack', perSection = 64;
const files = [];
for (let i = 0; i < args.length; i++) {
  if (args[i] === '--morphpack') morphpack = args[++i];
  else if (args[i] === '--per-section') perSection = Number(args[++i]);
  else files.push(args[i]);
}

// The native messages carry a description of the result code; these are the phrases seen.
const NATIVE_CODES = [
  ['stream truncated', 'MPK_ERROR_TRUNCATED'], ['trailing bytes', 'MPK_ERROR_TRAILING'],
  ['checksum', 'MPK_ERROR_CHECKSUM'], ['corrupt', 'MPK_ERROR_CORRUPT'], ['magic', 'MPK_ERROR_MAGIC'],
  ['version', 'MPK_ERROR_VERSION'], ['topology', 'MPK_ERROR_TOPOLOGY'], ['limit', 'MPK_ERROR_LIMIT'],
  ['order', 'MPK_ERROR_ORDER'], ['argument', 'MPK_ERROR_ARGUMENT'], ['inconsistent', 'MPK_ERROR_TOPOLOGY'], ['not a morphpack stream', 'MPK_ERROR_MAGIC'],
];
// Rules the native tool checks from the JSON before it decodes the stream: such a variant says
// nothing about the stream decoders.
const BEFORE_DECODING = ['HEADER_MISMATCH', 'TRIANGLE_COUNT_MISMATCH', 'STEP_MISMATCH', 'CONNECTIVITY_MISMATCH', 'CONNECTIVITY_LAYOUT_INVALID'];

function glbParts(u8) {
  const dv = new DataView(u8.buffer, u8.byteOffset, u8.byteLength);
  let o = 12, json = null, binOffset = -1;
  while (o + 8 <= u8.length) {
    const len = dv.getUint32(o, true), type = dv.getUint32(o + 4, true);
    if (type === 0x4e4f534a) json = JSON.parse(new TextDecoder().decode(u8.subarray(o + 8, o + 8 + len)));
    else if (type === 0x004e4942) binOffset = o + 8;
    o += 8 + len;
  }
  return { json, binOffset };
}

function referenceVerdict(u8) {
  const { json, binOffset } = glbParts(u8);
  const view = (i) => {
    const bv = json.bufferViews[i], o = binOffset + (bv.byteOffset || 0);
    return u8.subarray(o, o + bv.byteLength);
  };
  const acc = (i) => {
    const a = json.accessors[i], bv = json.bufferViews[a.bufferView];
    const o = binOffset + (bv.byteOffset || 0) + (a.byteOffset || 0);
    const dv = new DataView(u8.buffer, u8.byteOffset + o);
    const size = { 5121: 1, 5123: 2, 5125: 4 }[a.componentType];
    return Array.from({ length: a.count }, (_, e) => (size === 1 ? dv.getUint8(e) : size === 2 ? dv.getUint16(2 * e, true) : dv.getUint32(4 * e, true)));
  };
  try {
    for (const mesh of json.meshes) {
      const ext = mesh.extensions && mesh.extensions.EXT_morph_pca_compression;
      if (!ext) continue;
      const s = ext.sections;
      let tris = null;
      if (s.connectivity === undefined) {
        tris = [];
        let offset = 0;
        mesh.primitives.forEach((p, i) => {
          const N = json.accessors[p.attributes.POSITION].count;
          const e = ext.primitives[i] || {};
          const map = e.vertexMap !== undefined ? acc(e.vertexMap) : Array.from({ length: N }, (_, j) => offset + j);
          offset += N;
          const idx = p.indices !== undefined ? acc(p.indices) : Array.from({ length: N }, (_, j) => j);
          for (let t = 0; t + 2 < idx.length; t += 3) {
            const a = map[idx[t]], b = map[idx[t + 1]], c = map[idx[t + 2]];
            if (a !== b && b !== c && c !== a) tris.push(a, b, c);
          }
        });
      }
      const d = createDecoder(view(s.header), tris);
      for (const v of [...(s.connectivity !== undefined ? [s.connectivity] : []), s.basis, s.grouping, s.coarse, ...s.levels]) d.addSection(view(v));
    }
    return { valid: true };
  } catch (e) {
    if (!(e instanceof MorphpackError)) return { valid: false, code: 'CRASH', message: e.stack };
    return { valid: false, code: e.code, rule: e.rule, message: e.message };
  }
}

function nativeVerdict(path) {
  let out;
  try {
    out = execFileSync(morphpack, ['info', path], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
    return { valid: true };
  } catch (e) {
    out = String(e.stderr || '') + String(e.stdout || '');
  }
  const m = /STREAM_INVALID: .*?: (.*)$/m.exec(out);
  if (!m) {
    const last = out.trim().split('\n').pop();
    if (BEFORE_DECODING.some((c) => last.includes(`${c}:`))) return { valid: null, other: last };
    return { valid: true, other: last }; // a later rule (R22, R23): the stream decoded
  }
  const text = m[1].toLowerCase();
  const code = (NATIVE_CODES.find(([p]) => text.includes(p)) || [null, '?'])[1];
  return { valid: false, code, message: m[1] };
}

const dir = mkdtempSync(join(tmpdir(), 'mpk-diff-'));
const totals = { variants: 0, notDecoded: 0, bothReject: 0, bothAccept: 0, validity: 0, code: 0, crash: 0 };
for (const file of files) {
  const base = new Uint8Array(readFileSync(file));
  const { json, binOffset } = glbParts(base);
  for (const [mi, mesh] of json.meshes.entries()) {
    const ext = mesh.extensions && mesh.extensions.EXT_morph_pca_compression;
    if (!ext) continue;
    const s = ext.sections;
    const named = [['header', s.header], ['connectivity', s.connectivity], ['basis', s.basis], ['grouping', s.grouping], ['coarse', s.coarse], ...s.levels.map((v, i) => [`levels[${i}]`, v])].filter(([, v]) => v !== undefined);
    for (const [name, v] of named) {
      const bv = json.bufferViews[v], start = binOffset + (bv.byteOffset || 0), S = bv.byteLength;
      const step = Math.max(1, Math.floor((S - 4) / perSection));
      for (let o = 0; o < S - 4; o += step) {
        for (const mask of [0x01, 0x80, 0xff]) {
          const u8 = base.slice();
          u8[start + o] ^= mask;
          const c = crc32(u8.subarray(start, start + S - 4));
          new DataView(u8.buffer).setUint32(start + S - 4, c, true);
          const path = join(dir, 'v.glb');
          writeFileSync(path, u8);
          const t0 = performance.now();
          const ref = referenceVerdict(u8);
          const ms = performance.now() - t0, heap = process.memoryUsage().heapUsed / 1e6;
          if (ms > 3000 || heap > 500) console.log(`COST ${file} meshes[${mi}].${name} byte ${o} ^ 0x${mask.toString(16)}: ${ms.toFixed(0)} ms, heap ${heap.toFixed(0)} MB`);
          const nat = nativeVerdict(path);
          totals.variants++;
          const where = `${file} meshes[${mi}].${name} byte ${o} ^ 0x${mask.toString(16)}`;
          if (nat.valid === null) { totals.notDecoded++; continue; }
          if (ref.code === 'CRASH') { totals.crash++; console.log(`CRASH ${where}: ${ref.message}`); continue; }
          if (ref.valid !== nat.valid) {
            totals.validity++;
            console.log(`VALIDITY ${where}: reference ${ref.valid ? 'accepts' : `rejects ${ref.rule} ${ref.code}`}, native ${nat.valid ? `accepts${nat.other ? ` (${nat.other})` : ''}` : `rejects ${nat.code}: ${nat.message}`}`);
          } else if (!ref.valid) {
            totals.bothReject++;
            if (ref.code !== nat.code) {
              totals.code++;
              console.log(`CODE ${where}: reference ${ref.rule} ${ref.code}, native ${nat.code}: ${nat.message}`);
            }
          } else totals.bothAccept++;
        }
      }
    }
  }
}
rmSync(dir, { recursive: true, force: true });
console.log(JSON.stringify(totals));
