// Decode time of the WebAssembly decoder in Node: every EXT_morph_pca_compression stream of a
// .glb, from its buffer views through MorphpackDecoder.createStream / addSection to getBasis
// and getCoefficients (the calls of bench/peer_tool mpk-glb, which times the native decoder),
// median of N repetitions. The glTF parse is not timed.
//
//   node js/bench/decode_time.mjs FILE.glb [--reps N] [--wasm MODULE.wasm]
// (--wasm: another build of the module, through MorphpackDecoder.instantiate)
// prints JSON: { decode_s, decode_reps, meshes_timed, bytes_in_sections }
import { readFileSync } from 'node:fs';
import { performance } from 'node:perf_hooks';
import { MorphpackDecoder } from '../morphpack_decoder.js';
import { parseGltf, morphStreams } from '../test/helpers/gltf.js';

const args = process.argv.slice(2);
const file = args.find((a, i) => !a.startsWith('--') && !['--reps', '--wasm'].includes(args[i - 1]));
const repsAt = args.indexOf('--reps');
const reps = repsAt >= 0 ? Math.max(1, Number(args[repsAt + 1])) : 5;
if (!file) {
  console.error('usage: node js/bench/decode_time.mjs FILE.glb [--reps N]');
  process.exit(2);
}
const wasmAt = args.indexOf('--wasm');
if (wasmAt >= 0) await MorphpackDecoder.instantiate(readFileSync(args[wasmAt + 1]));
await MorphpackDecoder.ready;
const streams = morphStreams(parseGltf(readFileSync(file)));
const times = [], cpu = [];
let bytes = 0;
for (const st of streams) bytes += st.header.length + st.sections.reduce((n, s) => n + s.length, 0);
for (let r = 0; r < reps; r++) {
  let t = 0;
  const c0 = process.cpuUsage();
  for (const st of streams) {
    const t0 = performance.now();
    const s = MorphpackDecoder.createStream(st.header, st.triangles);
    for (const sec of st.sections) s.addSection(sec);
    s.getBasis();
    s.getCoefficients();
    s.dispose();
    t += performance.now() - t0;
  }
  times.push(t / 1000);
  const c = process.cpuUsage(c0);
  cpu.push((c.user + c.system) / 1e6);
}
const median = (xs) => {
  const a = [...xs].sort((x, y) => x - y), n = a.length;
  return n % 2 ? a[(n - 1) / 2] : (a[n / 2 - 1] + a[n / 2]) / 2;
};
// cpu_s: the process's CPU time per repetition (all its threads; less disturbed than the wall
// clock on a loaded machine).
console.log(JSON.stringify({
  decode_s: median(times), cpu_s: median(cpu), decode_reps: reps, meshes_timed: streams.length, bytes_in_sections: bytes,
}));
