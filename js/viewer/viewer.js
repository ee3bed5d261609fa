// The morphpack viewer: open or drop a .glb (or ?url=), play its clips, and read per compressed
// mesh what the file spends its bytes on (the breakdown `morphpack info` prints), the decode
// time, K, levels and frames; the "levels received" slider reloads the file as a progressive
// loader would show it after the first L LEVEL sections (the plugin's progressive path, fed
// from memory and held at that section).
//
// Query parameters: url=FILE, t=SECONDS (start paused at that time), clip=INDEX, level=L,
// paused=1, grid=0 (no ground grid). window.viewer exposes load(), setTime(), render() and `ready` for tests.

import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { RoomEnvironment } from 'three/addons/environments/RoomEnvironment.js';
import { MeshoptDecoder } from 'three/addons/libs/meshopt_decoder.module.js';
import { MorphpackDecoder } from 'morphpack';
import { GLTFMorphPCACompression } from 'morphpack/three';
import { inspect } from './glb-inspect.js';
import { compressedMeshes } from './gltf-streams.js';

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);

// ---------------------------------------------------------------------------------------------
// Scene

const canvas = $('view');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(Math.min(2, window.devicePixelRatio || 1));
renderer.outputColorSpace = THREE.SRGBColorSpace;
renderer.toneMapping = THREE.NeutralToneMapping;
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x202226);
const pmrem = new THREE.PMREMGenerator(renderer);
scene.environment = pmrem.fromScene(new RoomEnvironment(), 0.04).texture;
scene.environmentIntensity = 0.45;
const key = new THREE.DirectionalLight(0xffffff, 1.1);
key.position.set(1, 2, 1.5);
scene.add(key, new THREE.HemisphereLight(0xdde6ff, 0x2a2623, 0.6));
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
camera.position.set(0, 1, 3);
const controls = new OrbitControls(camera, canvas);
controls.enableDamping = true;
let grid = null;

const state = {
  name: '', bytes: null, report: null, gltf: null, plugin: null, root: null,
  mixer: null, action: null, clipIndex: 0, playing: true, speed: 1,
  levelLimit: null, maxLevels: 0, decodeMs: [], loadMs: 0, loadToken: 0,
};

function resize() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== Math.floor(w * renderer.getPixelRatio()) || canvas.height !== Math.floor(h * renderer.getPixelRatio())) {
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
  }
}

const timer = new THREE.Timer();
function frame(now) {
  timer.update(now);
  const dt = Math.min(0.1, timer.getDelta());
  if (state.mixer && state.playing) {
    state.mixer.update(dt * state.speed);
    updateTimeUi();
  }
  controls.update();
  render();
  requestAnimationFrame(frame);
}

function render() {
  resize();
  renderer.render(scene, camera);
}

// ---------------------------------------------------------------------------------------------
// UI helpers

const fmtBytes = (n) => (n >= 1048576 ? `${(n / 1048576).toFixed(2)} MB` : n >= 10240 ? `${(n / 1024).toFixed(1)} KB` : `${n.toLocaleString('en')} B`);
const fmtInt = (n) => (n === undefined || n === null ? '–' : Number(n).toLocaleString('en'));
const fmtMs = (ms) => (ms >= 100 ? `${ms.toFixed(0)} ms` : `${ms.toFixed(1)} ms`);
const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);

function showError(where, e) {
  const code = e && e.code !== undefined ? `${e.code}: ` : '';
  const msg = e && e.message ? e.message : String(e);
  const el = $('error');
  el.innerHTML = `<b>${esc(where)}</b>\n${esc(code + msg)}`;
  el.classList.remove('hidden');
  console.warn(`${where}: ${code}${msg}`);
}
function clearError() {
  $('error').classList.add('hidden');
}
function loading(on, text = 'loading') {
  $('loading').classList.toggle('hidden', !on);
  $('loading-text').textContent = text;
}

function kv(rows) {
  return `<table class="kv">${rows.filter(Boolean).map(([k, v]) => `<tr><td>${esc(k)}</td><td>${v}</td></tr>`).join('')}</table>`;
}

function barRows(items, total) {
  const max = Math.max(1, ...items.map((x) => x.bytes));
  return `<div class="bars">${items
    .map((x) => `<div class="bar-row"><span class="name" title="${esc(x.name)}">${esc(x.name)}</span><span class="bar ${x.cls || ''}"><span style="width:${((100 * x.bytes) / max).toFixed(1)}%"></span></span><span class="val">${fmtBytes(x.bytes)}${total ? ` <span class="dim">${((100 * x.bytes) / total).toFixed(1)}%</span>` : ''}</span></div>`)
    .join('')}</div>`;
}

