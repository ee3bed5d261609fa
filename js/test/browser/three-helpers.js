// three.js side of the browser tests and benchmarks: load a packed file through the plugin and
// its unpacked form through the plain GLTFLoader, pair the meshes, and read the positions
// three.js computes (mixer.setTime, then mesh.getVertexPosition; CPU-path meshes are
// evaluated first by GLTFMorphPCACompression.update, as a render would).

import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { MorphpackDecoder } from 'morphpack';
import { GLTFMorphPCACompression } from 'morphpack/three';

export { THREE, GLTFLoader, MorphpackDecoder, GLTFMorphPCACompression };

/** Loads a packed file with the plugin. Resolves to { gltf, plugin, ms }. */
export async function loadPacked(url, options = {}) {
  await MorphpackDecoder.ready;
  const loader = new GLTFLoader();
  let plugin = null;
  loader.register((parser) => (plugin = new GLTFMorphPCACompression(parser, MorphpackDecoder, options)));
  const t0 = performance.now();
  const gltf = await loader.loadAsync(url);
  return { gltf, plugin, ms: performance.now() - t0 };
}

/** Loads a standard glTF (an unpacked file) with three.js alone. */
export async function loadPlain(url) {
  return new GLTFLoader().loadAsync(url);
}

/** The meshes with morph targets or driven by the plugin, in traversal order. */
export function animatedMeshes(root) {
  const out = [];
  root.traverse((o) => {
    if (o.isMesh && (o.morphTargetInfluences || GLTFMorphPCACompression.getInfo(o))) out.push(o);
  });
  return out;
}

/** A mixer playing one clip once and holding its last frame (so t = duration is the last key). */
export function player(root, clip) {
  const mixer = new THREE.AnimationMixer(root);
  const action = mixer.clipAction(clip);
  action.setLoop(THREE.LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
  return {
    mixer,
    set(t) {
      mixer.setTime(t);
      GLTFMorphPCACompression.update(root);
    },
  };
}

/** The keyframe times of a clip (its weights track). */
export function clipTimes(clip) {
  const track = clip.tracks.find((t) => t.name.endsWith('.morphTargetInfluences')) || clip.tracks[0];
  return track.times;
}

/** Positions of every vertex of a mesh as three.js computes them now (Float64Array 3V). */
export function meshPositions(mesh, out = null) {
  const n = mesh.geometry.attributes.position.count;
  const p = out || new Float64Array(3 * n);
  const v = new THREE.Vector3();
  for (let i = 0; i < n; i++) {
    mesh.getVertexPosition(i, v);
    p[3 * i] = v.x;
    p[3 * i + 1] = v.y;
    p[3 * i + 2] = v.z;
  }
  return p;
}

/**
 * Spec section 10's tolerance carried to a position of the unpacked mesh now: its base is within
 * tb = 2^-16 (1 + Mb) and each weight within tw = 2^-16 (1 + Mw) of the f64 values (targets are
 * exact), for each of the two decoders, so two decoded forms differ by at most 2 tb + 2 tw sum|T|;
 * plus the float32 rounding of an evaluation of n = targets + 1 terms on either side,
 * 2 n 2^-24 (|b| + sum |w T|). Mw: the largest |weight| of the clip.
 */
export function positionTolerance(mesh, maxWeight) {
  const g = mesh.geometry;
  const base = g.attributes.position;
  const targets = g.morphAttributes.position || [];
  const w = mesh.morphTargetInfluences || [];
  let mb = 0;
  for (const x of base.array) mb = Math.max(mb, Math.abs(x));
  const tb = 2 ** -16 * (1 + mb);
  const tw = 2 ** -16 * (1 + maxWeight);
  const n = targets.length + 1;
  const tol = new Float64Array(3 * base.count);
  for (let i = 0; i < base.count; i++) {
    for (let c = 0; c < 3; c++) {
      let sumT = 0, sumWT = 0;
      for (let k = 0; k < targets.length; k++) {
        const t = Math.abs(targets[k].getComponent(i, c));
        sumT += t;
        sumWT += Math.abs(w[k]) * t;
      }
      const b = Math.abs(base.getComponent(i, c));
      tol[3 * i + c] = 2 * tb + 2 * tw * sumT + 2 * n * 2 ** -24 * (b + sumWT);
    }
  }
  return tol;
}

export function maxAbsTrackValue(clip) {
  let m = 0;
  for (const t of clip.tracks) if (t.name.endsWith('.morphTargetInfluences')) for (const x of t.values) m = Math.max(m, Math.abs(x));
  return m;
}

/** KG error (spec section 10): 100 ||A - B|| / ||A - E(A)||, accumulated frame by frame in f64. */
export class KgAccumulator {
  constructor() {
    this.num = 0;
    this.den = 0;
  }
  add(ref, cand) {
    const n = ref.length / 3;
    const c = [0, 0, 0];
    for (let i = 0; i < n; i++) for (let a = 0; a < 3; a++) c[a] += ref[3 * i + a];
    for (let a = 0; a < 3; a++) c[a] /= n;
    for (let i = 0; i < n; i++) {
      for (let a = 0; a < 3; a++) {
        const r = ref[3 * i + a];
        const d = r - cand[3 * i + a];
        const e = r - c[a];
        this.num += d * d;
        this.den += e * e;
      }
    }
  }
  get value() {
    return (100 * Math.sqrt(this.num)) / Math.sqrt(this.den);
  }
}

/** A renderer on a fresh canvas of the given size. */
export function makeRenderer(width = 640, height = 480, options = {}) {
  const canvas = document.createElement('canvas');
  canvas.width = width;
  canvas.height = height;
  document.body.appendChild(canvas);
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: true, ...options });
  renderer.setPixelRatio(1);
  renderer.setSize(width, height, false);
  return renderer;
}
