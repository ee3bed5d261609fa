// Decodes files written by the native encoder with the reference decoder and compares the
// decoded form with what the native tool wrote (a measurement script, not a test: it needs the
// native build and writes to a temporary folder).
//
//   node js/reference/check_native.mjs [--morphpack build/gltf-tools/morphpack] [--shared ../shared/data]
//
// Inputs: generated OBJ sequences for decoder paths the committed vectors lack (a hub vertex of
// more than 64 triangles, an isolated vertex, a degenerate and a duplicated face), and, when the
// shared data folder exists, some of its sequences and glTF samples. Each input is packed three
// ways: fallback form (the fallback accessors hold the native decoder's data: compared exactly
// for targets, R23 tolerance for the rest), `--required` (compared with `morphpack unpack`), and
// `--fast-decode` with levels. Prints one line per file: sizes, decode time, mismatches.

import { readFileSync, writeFileSync, mkdirSync, mkdtempSync, rmSync, existsSync, readdirSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { join, dirname } from 'node:path';
import { tmpdir } from 'node:os';
import { parseGltf, decodeGltfStreams, decodedFormMismatches } from './gltf.js';
import { coverage } from './morphpack_reference.js';

const args = process.argv.slice(2);
let morphpack = 'build/gltf-tools/morphpack', shared = '../shared/data';
for (let i = 0; i < args.length; i++) {
  if (args[i] === '--morphpack') morphpack = args[++i];
  else if (args[i] === '--shared') shared = args[++i];
}
const dir = mkdtempSync(join(tmpdir(), 'mpk-native-'));

// A wavy disk: a ring of `ring` vertices around a centre (a hub when ring > 64: more than 64
// triangles), then `rings - 1` more rings; the centre gets the index after the rings, so that
// it and its fan (listed last) are not the first root and root triangle of the traversal; optional isolated vertex (last index),
// degenerate face and duplicated face.
function writeDisk(name, { ring = 100, rings = 4, isolated = false, degenerate = false, duplicate = false, frames = 8 }) {
  const folder = join(dir, name);
  mkdirSync(folder);
  const faces = [];
  const id = (r, i) => (r - 1) * ring + (i % ring); // ring r >= 1
  const centre = rings * ring;
  for (let r = 1; r < rings; r++) {
    for (let i = 0; i < ring; i++) {
      faces.push([id(r, i), id(r + 1, i), id(r + 1, i + 1)]);
      faces.push([id(r, i), id(r + 1, i + 1), id(r, i + 1)]);
    }
  }
  for (let i = 0; i < ring; i++) faces.push([centre, id(1, i), id(1, i + 1)]); // the fan last: not the root triangle
  const V = centre + 1 + (isolated ? 1 : 0);
  if (degenerate) faces.push([id(2, 3), id(2, 3), id(2, 4)]);
  if (duplicate) faces.push(faces[faces.length - (degenerate ? 2 : 1)].slice());
  for (let f = 0; f < frames; f++) {
    const lines = [];
    for (let v = 0; v < V; v++) {
      let x = 0, y = 0;
      if (v < centre) {
        const r = 1 + Math.floor(v / ring), a = (2 * Math.PI * (v % ring)) / ring;
        x = r * Math.cos(a);
        y = r * Math.sin(a);
      } else if (v > centre) x = rings + 2;
      const z = 0.3 * Math.sin(0.7 * x + 0.4 * f) * Math.cos(0.5 * y - 0.3 * f) + 0.05 * f;
      lines.push(`v ${x.toFixed(6)} ${y.toFixed(6)} ${z.toFixed(6)}`);
    }
    for (const t of faces) lines.push(`f ${t[0] + 1} ${t[1] + 1} ${t[2] + 1}`);
    writeFileSync(join(folder, `${f + 1}.obj`), lines.join('\n') + '\n');
  }
  return folder;
}

const run = (...a) => execFileSync(morphpack, a, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });

function check(label, packed, reference = null) {
  const g = parseGltf(new Uint8Array(readFileSync(packed)), (uri) => new Uint8Array(readFileSync(join(dirname(packed), uri))));
  const t0 = performance.now();
  let meshes;
  try {
    meshes = decodeGltfStreams(g);
  } catch (e) {
    console.log(`${label}: REJECTED ${e.message}`);
    return false;
  }
  const ms = performance.now() - t0;
  let bad = [];
  const gRef = reference ? parseGltf(new Uint8Array(readFileSync(reference)), (uri) => new Uint8Array(readFileSync(join(dirname(reference), uri)))) : g;
  for (const m of meshes) {
    const mesh = reference ? gRef.json.meshes[g.json.meshes.indexOf(m.mesh)] : m.mesh;
    bad = bad.concat(decodedFormMismatches(gRef, { ...m, mesh }));
  }
  const h = meshes.map((m) => m.decoder.header).map((x) => `V ${x.vertexCount} T ${x.triangleCount} F ${x.frameCount} K ${x.basisCount} n ${x.levelCount}${x.hasConnectivity ? ' conn' : ''}${x.staticTables ? ' static' : ''}`);
  console.log(`${label}: ${h.join('; ')}; reference decode ${ms.toFixed(0)} ms; ${bad.length} mismatches${bad.length ? `: ${bad.slice(0, 3).join(' | ')}` : ''}`);
  return bad.length === 0;
}

const inputs = [
  ['hub-100', writeDisk('hub-100', { ring: 100, rings: 4 }), []],
  ['hub-isolated-degenerate-duplicate', writeDisk('hub-idd', { ring: 70, rings: 3, isolated: true, degenerate: true, duplicate: true }), []],
  ['small-disk-isolated-degenerate', writeDisk('small-idd', { ring: 12, rings: 5, isolated: true, degenerate: true, duplicate: true }), []],
];
if (existsSync(shared)) {
  for (const [name, frames] of [['chickenCrossing', '0:40'], ['horse-gallop', '0:16'], ['vellum_drape', '0:20']]) {
    const archive = join(shared, `${name}.tar.xz`);
    if (!existsSync(archive)) continue;
    execFileSync('tar', ['-xJf', archive, '-C', dir]);
    inputs.push([name, join(dir, name), ['--frames', frames]]);
  }
  const off = join(shared, 'small-off', 'handstand_mesh');
  if (existsSync(off)) inputs.push(['handstand_mesh', off, []]);
  for (const m of ['AnimatedMorphSphere', 'MorphStressTest', 'AnimatedMorphCube', 'SimpleMorph']) {
    const folder = join(shared, 'gltf', m);
    if (!existsSync(folder)) continue;
    const f = readdirSync(folder, { recursive: true }).find((x) => /\.(glb|gltf)$/.test(x));
    if (f) inputs.push([m, join(folder, f), []]);
  }
} else console.log(`(${shared} absent: generated inputs only)`);

let pass = 0, total = 0;
for (const [name, input, extra] of inputs) {
  const variants = [
    ['fallback --levels 0', ['--levels', '0'], false], // decimation can take a hub's fan below 65 triangles
    ['fallback --levels 4', ['--levels', '4'], false],
    ['--required --levels 3', ['--required', '--levels', '3'], true],
    ['--required --fast-decode --levels 2', ['--required', '--fast-decode', '--levels', '2'], true],
  ];
  for (const [vname, opts, unpackFirst] of variants) {
    const out = join(dir, `${name}-${total}.glb`);
    try {
      run('pack', input, '-o', out, '--quiet', ...extra, ...opts);
    } catch (e) {
      console.log(`${name} ${vname}: native pack failed: ${String(e.stderr).trim().split('\n').pop()}`);
      continue;
    }
    total++;
    let reference = null;
    if (unpackFirst) {
      reference = join(dir, `${name}-${total}-unpacked.glb`);
      run('unpack', out, '-o', reference);
    }
    if (check(`${name} ${vname}`, out, reference)) pass++;
  }
}
rmSync(dir, { recursive: true, force: true });
console.log(`${pass} of ${total} packed files decode to the native decoded form`);
console.log(`paths taken: ${[...coverage].map(([p, c]) => `${p} ${c}`).join('; ')}`);