// ---------------------------------------------------------------------------------------------
// Panels

function renderFileInfo() {
  const r = state.report;
  const el = $('file-info');
  el.classList.remove('hidden');
  const tags = [];
  if (r && r.meshes.length) tags.push(`<span class="tag ok">EXT_morph_pca_compression</span>`);
  if (r && r.extensionRequired) tags.push('<span class="tag">required</span>');
  if (r && r.extensionsUsed.includes('EXT_meshopt_compression')) tags.push('<span class="tag">meshopt</span>');
  const anims = state.gltf ? state.gltf.animations.length : 0;
  const rows = [
    ['file size', fmtBytes(state.bytes.byteLength)],
    r && ['JSON', `${fmtBytes(r.jsonBytes)} <span class="dim">${((100 * r.jsonBytes) / r.fileBytes).toFixed(1)}%</span>`],
    r && r.meshes.length && ['streams', `${fmtBytes(r.streamBytes)} <span class="dim">${((100 * r.streamBytes) / r.fileBytes).toFixed(1)}%</span>`],
    r && ['other data', `${fmtBytes(r.otherBytes)} <span class="dim">${((100 * r.otherBytes) / r.fileBytes).toFixed(1)}%</span>`],
    ['load + decode', fmtMs(state.loadMs)],
    ['clips', fmtInt(anims)],
  ];
  el.innerHTML = `<h3>${esc(state.name)}</h3><div>${tags.join('')}</div>${kv(rows)}`;
}

function renderMeshes() {
  const r = state.report;
  const out = [];
  const objectsByMesh = new Map();
  if (state.root) {
    state.root.traverse((o) => {
      const info = GLTFMorphPCACompression.getInfo(o);
      if (info && !objectsByMesh.has(info.meshIndex)) objectsByMesh.set(info.meshIndex, info);
    });
  }
  (r ? r.meshes : []).forEach((m, i) => {
    const live = objectsByMesh.get(m.mesh);
    const total = r.fileBytes;
    const items = m.sections.map((s) => ({ name: s.name, bytes: s.byteLength, cls: s.name.startsWith('level') ? 'levels' : '' }));
    const levelsIn = live ? live.levelsRefined : m.levelCount;
    const rows = [
      ['glTF vertices', fmtInt(m.gltfVertices)],
      ['codec vertices (V)', fmtInt(m.vertexCount)],
      ['frames (F)', fmtInt(m.frameCount)],
      ['basis vectors (K)', `${fmtInt(m.basisCount)} <span class="dim">→ ${fmtInt(3 * m.basisCount + 3)} targets</span>`],
      ['levels', `${levelsIn} / ${m.levelCount} received`],
      ['quantization step', m.quantizationStep !== undefined ? m.quantizationStep.toPrecision(4) : '–'],
      m.kgError !== undefined && ['KG error (encoder)', m.kgError.toFixed(4)],
      m.maxError !== undefined && ['max error / diagonal', m.maxError.toExponential(2)],
      ['stream', `${fmtBytes(m.bytes.stream)} <span class="dim">${((8 * m.bytes.stream) / (m.frameCount * m.vertexCount)).toFixed(3)} bpfv</span>`],
      state.decodeMs[i] !== undefined && ['decode (wasm)', `${fmtMs(state.decodeMs[i])} <span class="dim">to q + basis</span>`],
      live && ['render path', `${live.path}${live.path === 'cpu' ? ' <span class="dim">(CPU positions)</span>' : ' <span class="dim">(GPU morph)</span>'}`],
      live && ['normals', live.normals],
    ];
    out.push(`<section class="card"><h2>Mesh ${m.mesh}</h2><h3>${esc(m.name)}</h3>${kv(rows)}<div class="small dim" style="margin-top:6px">bytes by section (share of the file)</div>${barRows(items, total)}</section>`);
  });
  if (r) {
    out.push(`<section class="card"><h2>Whole file</h2>${barRows([
      { name: 'JSON', bytes: r.jsonBytes, cls: 'json' },
      { name: 'streams', bytes: r.streamBytes },
      { name: 'other data', bytes: r.otherBytes, cls: 'other' },
    ], r.fileBytes)}</section>`);
  }
  if (r && !r.meshes.length && state.gltf) {
    out.unshift(`<section class="card dim">No mesh of this file uses EXT_morph_pca_compression; three.js shows it as it is.</section>`);
  }
  $('meshes').innerHTML = out.join('');
}

