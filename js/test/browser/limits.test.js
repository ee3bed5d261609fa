// A large basis on a device limited to WebGL2's guaranteed 256 array-texture layers (shared
// data; skipped when absent). pcow packed `--target-kg 0.05 --required` has K >= 200, so
// 3K + 3 > 600 morph targets: three.js would need one array-texture layer per target. The
// software renderer here reports more layers, so the test imposes the limit on its WebGL2
// context (getParameter(MAX_ARRAY_TEXTURE_LAYERS) = 256) before the renderer is created, and
// checks what is actually drawn:
//   - the plugin does not give that geometry more morph targets than the device has layers;
//   - after renderer.render at sampled frames, the position attribute the GPU received holds
//     the positions of `morphpack unpack`'s file evaluated by three.js (1e-5 max(1, |p|));
//   - the rendered silhouette equals that of the unpacked file drawn by three.js's own GPU
//     morph path on an unlimited context (same camera, same frame).

import { test, assert, fixture, note } from './harness.js';
import { THREE, loadPacked, loadPlain, animatedMeshes, player, clipTimes, meshPositions, GLTFMorphPCACompression } from './three-helpers.js';

const LAYERS = 256;

function limitedRenderer(width, height) {
  const canvas = document.createElement('canvas');
  canvas.width = width;
  canvas.height = height;
  document.body.appendChild(canvas);
  const gl = canvas.getContext('webgl2', { antialias: false, preserveDrawingBuffer: true });
  const original = gl.getParameter.bind(gl);
  gl.getParameter = (p) => (p === gl.MAX_ARRAY_TEXTURE_LAYERS ? LAYERS : original(p));
  const renderer = new THREE.WebGLRenderer({ canvas, context: gl, antialias: false, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.setSize(width, height, false);
  return renderer;
}

function plainRenderer(width, height) {
  const canvas = document.createElement('canvas');
  document.body.appendChild(canvas);
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.setSize(width, height, false);
  return renderer;
}

/** Draws a scene as a white silhouette on black and returns its pixels' coverage (Uint8Array, 1 = covered). */
function silhouette(renderer, root, camera) {
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x000000);
  scene.overrideMaterial = new THREE.MeshBasicMaterial({ color: 0xffffff, side: THREE.DoubleSide });
  scene.add(root);
  renderer.render(scene, camera);
  const gl = renderer.getContext();
  const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
  const px = new Uint8Array(4 * w * h);
  gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
  scene.remove(root);
  const out = new Uint8Array(w * h);
  for (let i = 0; i < w * h; i++) out[i] = px[4 * i] > 127 ? 1 : 0;
  return out;
}

test('pcow at KG 0.05 (K >= 200) plays correctly with 256 array-texture layers', async () => {
  const source = 'seq:pcow';
  const args = ['--target-kg', '0.05', '--required'];
  const packed = await fixture('pack', { source, args });
  const K = packed.info.meshes[0].basisCount;
  assert.ok(K >= 200, `pcow at KG 0.05 has K = ${K}, the test needs K >= 200`);
  const unpacked = await fixture('unpack', { source, args });

  const W = 320, H = 240;
  const limited = limitedRenderer(W, H);
  assert.equal(limited.getContext().getParameter(limited.getContext().MAX_ARRAY_TEXTURE_LAYERS), LAYERS, 'the imposed limit');
  const P = await loadPacked(packed.url, { renderer: limited });
  const U = await loadPlain(unpacked.url);
  const [pm] = animatedMeshes(P.gltf.scene);
  const [um] = animatedMeshes(U.scene);
  const info = GLTFMorphPCACompression.getInfo(pm);
  assert.ok(info, 'the plugin drives the mesh');
  assert.equal(info.basisCount, K, 'K');
  const targets = (pm.geometry.morphAttributes.position || []).length;
  assert.ok(targets <= LAYERS, `the geometry has ${targets} morph targets, the device ${LAYERS} layers`);
  assert.equal(um.geometry.morphAttributes.position.length, 3 * K + 3, 'the unpacked file has 3K + 3 targets');

  const unlimited = plainRenderer(W, H);
  // The packed scene's bounds (from the decoded frames); the unpacked file's are inflated by its
  // integer targets (three.js grows them by the largest target value).
  const box = new THREE.Box3().setFromObject(P.gltf.scene);
  const sphere = box.getBoundingSphere(new THREE.Sphere());
  const camera = new THREE.PerspectiveCamera(35, W / H, sphere.radius * 0.05, sphere.radius * 20);
  camera.position.copy(sphere.center).add(new THREE.Vector3(sphere.radius * 0.6, sphere.radius * 0.4, sphere.radius * 2.8));
  camera.lookAt(sphere.center);

  const times = clipTimes(U.animations[0]);
  const a = player(P.gltf.scene, P.gltf.animations[0]);
  const b = player(U.scene, U.animations[0]);
  let worstPos = 0, worstPix = 0;
  for (const f of [0, 1, Math.floor(times.length / 3), Math.floor((2 * times.length) / 3), times.length - 1]) {
    // No explicit update(): the render itself must evaluate what it draws.
    a.mixer.setTime(times[f]);
    b.mixer.setTime(times[f]);
    const before = pm.geometry.attributes.position.version;
    const sp = silhouette(limited, P.gltf.scene, camera);
    const drawn = pm.geometry.attributes.position.array;
    if (pm.geometry.morphAttributes.position === undefined || pm.geometry.morphAttributes.position.length === 0) {
      assert.ok(f === 0 || pm.geometry.attributes.position.version !== before, `frame ${f}: the position attribute was not updated by the render`);
    }
    const ref = meshPositions(um);
    // What the GPU got: the attribute itself on the CPU path, three.js's evaluation otherwise.
    const got = targets === 0 ? drawn : meshPositions(pm);
    let peak = 1;
    for (const x of ref) peak = Math.max(peak, Math.abs(x));
    for (let e = 0; e < ref.length; e++) {
      const d = Math.abs(got[e] - ref[e]);
      if (!(d <= 1e-5 * peak)) throw new Error(`frame ${f}: vertex ${(e / 3) | 0} axis ${e % 3} drawn at ${got[e]}, unpack ${ref[e]}`);
      worstPos = Math.max(worstPos, d / peak);
    }
    const su = silhouette(unlimited, U.scene, camera);
    let covered = 0, differ = 0;
    for (let i = 0; i < sp.length; i++) {
      covered += su[i];
      differ += sp[i] !== su[i] ? 1 : 0;
    }
    assert.ok(covered > 0.005 * W * H, `frame ${f}: the unpacked mesh covers only ${covered} pixels`);
    // Equal positions within 1e-5 can move a silhouette edge pixel whose centre lies on the
    // edge; allow 0.5 % of the covered pixels.
    worstPix = Math.max(worstPix, differ / covered);
    assert.below(differ / covered, 0.005, `frame ${f}: silhouette pixels differing (${differ} of ${covered}; the drawn shape is not the frame set)`);
  }
  note(`pcow KG 0.05: K ${K}, path ${info.path}, ${targets} morph targets on the geometry; largest position difference ${worstPos.toExponential(2)} of max(1, |p|), silhouettes differ in ${(100 * worstPix).toFixed(3)} % of covered pixels`);
  limited.dispose();
  unlimited.dispose();
}, { timeout: 240000 });
