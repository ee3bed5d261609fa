// three.js in Chromium with WebGL2 on the shared data (../shared/data; skipped when absent):
// every frame sequence and glTF model packed `--target-kg 0.1428 --required` by the command
// line loads through GLTFMorphPCACompression and
//   - at sampled frames, the positions three.js computes (mixer.setTime, getVertexPosition)
//     match those of `morphpack unpack`'s file loaded by plain three.js, within spec section
//     10's tolerance carried to positions (three-helpers.js positionTolerance);
//   - for frame sequences, over ALL frames, the KG error of three.js's positions against the
//     source frames is within 0.001 of `morphpack eval`'s figure;
//   - a rendered frame draws the mesh (bounds from the decoded frames keep it on screen).

import { test, assert, fixture, note, fetchBytes } from './harness.js';
import {
  THREE, loadPacked, loadPlain, animatedMeshes, player, clipTimes, meshPositions, positionTolerance,
  maxAbsTrackValue, makeRenderer, GLTFMorphPCACompression,
} from './three-helpers.js';

const SEQUENCES = ['chickenCrossing', 'pcow', 'pdance', 'horse-gallop', 'samba', 'vellum_drape'];
const MODELS = ['AnimatedMorphCube', 'AnimatedMorphSphere', 'MorphPrimitivesTest', 'MorphStressTest', 'MorphStressTest-blender-reexport', 'SimpleMorph'];

/** Frames to sample: first, second, a few inside, last. */
function sampleFrames(n) {
  return [...new Set([0, 1, Math.floor(n / 7), Math.floor(n / 3), Math.floor(n / 2), Math.floor((2 * n) / 3), n - 2, n - 1])].filter((f) => f >= 0 && f < n).sort((a, b) => a - b);
}

/** Packed and unpacked scenes of one source, paired mesh by mesh and clip by clip. */
async function loadPair(source, renderer) {
  const packed = await fixture('pack', { source });
  const unpacked = await fixture('unpack', { source });
  const P = await loadPacked(packed.url, { renderer });
  const U = await loadPlain(unpacked.url);
  const pm = animatedMeshes(P.gltf.scene), um = animatedMeshes(U.scene);
  assert.equal(pm.length, um.length, `${source}: animated meshes of the packed and the unpacked file`);
  pm.forEach((m, i) => assert.equal(m.name, um[i].name, `${source}: mesh ${i} name`));
  assert.equal(P.gltf.animations.length, U.animations.length, `${source}: clips`);
  return { packed, P, U, pm, um };
}

// Two checks per position: the normative bound (spec section 10 carried to positions, which is
// loose where the weights are small: its absolute 2^-16 per weight multiplies the integer
// targets), and the position tolerance of the conformance vectors, 1e-5 max(1, peak |p|)
// (conformance/vectors.cpp: the same sums in another order), which a frame off by one fails.
function comparePositions(label, pmesh, umesh, maxWeight, stats) {
  const a = meshPositions(pmesh);
  const b = meshPositions(umesh);
  const tol = positionTolerance(umesh, maxWeight);
  assert.equal(a.length, b.length, `${label}: vertex count`);
  let peak = 1;
  for (const x of b) peak = Math.max(peak, Math.abs(x));
  const vtol = 1e-5 * peak;
  for (let e = 0; e < a.length; e++) {
    const d = Math.abs(a[e] - b[e]);
    if (!(d <= tol[e])) throw new Error(`${label}: vertex ${(e / 3) | 0} axis ${e % 3}: three.js ${a[e]}, unpack ${b[e]} (difference ${d}, spec section 10 bound ${tol[e]})`);
    if (!(d <= vtol)) throw new Error(`${label}: vertex ${(e / 3) | 0} axis ${e % 3}: three.js ${a[e]}, unpack ${b[e]} (difference ${d}, vector tolerance ${vtol})`);
    stats.ratio = Math.max(stats.ratio, d / tol[e]);
    stats.abs = Math.max(stats.abs, d / peak);
  }
}