function renderLevels() {
  const r = state.report;
  const max = r ? Math.max(0, ...r.meshes.map((m) => m.levelCount)) : 0;
  state.maxLevels = max;
  $('levels').classList.toggle('hidden', !(r && r.meshes.length && max > 0));
  if (!(r && r.meshes.length && max > 0)) return;
  const L = state.levelLimit === null ? max : state.levelLimit;
  const slider = $('level');
  slider.max = String(max);
  slider.value = String(L);
  const need = bytesForLevels(L);
  $('level-text').innerHTML = `${L} of ${max} LEVEL sections · file bytes needed ${fmtBytes(need)} of ${fmtBytes(r.fileBytes)} (${((100 * need) / r.fileBytes).toFixed(1)} %)`;
}

/** Bytes of the file a progressive loader has read when every mesh has its first L levels. */
function bytesForLevels(L) {
  const r = state.report;
  if (!r || r.container !== 'glb') return r ? r.fileBytes : 0;
  let excluded = 0;
  for (const m of r.meshes) {
    const levels = m.sections.filter((s) => s.name.startsWith('level '));
    for (let i = L; i < levels.length; i++) excluded += levels[i].byteLength;
  }
  return r.fileBytes - excluded;
}

// ---------------------------------------------------------------------------------------------
// Playback

function setupAnimation() {
  const anims = state.gltf.animations;
  $('playbar').classList.toggle('hidden', anims.length === 0);
  const sel = $('clip');
  sel.innerHTML = anims.map((a, i) => `<option value="${i}">${esc(a.name || `clip ${i}`)} · ${a.duration.toFixed(2)} s</option>`).join('');
  if (!anims.length) return;
  state.mixer = new THREE.AnimationMixer(state.root);
  selectClip(Math.min(state.clipIndex, anims.length - 1));
}

function selectClip(i) {
  const anims = state.gltf.animations;
  state.clipIndex = i;
  $('clip').value = String(i);
  state.mixer.stopAllAction();
  state.action = state.mixer.clipAction(anims[i]);
  state.action.play();
  $('scrub').max = String(anims[i].duration || 0);
  state.mixer.setTime(0);
  updateTimeUi();
}

function clipFps() {
  const clip = state.gltf && state.gltf.animations[state.clipIndex];
  if (!clip) return 0;
  const track = clip.tracks.find((t) => t.name.endsWith('.morphTargetInfluences')) || clip.tracks[0];
  return track && track.times.length > 1 ? (track.times.length - 1) / (track.times[track.times.length - 1] - track.times[0]) : 0;
}

function currentTime() {
  return state.action ? state.action.time : 0;
}

function updateTimeUi() {
  const t = currentTime();
  $('scrub').value = String(t);
  $('time').textContent = `${t.toFixed(3)} s`;
  const fps = clipFps();
  $('frame').textContent = fps ? `frame ${Math.round(t * fps)}` : '';
  $('play').textContent = state.playing ? '❚❚' : '▶';
}

function setTime(t) {
  if (!state.mixer) return;
  state.mixer.setTime(t);
  updateTimeUi();
}

function setPlaying(on) {
  state.playing = on;
  updateTimeUi();
}

// ---------------------------------------------------------------------------------------------
// Loading

/** A fetch over the in-memory file that holds LEVEL bytes past the first L levels (progressive preview). */
function heldFetch(bytes, [holdFrom, holdEnd]) {
  return async (url, init = {}) => {
    const m = /bytes=(\d+)-(\d*)/.exec((init.headers && (init.headers.Range || init.headers.range)) || '');
    const from = m ? Number(m[1]) : 0;
    const to = m && m[2] ? Number(m[2]) + 1 : bytes.byteLength;
    let pos = from;
    const signal = init.signal;
    const body = new ReadableStream({
      pull(controller) {
        if (signal && signal.aborted) return controller.error(new DOMException('aborted', 'AbortError'));
        if (pos >= to) return controller.close();
        const limit = pos < holdFrom ? Math.min(to, holdFrom) : pos >= holdEnd ? to : pos;
        if (limit > pos) {
          controller.enqueue(bytes.slice(pos, limit));
          pos = limit;
          return;
        }
        // Held: the rest of the LEVEL bytes never arrive (until the load is dropped).
        return new Promise((resolve) => {
          if (signal) signal.addEventListener('abort', () => { controller.error(new DOMException('aborted', 'AbortError')); resolve(); }, { once: true });
        });
      },
    });
    return new Response(body, { status: m ? 206 : 200, headers: { 'Content-Length': String(to - from) } });
  };
}

