// The memory a stream really takes in the decoder's wasm heap against the bound
// MorphpackDecoder.estimateMemory gives from its header (the bound that refuses a stream before
// anything is allocated; morphpack_decoder.js). For each stream of each file: a fresh instance,
// every section added, every query made once, then the growth of the wasm memory (the heap
// never shrinks, so that is its peak, to the 64 KiB page).
//
//   node js/bench/memory_bound.mjs FILE.glb ...
// prints one line per stream: V T F K n, measured bytes, bound, bound / measured.
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { MorphpackDecoder } from '../morphpack_decoder.js';
import { parseGltf, morphStreams } from '../test/helpers/gltf.js';

const wasm = readFileSync(join(dirname(fileURLToPath(import.meta.url)), '..', 'morphpack_decoder.wasm'));
let worst = Infinity;
for (const file of process.argv.slice(2)) {
  for (const st of morphStreams(parseGltf(readFileSync(file)))) {
    await MorphpackDecoder.instantiate(wasm);
    const before = MorphpackDecoder._internals.memoryBytes();
    const s = MorphpackDecoder.createStream(st.header, st.triangles);
    for (const sec of st.sections) s.addSection(sec);
    s.getBasis();
    s.getCoefficients();
    s.getQuantized();
    s.getPositions(0);
    s.getTriangles();
    s.getIndices();
    s.dispose();
    const used = MorphpackDecoder._internals.memoryBytes() - before;
    const i = s.info;
    const bound = MorphpackDecoder.estimateMemory(i);
    worst = Math.min(worst, bound / Math.max(used, 1));
    console.log(
      `V=${i.vertexCount} T=${i.triangleCount} F=${i.frameCount} K=${i.basisCount} n=${i.levelCount}  ` +
        `measured ${used}  bound ${bound}  ratio ${(bound / Math.max(used, 1)).toFixed(2)}  ${file}`,
    );
  }
}
console.log(`smallest bound / measured: ${worst.toFixed(2)}`);
