// Decode time of the reference decoder on every vector of conformance/vectors (a measurement
// script, not a test). Prints per vector: stream bytes, V, K, n, and the minimum and median of
// the whole-container decode over the repetitions (default 10), in wall time and in CPU time of
// this process (process.cpuUsage, less sensitive to a loaded machine).
//
//   node js/reference/bench.mjs [REPETITIONS]

import { readFileSync, readdirSync } from 'node:fs';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { decodeContainer } from './morphpack_reference.js';

const dir = join(dirname(fileURLToPath(import.meta.url)), '..', '..', 'conformance', 'vectors');
const reps = Number(process.argv[2] || 10);
for (const f of readdirSync(dir).filter((x) => x.endsWith('.json')).sort()) {
  const j = JSON.parse(readFileSync(join(dir, f), 'utf8'));
  if (!j.stream || !j.quantizedHashFnv1a64) continue;
  const u8 = new Uint8Array(readFileSync(join(dir, j.stream)));
  const times = [], cpu = [];
  let d;
  for (let r = 0; r < reps; r++) {
    const t0 = performance.now(), c0 = process.cpuUsage();
    d = decodeContainer(u8);
    const c1 = process.cpuUsage(c0);
    times.push(performance.now() - t0);
    cpu.push((c1.user + c1.system) / 1000);
  }
  times.sort((a, b) => a - b);
  cpu.sort((a, b) => a - b);
  const h = d.header;
  console.log(`${j.stream}: ${u8.length} bytes, V ${h.vertexCount} T ${h.triangleCount} F ${h.frameCount} K ${h.basisCount} n ${h.levelCount}: wall min ${times[0].toFixed(1)} / median ${times[reps >> 1].toFixed(1)} ms, CPU min ${cpu[0].toFixed(1)} / median ${cpu[reps >> 1].toFixed(1)} ms`);
}