async function checkSampledFrames(source) {
  const renderer = makeRenderer(320, 240);
  const { P, U, pm, um } = await loadPair(source, renderer);
  const stats = { ratio: 0, abs: 0 };
  let checked = 0;
  for (let c = 0; c < P.gltf.animations.length; c++) {
    const clipP = P.gltf.animations[c];
    const clipU = U.animations.find((x) => x.name === clipP.name) || U.animations[c];
    const times = clipTimes(clipU);
    const a = player(P.gltf.scene, clipP), b = player(U.scene, clipU);
    const maxW = maxAbsTrackValue(clipU);
    for (const f of sampleFrames(times.length)) {
      a.set(times[f]);
      b.set(times[f]);
      pm.forEach((m, i) => {
        comparePositions(`${source} clip ${clipP.name} frame ${f} mesh ${m.name}`, m, um[i], maxW, stats);
        checked++;
      });
    }
  }
  if (P.gltf.animations.length === 0) {
    // A file without clips (MorphPrimitivesTest): the rest shape with the default weights.
    pm.forEach((m, i) => { comparePositions(`${source} rest mesh ${m.name}`, m, um[i], 1, stats); checked++; });
  }
  // One render: the packed scene draws without errors and its bounds hold the decoded frames.
  const scene = new THREE.Scene();
  scene.add(P.gltf.scene);
  const box = new THREE.Box3().setFromObject(P.gltf.scene);
  assert.ok(!box.isEmpty(), `${source}: empty bounds`);
  for (const m of pm) {
    const bb = m.geometry.boundingBox;
    assert.ok(bb && !bb.isEmpty(), `${source}: mesh ${m.name} has no bounding box`);
    const p = meshPositions(m);
    for (let i = 0; i < p.length; i += 3) {
      const v = new THREE.Vector3(p[i], p[i + 1], p[i + 2]);
      const slack = 1e-4 * (1 + bb.getSize(new THREE.Vector3()).length());
      if (bb.distanceToPoint(v) > slack) throw new Error(`${source}: mesh ${m.name} vertex ${i / 3} at ${v.toArray()} outside its bounding box`);
    }
  }
  const camera = new THREE.PerspectiveCamera(40, 4 / 3, 0.01, 1e6);
  const sphere = box.getBoundingSphere(new THREE.Sphere());
  camera.position.copy(sphere.center).add(new THREE.Vector3(0, 0, sphere.radius * 3));
  camera.lookAt(sphere.center);
  scene.add(new THREE.AmbientLight(0xffffff, 2));
  renderer.render(scene, camera);
  renderer.dispose();
  note(`${source}: ${checked} mesh frames, largest difference ${stats.abs.toExponential(2)} of max(1, peak |p|), ${stats.ratio.toExponential(2)} of the spec bound`);
}

for (const name of [...SEQUENCES.map((s) => `seq:${s}`), ...MODELS.map((m) => `gltf:${m}`)]) {
  test(`${name}: three.js positions at sampled frames match morphpack unpack`, () => checkSampledFrames(name), { timeout: 240000 });
}

/** POSTs bytes to the runner, which keeps them for a fixture (evaluatePositions). */
export async function upload(name, typed) {
  const r = await fetch(`/__upload?name=${encodeURIComponent(name)}`, { method: 'POST', body: typed });
  if (!r.ok) throw new Error(`upload ${name}: HTTP ${r.status} ${await r.text()}`);
}

for (const seq of SEQUENCES) {
  const source = `seq:${seq}`;
  test(`${source}: KG error of three.js over all frames is within 0.001 of morphpack eval`, async () => {
    const packed = await fixture('pack', { source });
    const ev = await fixture('evaluate', { source });
    const renderer = makeRenderer(64, 64);
    const P = await loadPacked(packed.url, { renderer });
    const meshes = animatedMeshes(P.gltf.scene);
    assert.equal(meshes.length, 1, 'one animated mesh');
    const mesh = meshes[0];
    const V = mesh.geometry.attributes.position.count;
    const clip = P.gltf.animations[0];
    const times = clipTimes(clip);
    assert.equal(times.length, ev.meshes[0].frames, 'keyframes of the clip and frames eval compared');
    // Every frame as three.js computes it, sent to the runner; `morphpack eval` compares them
    // with the source frames (lining the stream's vertex order up as it does for the file).
    const pl = player(P.gltf.scene, clip);
    const all = new Float32Array(times.length * 3 * V);
    const pos = new Float64Array(3 * V);
    for (let f = 0; f < times.length; f++) {
      pl.set(times[f]);
      meshPositions(mesh, pos);
      all.set(pos, f * 3 * V);
    }
    const name = `kg-${seq}-${Date.now()}.f32`;
    await upload(name, all);
    const mine = await fixture('evaluatePositions', { source, upload: name });
    const kgThree = mine.meshes[0].kgError;
    const evalKg = ev.meshes[0].kgError;
    const info = GLTFMorphPCACompression.getInfo(mesh);
    note(`${seq}: K ${info.basisCount}, path ${info.path}, ${times.length} frames: KG of three.js's positions ${kgThree.toFixed(6)} (vertex order ${mine.meshes[0].vertexOrder}), morphpack eval of the file ${evalKg.toFixed(6)}`);
    assert.equal(mine.meshes[0].vertices, V, 'vertices eval compared');
    assert.below(Math.abs(kgThree - evalKg), 0.001, `${seq}: |KG three.js - KG eval|`);
    renderer.dispose();
  }, { timeout: 300000 });
}
