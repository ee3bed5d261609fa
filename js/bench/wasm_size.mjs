// Sizes of the decoder's WebAssembly module beside other glTF decoders' modules: raw bytes and
// gzip -9 (zlib level 9) bytes.
//
//   node js/bench/wasm_size.mjs [draco_decoder_gltf.wasm ...]
// morphpack: js/morphpack_decoder.wasm (scripts/build-wasm.sh). meshoptimizer: the two modules
// embedded in node_modules/meshoptimizer/meshopt_decoder.mjs (baseline and SIMD), unpacked
// with that file's own unpack function. Other .wasm files (Draco's decoder from the npm
// package draco3dgltf, for example) are measured as given.
import { readFileSync } from 'node:fs';
import { gzipSync } from 'node:zlib';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const rows = [];
const row = (name, bytes) => rows.push({ name, raw: bytes.length, gzip: gzipSync(bytes, { level: 9 }).length });

row('morphpack js/morphpack_decoder.wasm', readFileSync(join(here, '..', 'morphpack_decoder.wasm')));

try {
  const pkg = join(here, '..', 'node_modules', 'meshoptimizer', 'package.json');
  const version = JSON.parse(readFileSync(pkg, 'utf8')).version;
  const src = readFileSync(join(dirname(pkg), 'meshopt_decoder.mjs'), 'utf8');
  const grab = (name) => {
    const m = new RegExp(`var ${name} =\\s*'([^']*)'`).exec(src);
    if (!m) throw new Error(`meshopt_decoder.mjs: no ${name}`);
    return m[1];
  };
  const packm = /var wasmpack = new Uint8Array\(\[([^\]]*)\]\)/.exec(src);
  if (!packm) throw new Error('meshopt_decoder.mjs: no wasmpack table');
  const wasmpack = packm[1].split(',').map(Number);
  // The same decoding as meshopt_decoder.mjs's unpack().
  const unpack = (data) => {
    const r = new Uint8Array(data.length);
    for (let i = 0; i < data.length; ++i) {
      const ch = data.charCodeAt(i);
      r[i] = ch > 96 ? ch - 97 : ch > 64 ? ch - 39 : ch + 4;
    }
    let w = 0;
    for (let i = 0; i < data.length; ++i) r[w++] = r[i] < 60 ? wasmpack[r[i]] : (r[i] - 60) * 64 + r[++i];
    return r.slice(0, w);
  };
  for (const [name, label] of [['wasm_base', 'baseline'], ['wasm_simd', 'SIMD']]) {
    const bytes = unpack(grab(name));
    WebAssembly.validate(bytes) || console.error(`warning: meshopt ${label} does not validate`);
    row(`meshoptimizer ${version} meshopt_decoder.mjs (${label})`, bytes);
  }
} catch (e) {
  console.error(`meshoptimizer not measured: ${e.message}`);
}

for (const f of process.argv.slice(2)) row(f, readFileSync(f));

for (const r of rows) console.log(`${String(r.raw).padStart(9)} ${String(r.gzip).padStart(9)}  ${r.name}`);
