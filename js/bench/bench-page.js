// In-page part of browser-bench.js: decode timings and progressive states, called through
// page.evaluate (window.bench). Not a test: it prints figures.

import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { MeshoptDecoder } from 'three/addons/libs/meshopt_decoder.module.js';
import { MorphpackDecoder } from 'morphpack';
import { GLTFMorphPCACompression } from 'morphpack/three';
import { compressedMeshes } from '../viewer/gltf-streams.js';
import { parseContainer } from '../viewer/glb-inspect.js';

async function bytesOf(url) {
  const r = await fetch(url);
  if (!r.ok) throw new Error(`${url}: HTTP ${r.status}`);
  return new Uint8Array(await r.arrayBuffer());
}

const median = (v) => {
  const s = [...v].sort((a, b) => a - b);
  const n = s.length;
  return n % 2 ? s[(n - 1) >> 1] : (s[n / 2 - 1] + s[n / 2]) / 2;
};

function meshoptViews(bytes) {
  // The compressed buffer views of a gltfpack file, as three.js's GLTFLoader decodes them.
  const doc = parseContainer(bytes);
  const out = [];
  for (const v of doc.json.bufferViews || []) {
    const x = v.extensions && (v.extensions.EXT_meshopt_compression || v.extensions.KHR_meshopt_compression);
    if (!x) continue;
    const buffer = doc.json.buffers[x.buffer];
    const base = buffer.uri === undefined ? doc.bin : null;
    if (!base) throw new Error('only GLB buffers');
    out.push({ source: base.subarray(x.byteOffset || 0, (x.byteOffset || 0) + x.byteLength), count: x.count, stride: x.byteStride, mode: x.mode, filter: x.filter || 'NONE' });
  }
  return out;
}

async function parseScene(bytes, withPlugin, renderer) {
  const loader = new GLTFLoader();
  loader.setMeshoptDecoder(MeshoptDecoder);
  let plugin = null;
  if (withPlugin) loader.register((parser) => (plugin = new GLTFMorphPCACompression(parser, MorphpackDecoder, { renderer })));
  const gltf = await loader.parseAsync(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength), '');
  if (plugin) await plugin.complete;
  return gltf;
}

function disposeScene(gltf) {
  gltf.scene.traverse((o) => {
    if (o.geometry) o.geometry.dispose();
    if (o.material) for (const m of [].concat(o.material)) m.dispose();
  });
}

/**
 * Decode timings of one sequence, the four measurements interleaved in each repetition so that
 * the machine's load hits them alike. Returns medians and all samples (ms).
 */
async function decodeTimes({ morphpackUrl, fastUrl, gltfpackUrl, reps }) {
  await MorphpackDecoder.ready;
  await MeshoptDecoder.ready;
  const renderer = new THREE.WebGLRenderer({ canvas: document.createElement('canvas') });
  const mp = await bytesOf(morphpackUrl);
  const fast = fastUrl ? await bytesOf(fastUrl) : null;
  const gp = await bytesOf(gltfpackUrl);
  const streams = await compressedMeshes(mp, location.href);
  const fastStreams = fast ? await compressedMeshes(fast, location.href) : null;
  const views = meshoptViews(gp);
  const samples = { mpDecode: [], mpFastDecode: [], mpScene: [], mpBounds: [], mpFastScene: [], meshoptDecode: [], gltfpackScene: [] };
  const time = async (key, fn) => {
    const t0 = performance.now();
    await fn();
    samples[key].push(performance.now() - t0);
  };
  for (let r = 0; r < reps + 1; r++) {
    // Repetition 0 warms up (compilation, caches) and is dropped.
    await time('mpDecode', () => { for (const m of streams) MorphpackDecoder.decode(m.header, m.sections, m.triangles); });
    if (fastStreams) await time('mpFastDecode', () => { for (const m of fastStreams) MorphpackDecoder.decode(m.header, m.sections, m.triangles); });
    await time('meshoptDecode', () => {
      for (const v of views) {
        const target = new Uint8Array(v.count * v.stride);
        MeshoptDecoder.decodeGltfBuffer(target, v.count, v.stride, v.source, v.mode, v.filter);
      }
    });
    let g;
    await time('mpScene', async () => { g = await parseScene(mp, true, renderer); });
    // The plugin computes the bounds (every frame) when they are first read: at the first render.
    await time('mpBounds', () => { g.scene.traverse((o) => o.geometry && o.geometry.boundingSphere); });
    disposeScene(g);
    if (fast) {
      await time('mpFastScene', async () => { g = await parseScene(fast, true, renderer); });
      disposeScene(g);
    }
    await time('gltfpackScene', async () => { g = await parseScene(gp, false, renderer); });
    disposeScene(g);
    if (r === 0) for (const k in samples) samples[k].length = 0;
  }
  renderer.dispose();
  const out = {};
  for (const k in samples) if (samples[k].length) out[k] = { median: median(samples[k]), min: Math.min(...samples[k]), max: Math.max(...samples[k]), n: samples[k].length };
  return out;
}