function heldRange(L) {
  // File bytes [from, end) not received: from the earliest LEVEL section past the first L (of
  // any mesh) to the end of the last LEVEL section; everything else arrives.
  const r = state.report;
  let from = Infinity, end = -Infinity;
  for (const m of r.meshes) {
    const levels = m.sections.filter((s) => s.name.startsWith('level '));
    if (L < levels.length) from = Math.min(from, r.binOffset + levels[L].byteOffset);
    for (const s of levels) end = Math.max(end, r.binOffset + s.byteOffset + s.byteLength);
  }
  return [from, end];
}

function disposeCurrent() {
  if (state.plugin) try { state.plugin.dispose(); } catch {}
  if (state.root) {
    scene.remove(state.root);
    state.root.traverse((o) => {
      if (o.geometry) o.geometry.dispose();
      if (o.material) for (const m of [].concat(o.material)) m.dispose();
    });
  }
  if (state.mixer) state.mixer.stopAllAction();
  state.gltf = state.root = state.mixer = state.action = state.plugin = null;
}

function frameCamera() {
  if (!state.root) return;
  state.root.updateMatrixWorld(true);
  // Meshes the plugin drives carry boxes over every decoded frame: frame the whole animation.
  // Otherwise the vertices as drawn now (three.js's own box of a morph-target mesh grows by the
  // target values, which for a vertex cache can be far too large).
  let driven = false;
  state.root.traverse((o) => { if (GLTFMorphPCACompression.getInfo(o)) driven = true; });
  const box = new THREE.Box3().setFromObject(state.root, !driven);
  if (box.isEmpty()) return;
  const sphere = box.getBoundingSphere(new THREE.Sphere());
  const r = Math.max(sphere.radius, 1e-6);
  const dist = r / Math.sin(THREE.MathUtils.degToRad(camera.fov / 2)) * 1.15;
  const dir = new THREE.Vector3(0.55, 0.35, 1).normalize();
  camera.position.copy(sphere.center).addScaledVector(dir, dist);
  camera.near = dist / 100;
  camera.far = dist * 100;
  camera.updateProjectionMatrix();
  controls.target.copy(sphere.center);
  controls.update();
  if (grid) scene.remove(grid);
  if (params.get('grid') === '0') return;
  grid = new THREE.GridHelper(r * 6, 24, 0x3a3d44, 0x2b2e33);
  grid.position.set(sphere.center.x, box.min.y, sphere.center.z);
  scene.add(grid);
}

async function timeDecodes(bytes) {
  // The wasm decode of each stream alone (HEADER to the last LEVEL, to q + basis), median of 3.
  state.decodeMs = [];
  let meshes;
  try {
    meshes = await compressedMeshes(bytes, location.href);
  } catch {
    return;
  }
  for (const m of meshes) {
    const times = [];
    for (let i = 0; i < 3; i++) {
      const t0 = performance.now();
      MorphpackDecoder.decode(m.header, m.sections, m.triangles);
      times.push(performance.now() - t0);
    }
    times.sort((a, b) => a - b);
    state.decodeMs.push(times[1]);
  }
}

