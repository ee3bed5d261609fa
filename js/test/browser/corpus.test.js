// Every damaged file of the conformance corpus (conformance/corpus.json, valid: false) loaded
// in the page by GLTFLoader with GLTFMorphPCACompression (validate: true, so that R1, R2, R22,
// R23 and the core data checks run): the load promise rejects with the rule's code (the case's
// `code`, or one of its `also` codes, which the corpus lists as broken by the same edit),
// within the test's timeout. Cases of no rule of the extension (rule "-": a file three.js's
// GLTFLoader itself cannot read, such as JSON that does not parse) are rejected by GLTFLoader
// before any plugin exists; for those a rejection with a message is required and, when the
// error carries a code, it must be the case's. Always with no page error, unhandled rejection or console error (the
// runner fails the test on those). Needs only the repository's data.

import { test, assert, fetchJson } from './harness.js';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { MorphpackDecoder } from 'morphpack';
import { GLTFMorphPCACompression } from 'morphpack/three';

const cases = (await fetchJson('/repo/conformance/corpus.json')).cases.filter((c) => !c.valid);

// Whether a corpus file's JSON lists KHR_draco_mesh_compression in extensionsUsed.
async function declaresDraco(file) {
  const bytes = new Uint8Array(await (await fetch(`/repo/conformance/${file}`)).arrayBuffer());
  let text;
  if (file.endsWith('.glb')) {
    const length = new DataView(bytes.buffer).getUint32(12, true);
    text = new TextDecoder().decode(bytes.subarray(20, 20 + length));
  } else {
    text = new TextDecoder().decode(bytes);
  }
  try {
    return (JSON.parse(text).extensionsUsed || []).includes('KHR_draco_mesh_compression');
  } catch {
    return false;
  }
}

test('the corpus has damaged files', () => {
  assert.ok(cases.length > 0, 'no case with valid: false');
});

for (const c of cases) {
  test(`${c.file} rejects with ${c.code}${c.rule && c.rule !== '-' ? ` (${c.rule})` : ''}`, async () => {
    await MorphpackDecoder.ready;
    const loader = new GLTFLoader();
    loader.register((parser) => new GLTFMorphPCACompression(parser, MorphpackDecoder, { validate: true }));
    let result;
    try {
      result = await loader.loadAsync(`/repo/conformance/${c.file}`);
    } catch (e) {
      const allowed = [c.code, ...(c.also || [])];
      const fileLevel = c.rule === '-';
      if (e && e.code === undefined && await declaresDraco(c.file)) {
        // GLTFLoader refuses a file that declares Draco when it has no DRACOLoader, before any
        // plugin runs (the plugin's own R14 check is tested in Node, three-corpus.test.js).
        assert.ok(/DRACOLoader/.test(e.message), `${c.file}: ${e.message}`);
        return;
      }
      assert.ok(allowed.includes(e && e.code) || (fileLevel && e && e.code === undefined), `${c.file}: rejected with code ${e && e.code} (${e && e.message}), expected ${allowed.join(' or ')}`);
      assert.ok(typeof e.message === 'string' && e.message.length > 0, 'the error has a message');
      return;
    }
    throw new Error(`${c.file}: loaded (${result && result.scene ? 'a scene' : result}), expected a rejection with ${c.code}`);
  }, { timeout: 20000, allowConsole: c.code === 'GLTF_DATA_INVALID' ? [/Failed to load resource: the server responded with a status of 404/] : [] });
}