/**
 * The animation a progressive loader displays after the first `levels` LEVEL sections: the
 * plugin's progressive path fed from memory, the LEVEL bytes past that section held back.
 * Uploads the positions of every frame (three.js, getVertexPosition) as `upload`.
 */
async function progressiveState({ url, levels, upload }) {
  await MorphpackDecoder.ready;
  const bytes = await bytesOf(url);
  const doc = parseContainer(bytes);
  const ext = doc.json.meshes[0].extensions.EXT_morph_pca_compression;
  const views = doc.json.bufferViews;
  const lv = ext.sections.levels.map((i) => views[i]);
  const holdFrom = levels < lv.length ? doc.binOffset + (lv[levels].byteOffset || 0) : Infinity;
  const holdEnd = lv.length ? doc.binOffset + Math.max(...lv.map((v) => (v.byteOffset || 0) + v.byteLength)) : -Infinity;
  const held = Number.isFinite(holdFrom) ? holdEnd - holdFrom : 0;
  const fetchImpl = async (u, init = {}) => {
    const m = /bytes=(\d+)-(\d*)/.exec((init.headers && (init.headers.Range || init.headers.range)) || '');
    const from = m ? Number(m[1]) : 0;
    const to = m && m[2] ? Number(m[2]) + 1 : bytes.byteLength;
    let pos = from;
    const body = new ReadableStream({
      pull(c) {
        if (pos >= to) return c.close();
        const limit = pos < holdFrom ? Math.min(to, holdFrom) : pos >= holdEnd ? to : pos;
        if (limit > pos) { c.enqueue(bytes.slice(pos, limit)); pos = limit; return; }
        return new Promise((resolve) => init.signal && init.signal.addEventListener('abort', () => { c.error(new DOMException('aborted', 'AbortError')); resolve(); }, { once: true }));
      },
    });
    return new Response(body, { status: m ? 206 : 200 });
  };
  const loader = new GLTFLoader();
  let plugin = null;
  const progressive = Number.isFinite(holdFrom) ? { url: 'memory:file', fetch: fetchImpl } : false;
  loader.register((parser) => (plugin = new GLTFMorphPCACompression(parser, MorphpackDecoder, { progressive })));
  const gltf = await loader.parseAsync(bytes.buffer.slice(0), '');
  let mesh = null;
  gltf.scene.traverse((o) => { if (!mesh && GLTFMorphPCACompression.getInfo(o)) mesh = o; });
  const deadline = performance.now() + 60000;
  while (GLTFMorphPCACompression.getInfo(mesh).levelsRefined < Math.min(levels, ext.levelCount)) {
    if (performance.now() > deadline) throw new Error(`level ${levels} not reached`);
    await new Promise((r) => setTimeout(r, 5));
  }
  const info = GLTFMorphPCACompression.getInfo(mesh);
  const clip = gltf.animations[0];
  const track = clip.tracks.find((t) => t.name.endsWith('.morphTargetInfluences'));
  const mixer = new THREE.AnimationMixer(gltf.scene);
  const action = mixer.clipAction(clip);
  action.setLoop(THREE.LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
  const V = mesh.geometry.attributes.position.count;
  const all = new Float32Array(track.times.length * 3 * V);
  const v = new THREE.Vector3();
  for (let f = 0; f < track.times.length; f++) {
    mixer.setTime(track.times[f]);
    GLTFMorphPCACompression.update(gltf.scene);
    for (let i = 0; i < V; i++) {
      mesh.getVertexPosition(i, v);
      all[3 * (f * V + i)] = v.x; all[3 * (f * V + i) + 1] = v.y; all[3 * (f * V + i) + 2] = v.z;
    }
  }
  const r = await fetch(`/__upload?name=${encodeURIComponent(upload)}`, { method: 'POST', body: all });
  if (!r.ok) throw new Error(`upload: HTTP ${r.status}`);
  if (plugin) plugin.dispose();
  // Bytes received: the whole file but the held LEVEL bytes.
  return { levelsRefined: info.levelsRefined, levelCount: info.levelCount, fileBytes: bytes.byteLength, received: bytes.byteLength - held, triangles: mesh.geometry.index ? mesh.geometry.index.count / 3 : null };
}

window.bench = { decodeTimes, progressiveState };
window.benchReady = true;