async function load(bytes, name, { level = null, keepView = false } = {}) {
  const token = ++state.loadToken;
  clearError();
  loading(true, `loading ${name}`);
  $('drop-hint').classList.add('hidden');
  const time = currentTime();
  disposeCurrent();
  state.bytes = bytes;
  state.name = name;
  try {
    state.report = inspect(bytes);
  } catch (e) {
    state.report = null;
    loading(false);
    showError(name, e);
    return;
  }
  state.levelLimit = level;
  let progressive = false;
  if (level !== null && state.report.container === 'glb' && level < Math.max(...state.report.meshes.map((m) => m.levelCount))) {
    progressive = { url: `memory:${encodeURIComponent(name)}`, fetch: heldFetch(bytes, heldRange(level)) };
  }
  try {
    await MorphpackDecoder.ready;
    const loader = new GLTFLoader();
    loader.setMeshoptDecoder(MeshoptDecoder);
    let plugin = null;
    loader.register((parser) => (plugin = new GLTFMorphPCACompression(parser, MorphpackDecoder, {
      renderer, progressive,
      onRefine: () => { if (token === state.loadToken) { renderMeshes(); } },
    })));
    const t0 = performance.now();
    const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
    const gltf = await loader.parseAsync(buffer, '');
    if (token !== state.loadToken) return;
    state.loadMs = performance.now() - t0;
    state.gltf = gltf;
    state.plugin = plugin;
    state.root = gltf.scene || gltf.scenes[0];
    scene.add(state.root);
    if (plugin && progressive && level > 0) {
      // Wait until the held section: every mesh has its first `level` levels (or the load fails).
      await new Promise((resolve, reject) => {
        const check = () => {
          let done = true;
          state.root.traverse((o) => {
            const info = GLTFMorphPCACompression.getInfo(o);
            if (info && info.levelsRefined < Math.min(level, info.levelCount)) done = false;
          });
          if (done) resolve();
          return done;
        };
        if (check()) return;
        const timer = setInterval(() => { if (check() || token !== state.loadToken) clearInterval(timer); }, 10);
        plugin.complete.catch(reject);
      });
    }
    setupAnimation();
    if (!keepView) frameCamera();
    if (keepView && state.mixer) setTime(time);
    await timeDecodes(bytes);
  } catch (e) {
    if (token === state.loadToken) showError(name, e);
  } finally {
    if (token === state.loadToken) loading(false);
  }
  if (token !== state.loadToken) return;
  renderFileInfo();
  renderLevels();
  renderMeshes();
  render();
}

async function loadUrl(url) {
  const name = decodeURIComponent(url.split('/').pop().split('?')[0]) || url;
  try {
    const r = await fetch(url);
    if (!r.ok) throw new Error(`HTTP ${r.status} ${r.statusText}`);
    await load(new Uint8Array(await r.arrayBuffer()), name);
  } catch (e) {
    showError(url, e);
  }
}

async function loadFile(file) {
  if (!file) return;
  try {
    await load(new Uint8Array(await file.arrayBuffer()), file.name);
  } catch (e) {
    showError(file.name, e);
  }
}

// ---------------------------------------------------------------------------------------------
// Wiring

for (const id of ['file', 'file2']) $(id).addEventListener('change', (e) => loadFile(e.target.files[0]));
window.addEventListener('dragover', (e) => { e.preventDefault(); document.body.classList.add('dragging'); });
window.addEventListener('dragleave', (e) => { if (e.target === document.documentElement || e.clientX <= 0) document.body.classList.remove('dragging'); });
window.addEventListener('drop', (e) => {
  e.preventDefault();
  document.body.classList.remove('dragging');
  loadFile(e.dataTransfer.files[0]);
});
$('play').addEventListener('click', () => setPlaying(!state.playing));
$('scrub').addEventListener('input', (e) => { setPlaying(false); setTime(Number(e.target.value)); });
$('clip').addEventListener('change', (e) => selectClip(Number(e.target.value)));
$('speed').addEventListener('change', (e) => { state.speed = Number(e.target.value); });
$('level').addEventListener('change', (e) => {
  const L = Number(e.target.value);
  load(state.bytes, state.name, { level: L >= state.maxLevels ? null : L, keepView: true });
});
$('level').addEventListener('input', (e) => {
  const need = bytesForLevels(Number(e.target.value));
  $('level-text').textContent = `${e.target.value} of ${state.maxLevels} LEVEL sections · file bytes needed ${fmtBytes(need)} (${((100 * need) / state.report.fileBytes).toFixed(1)} %) · release to load`;
});
window.addEventListener('keydown', (e) => {
  if (e.target.tagName === 'INPUT' && e.target.type !== 'range') return;
  if (e.code === 'Space') { e.preventDefault(); setPlaying(!state.playing); }
  if (e.key === 'f' || e.key === 'F') frameCamera();
});

window.viewer = {
  ready: false,
  state,
  load: async (bytes, name, opts) => { await load(bytes, name, opts); },
  loadUrl,
  setTime,
  setPlaying,
  render,
  frameCamera,
  camera,
  controls,
  renderer,
};

requestAnimationFrame(frame);
(async () => {
  const url = params.get('url');
  if (params.get('paused') || params.get('t')) state.playing = false;
  if (params.get('clip')) state.clipIndex = Number(params.get('clip'));
  if (url) {
    await loadUrl(url);
    if (params.get('level') !== null && state.report) {
      const L = Number(params.get('level'));
      if (L < state.maxLevels) await load(state.bytes, state.name, { level: L });
    }
    if (params.get('t')) setTime(Number(params.get('t')));
    render();
  }
  window.viewer.ready = true;
})();
