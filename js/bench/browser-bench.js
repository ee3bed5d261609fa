#!/usr/bin/env node
// Browser measurements, printed as figures; not a test.
//
//   node bench/browser-bench.js [--reps 15] [--only decode|progressive] [--json OUT.json]
//
// 1. Decode time in headless Chromium, one page run, of chickenCrossing (frames 0:350) and
//    pdance at KG 0.1428: morphpack's wasm decode of the `pack --target-kg 0.1428 --required`
//    .glb (to basis + coefficients: MorphpackDecoder.decode on its buffer views; and to a
//    playable three.js scene: GLTFLoader.parse with GLTFMorphPCACompression) against three.js
//    GLTFLoader + MeshoptDecoder on the gltfpack -cc file of the same frames (made as
//    bench/run.py makes it: peer_tool prepare, peer_tool write-gltf, gltfpack -cc -vp N, with
//    the smallest -vp of bench/results/results.json whose KG is <= 0.1428), and the
//    meshoptimizer decode of its compressed views alone; and the plugin's bounds, computed when
//    first read (at the first render), after the scene. Medians of --reps, interleaved.
// 2. Progressive: chickenCrossing packed with --levels 4; after COARSE and after each LEVEL,
//    the file bytes received and the KG error of the animation three.js then displays
//    (every frame, morphpack eval against the source frames).
// Needs the shared data, the built command line, peer_tool and gltfpack (bench/run.sh setup).

import fs from 'node:fs';
import path from 'node:path';
import { startTestServer, launchBrowser, shellPage, importMap } from '../test/browser/run.js';
import { handleFixture, REPO } from '../test/browser/fixtures.js';

const argv = process.argv.slice(2);
const opt = (name, def) => {
  const i = argv.indexOf(name);
  return i >= 0 ? argv[i + 1] : def;
};
const REPS = Number(opt('--reps', 15));
const ONLY = opt('--only', null);
const JSON_OUT = opt('--json', null);

async function fx(kind, args) {
  const r = await handleFixture(kind, args);
  if (r.skip) throw new Error(`${kind}: skipped: ${r.skip}`);
  if (r.error) throw new Error(`${kind}: ${r.error}`);
  return r.value;
}

/** The smallest gltfpack -vp whose KG in bench/results/results.json is <= 0.1428. */
function gltfpackSetting(seq) {
  const j = JSON.parse(fs.readFileSync(path.join(REPO, 'bench', 'results', 'results.json'), 'utf8'));
  const rows = j.records.filter((r) => r.sequence === seq && r.method === 'gltfpack' && r.kg <= 0.1428).sort((a, b) => a.bytes - b.bytes);
  if (!rows.length) throw new Error(`no gltfpack row of ${seq} at KG <= 0.1428 in results.json`);
  return { vp: Number(rows[0].setting.replace('vp', '')), kg: rows[0].kg, benchBytes: rows[0].bytes };
}

function benchPage() {
  return `<!doctype html><html><head><meta charset="utf-8"><script type="importmap">${JSON.stringify(importMap())}</script></head>
<body><script type="module" src="/js/bench/bench-page.js"></script></body></html>`;
}

const fmt = (x, d = 2) => (x === undefined || x === null ? 'n/a' : x.toFixed(d));

