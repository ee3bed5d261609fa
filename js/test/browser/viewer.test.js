// The viewer page (js/viewer/index.html) on shared data (skipped when absent): chickenCrossing
// packed `--target-kg 0.1428 --required` shown by the viewer, against `morphpack unpack`'s file
// shown by the same viewer page (three.js alone), same camera, same time, both paused; the
// canvases are compared pixel by pixel. A frame five frames later must differ clearly (so the
// comparison can fail), and the viewer must list the file's sections and K. Also: a damaged
// file shows an error naming the file and the rule in the page, with no page error.

import { test, assert, fixture, note } from './harness.js';

const W = 1000, H = 480; // the viewer panel takes 360 px of the width

function openViewer(query) {
  return new Promise((resolve, reject) => {
    const f = document.createElement('iframe');
    f.style.width = `${W}px`;
    f.style.height = `${H}px`;
    f.style.border = '0';
    f.src = `/js/viewer/index.html?${query}`;
    document.body.appendChild(f);
    const t0 = performance.now();
    const poll = () => {
      const v = f.contentWindow && f.contentWindow.viewer;
      if (v && v.ready) return resolve({ frame: f, viewer: v, doc: f.contentDocument, win: f.contentWindow });
      if (performance.now() - t0 > 120000) return reject(new Error(`viewer ${query} not ready`));
      setTimeout(poll, 100);
    };
    f.addEventListener('error', () => reject(new Error('iframe failed')));
    poll();
  });
}

const frames = (win, n) => new Promise((resolve) => {
  const step = () => (n-- <= 0 ? resolve() : win.requestAnimationFrame(step));
  step();
});

/** Pixels of a viewer's WebGL canvas (the panel is not part of it). */
function pixels(v) {
  v.viewer.render();
  const c = v.doc.getElementById('view');
  const out = document.createElement('canvas');
  out.width = c.width;
  out.height = c.height;
  const ctx = out.getContext('2d');
  ctx.drawImage(c, 0, 0);
  return ctx.getImageData(0, 0, c.width, c.height);
}

/** Fraction of pixels whose largest channel difference exceeds 32 of 255, and the mean difference. */
function compare(a, b) {
  assert.equal(a.width, b.width, 'canvas widths');
  assert.equal(a.height, b.height, 'canvas heights');
  let big = 0, sum = 0;
  const n = a.width * a.height;
  for (let i = 0; i < n; i++) {
    let d = 0;
    for (let c = 0; c < 3; c++) d = Math.max(d, Math.abs(a.data[4 * i + c] - b.data[4 * i + c]));
    sum += d;
    if (d > 32) big++;
  }
  return { fraction: big / n, mean: sum / n };
}

function coverage(img, bg) {
  let n = 0;
  for (let i = 0; i < img.width * img.height; i++) {
    const d = Math.max(...[0, 1, 2].map((c) => Math.abs(img.data[4 * i + c] - bg[c])));
    if (d > 32) n++;
  }
  return n / (img.width * img.height);
}

function copyCamera(from, to) {
  to.camera.position.copy(from.camera.position);
  to.camera.quaternion.copy(from.camera.quaternion);
  to.camera.near = from.camera.near;
  to.camera.far = from.camera.far;
  to.camera.fov = from.camera.fov;
  to.camera.updateProjectionMatrix();
  to.controls.target.copy(from.controls.target);
  to.controls.update();
}

test('viewer screenshot of chickenCrossing matches the unpacked file rendered the same way', async () => {
  const packed = await fixture('pack', { source: 'seq:chickenCrossing' });
  const unpacked = await fixture('unpack', { source: 'seq:chickenCrossing' });
  const t = 3.0, later = 3.0 + 5 / 30;
  const A = await openViewer(`url=${encodeURIComponent(packed.url)}&t=${t}&grid=0`);
  const B = await openViewer(`url=${encodeURIComponent(unpacked.url)}&t=${t}&grid=0`);
  for (const v of [A, B]) {
    const err = v.doc.getElementById('error');
    assert.ok(err.classList.contains('hidden'), `viewer error: ${err.textContent}`);
  }
  // The panel lists the stream's sections and K of the packed file.
  const panel = A.doc.getElementById('meshes').textContent;
  for (const word of ['basis', 'coarse', 'connectivity', `${packed.info.meshes[0].basisCount} → `]) assert.ok(panel.includes(word), `the mesh panel lacks "${word}"`);
  assert.ok(A.doc.getElementById('file-info').textContent.includes('EXT_morph_pca_compression'), 'file panel tag');
  copyCamera(A.viewer, B.viewer);
  A.viewer.setTime(t);
  B.viewer.setTime(t);
  await frames(A.win, 3);
  await frames(B.win, 3);
  const pa = pixels(A), pb = pixels(B);
  const same = compare(pa, pb);
  const cov = coverage(pb, [0x20, 0x22, 0x26]);
  B.viewer.setTime(later);
  await frames(B.win, 3);
  const other = compare(pa, pixels(B));
  note(`chickenCrossing t = ${t} s, ${pa.width}x${pa.height}: mesh covers ${(100 * cov).toFixed(2)} % of the canvas; packed vs unpacked: ${(100 * same.fraction).toFixed(3)} % of pixels differ by more than 32/255 (mean difference ${same.mean.toFixed(3)}/255); against 5 frames later: ${(100 * other.fraction).toFixed(3)} % (mean ${other.mean.toFixed(3)})`);
  assert.ok(cov > 0.002, `the mesh covers only ${(100 * cov).toFixed(3)} % of the canvas`);
  // Positions agree within 1e-5 of the mesh size (three.test.js), far below a pixel: only
  // antialiased edge pixels whose coverage rounds differently can change. Allow 2 % of the
  // mesh's pixels, and require the comparison to see a 5-frame step as 5x more different.
  assert.below(same.fraction, 0.02 * cov, 'pixels differing between the packed and the unpacked file');
  assert.ok(other.fraction > 5 * same.fraction && other.fraction > 0.05 * cov, `a frame 5 frames later differs by only ${(100 * other.fraction).toFixed(3)} % of pixels: the comparison cannot tell frames apart`);
}, { timeout: 300000 });

test('viewer shows a damaged file\'s error in the page, naming the file and the rule', async () => {
  const v = await openViewer(`url=${encodeURIComponent('/repo/conformance/stream/checksum-mismatch.glb')}`);
  const err = v.doc.getElementById('error');
  assert.ok(!err.classList.contains('hidden'), 'no error shown');
  assert.ok(err.textContent.includes('checksum-mismatch.glb'), `the error does not name the file: ${err.textContent}`);
  assert.ok(err.textContent.includes('STREAM_INVALID'), `the error does not name the rule: ${err.textContent}`);
}, { timeout: 120000 });
