// The runner itself: a page gets WebGL2 (SwiftShader) and three.js from the import map.
import { test, assert } from './harness.js';
import * as THREE from 'three';

test('WebGL2 context and three.js renderer', async () => {
  const canvas = document.createElement('canvas');
  const renderer = new THREE.WebGLRenderer({ canvas });
  const gl = renderer.getContext();
  assert.ok(typeof WebGL2RenderingContext !== 'undefined' && gl instanceof WebGL2RenderingContext, 'three.js did not get a WebGL2 context');
  assert.ok(gl.getParameter(gl.MAX_ARRAY_TEXTURE_LAYERS) >= 256, 'MAX_ARRAY_TEXTURE_LAYERS below the WebGL2 minimum');
  renderer.dispose();
});