async function main() {
  const server = await startTestServer(null, {
    '/__bench.html': (req, res) => {
      res.writeHead(200, { 'Content-Type': 'text/html; charset=utf-8' });
      res.end(benchPage());
    },
  });
  const browser = await launchBrowser();
  const results = { date: new Date().toISOString(), reps: REPS, load: fs.readFileSync('/proc/loadavg', 'utf8').trim(), chromium: browser.version(), decode: [], progressive: null };
  try {
    const page = await browser.newPage();
    page.on('pageerror', (e) => console.error(`page error: ${e.message}`));
    page.on('console', (m) => { if (m.type() === 'error') console.error(`console: ${m.text()}`); });
    await page.goto(`${server.origin}/__bench.html`);
    await page.waitForFunction(() => window.benchReady, null, { polling: 200, timeout: 60000 });
    page.setDefaultTimeout(0);

    if (!ONLY || ONLY === 'decode') {
      const specs = [];
      for (const seq of ['chickenCrossing', 'pdance']) {
        const g = gltfpackSetting(seq);
        const mp = await fx('pack', { source: `seq:${seq}` });
        const fast = await fx('pack', { source: `seq:${seq}`, args: ['--target-kg', '0.1428', '--required', '--fast-decode'] });
        const gp = await fx('gltfpackFile', { name: seq, vp: g.vp });
        specs.push({ seq, g, mp, fast, gp });
      }
      // One page run for both sequences, one after the other.
      for (const s of specs) {
        const t = await page.evaluate((a) => window.bench.decodeTimes(a), { morphpackUrl: s.mp.url, fastUrl: s.fast.url, gltfpackUrl: s.gp.url, reps: REPS });
        const m = s.mp.info.meshes[0];
        const row = { sequence: s.seq, morphpackBytes: s.mp.bytes, K: m.basisCount, levels: m.levelCount, fastBytes: s.fast.bytes, gltfpackBytes: s.gp.bytes, gltfpackVp: s.g.vp, gltfpackKg: s.g.kg, morphpackKg: m.kgError, times: t };
        results.decode.push(row);
        console.log(`${s.seq}: morphpack ${s.mp.bytes} B (K ${m.basisCount}, KG ${m.kgError.toFixed(4)}), --fast-decode ${s.fast.bytes} B; gltfpack -cc -vp ${s.g.vp} ${s.gp.bytes} B (KG ${s.g.kg.toFixed(4)} in results.json)`);
        console.log(`  wasm decode to basis + coefficients: ${fmt(t.mpDecode.median)} ms (--fast-decode ${fmt(t.mpFastDecode && t.mpFastDecode.median)} ms); meshoptimizer decode of the gltfpack views: ${fmt(t.meshoptDecode.median)} ms`);
        console.log(`  to a playable three.js scene: morphpack ${fmt(t.mpScene.median)} ms (--fast-decode ${fmt(t.mpFastScene && t.mpFastScene.median)} ms); GLTFLoader + MeshoptDecoder on gltfpack ${fmt(t.gltfpackScene.median)} ms  (medians of ${t.mpDecode.n})`);
        if (t.mpBounds) console.log(`  bounds over every frame, computed by the plugin when first read (first render): ${fmt(t.mpBounds.median)} ms`);
      }
    }

    if (!ONLY || ONLY === 'progressive') {
      const args = ['--target-kg', '0.1428', '--required', '--levels', '4'];
      const source = 'seq:chickenCrossing';
      const p = await fx('pack', { source, args });
      const m = p.info.meshes[0];
      const rows = [];
      console.log(`progressive: chickenCrossing 0:350 ${args.join(' ')}: ${p.bytes} B, K ${m.basisCount}, ${m.levelCount} levels`);
      for (let L = 0; L <= m.levelCount; L++) {
        const upload = `progressive-L${L}-${Date.now()}.f32`;
        const st = await page.evaluate((a) => window.bench.progressiveState(a), { url: p.url, levels: L, upload });
        const ev = await fx('evaluatePositions', { source, args, upload });
        const row = { levels: L, received: st.received, fileBytes: st.fileBytes, fraction: st.received / st.fileBytes, kg: ev.meshes[0].kgError, maxError: ev.meshes[0].maxError, triangles: st.triangles };
        rows.push(row);
        console.log(`  after ${L === 0 ? 'COARSE' : `LEVEL ${m.levelCount - L + 1} (${L} of ${m.levelCount})`}: ${st.received} B received (${(100 * row.fraction).toFixed(1)} % of the file), KG displayed ${row.kg.toFixed(4)}, max error ${row.maxError.toExponential(2)}, ${st.triangles} triangles`);
      }
      results.progressive = { file: { bytes: p.bytes, K: m.basisCount, levels: m.levelCount, sections: m.bytes }, rows };
    }
  } finally {
    await browser.close();
    await server.close();
  }
  results.loadEnd = fs.readFileSync('/proc/loadavg', 'utf8').trim();
  console.log(`load average at start ${results.load.split(' ').slice(0, 3).join(' ')}, at end ${results.loadEnd.split(' ').slice(0, 3).join(' ')}; ${results.chromium}`);
  if (JSON_OUT) fs.writeFileSync(JSON_OUT, JSON.stringify(results, null, 1));
}

main().catch((e) => {
  console.error(e && e.stack || e);
  process.exit(1);
});
