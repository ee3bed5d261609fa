// Which decoder paths the committed vectors and the valid corpus files take (a measurement
// script): decodes each and prints, per path of the reference decoder, how many times it was
// taken by the vectors and by the corpus. A path missing from a column is not covered there.
//
//   node js/reference/coverage.mjs

import { readFileSync, readdirSync } from 'node:fs';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { decodeContainer, coverage } from './morphpack_reference.js';
import { parseGltf, decodeGltfStreams } from './gltf.js';

const root = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const PATHS = [
  'header: carrier triangles, range coded', 'header: CONNECTIVITY, range coded', 'header: carrier triangles, static tables',
  'header: CONNECTIVITY, static tables', 'header: K = 0', 'header: subnormal step',
  'basis: order 0', 'basis: order 1', 'basis: order 2', 'integer escape',
  'static: context without table', 'static: token 8..14', 'static: token 15',
  'connectivity: seed', 'connectivity: degenerate seed', 'connectivity: NEW', 'connectivity: RIGHT', 'connectivity: LEFT',
  'connectivity: CLOSE', 'connectivity: DEEP', 'connectivity: EXPLICIT', 'connectivity: NEW (repeat query)',
  'connectivity: RIGHT (repeat query)', 'connectivity: LEFT (repeat query)', 'connectivity: CLOSE (repeat query)',
  'connectivity: DEEP (repeat query)', 'connectivity: EXPLICIT (repeat query)',
  'grouping: removal of degree 3', 'grouping: removal of degree > 3', 'grouping: no ear candidate', 'grouping: n = 3 face rule',
  'coarse: FIRST (first)', 'coarse: FIRST after a root', 'coarse: isolated vertex', 'coarse: DELTA', 'coarse: AVERAGE',
  'coarse: PARALLELOGRAM', 'coarse: hub chosen',
  'level: alpha 0', 'level: alpha 1', 'level: alpha 2', 'level: alpha 3', 'level: alpha 4',
];

function measure(run) {
  coverage.clear();
  run();
  return new Map(coverage);
}

const vdir = join(root, 'conformance', 'vectors');
const vectors = measure(() => {
  for (const f of readdirSync(vdir).filter((x) => x.endsWith('.json'))) {
    const j = JSON.parse(readFileSync(join(vdir, f), 'utf8'));
    if (j.stream && j.quantizedHashFnv1a64) decodeContainer(new Uint8Array(readFileSync(join(vdir, j.stream))));
  }
});
const cases = JSON.parse(readFileSync(join(root, 'conformance', 'corpus.json'), 'utf8')).cases.filter((c) => c.valid);
const corpus = measure(() => {
  for (const c of cases) {
    const path = join(root, 'conformance', c.file);
    decodeGltfStreams(parseGltf(new Uint8Array(readFileSync(path)), (uri) => new Uint8Array(readFileSync(join(dirname(path), uri)))));
  }
});
const all = [...new Set([...PATHS, ...vectors.keys(), ...corpus.keys()])];
console.log('path | vectors | corpus (valid files)');
for (const p of all) console.log(`${p} | ${vectors.get(p) || 0} | ${corpus.get(p) || 0}`);
