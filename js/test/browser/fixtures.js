// Node side of the browser tests: the data a page asks for through fixture(kind, args).
// Packed files, decoded forms and frame arrays are made with the project's own command line
// (build/gltf-tools/morphpack) into a cache folder outside git (build/js-cache, or
// $MORPHPACK_JS_CACHE), keyed by the command and the binary's size and mtime, so a second run
// is fast and a rebuilt binary re-packs. Shared data (../shared/data beside the repository, or
// $MORPHPACK_SHARED_DATA) is read-only and never copied into the repository.

import { execFile } from 'node:child_process';
import crypto from 'node:crypto';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const HERE = path.dirname(fileURLToPath(import.meta.url));
export const JS_DIR = path.resolve(HERE, '..', '..');
export const REPO = path.resolve(JS_DIR, '..');
export const SHARED = process.env.MORPHPACK_SHARED_DATA || path.resolve(REPO, '..', 'shared', 'data');
export const CACHE = process.env.MORPHPACK_JS_CACHE || path.join(REPO, 'build', 'js-cache');
export const BIN = process.env.MORPHPACK_BIN || path.join(REPO, 'build', 'gltf-tools', 'morphpack');

/** The shared frame sequences the tests and benchmarks use (frames: the range packed). */
export const SEQUENCES = [
  { name: 'chickenCrossing', frames: '0:350' },
  { name: 'pcow' },
  { name: 'pdance' },
  { name: 'horse-gallop' },
  { name: 'samba' },
  { name: 'vellum_drape' },
];

export class Skip extends Error {}

function run(cmd, args, { timeout = 900000 } = {}) {
  return new Promise((resolve, reject) => {
    execFile(cmd, args, { maxBuffer: 256 << 20, timeout }, (err, stdout, stderr) => {
      if (err) {
        const what = err.killed ? `timed out after ${timeout} ms` : `exit ${err.code}`;
        reject(new Error(`${path.basename(cmd)} ${args.join(' ')}: ${what}: ${String(stderr).trim().slice(-800)}`));
      } else resolve(stdout);
    });
  });
}

function binStamp() {
  let st;
  try {
    st = fs.statSync(BIN);
  } catch {
    throw new Error(`the morphpack command line is not built (${BIN}); build the project first (README)`);
  }
  return `${st.size}-${st.mtimeMs}`;
}

function hash(x) {
  return crypto.createHash('sha1').update(JSON.stringify(x)).digest('hex').slice(0, 12);
}

function requireShared() {
  if (!fs.existsSync(SHARED)) throw new Skip(`shared data not found at ${SHARED} (tests on shared data skipped)`);
}

const inflight = new Map();
/** Runs make() once per key (also across concurrent callers); the result stays cached. */
function once(key, make) {
  if (!inflight.has(key)) {
    const p = make();
    inflight.set(key, p);
    p.catch(() => inflight.delete(key));
  }
  return inflight.get(key);
}

function cacheUrl(file) {
  return '/cache/' + path.relative(CACHE, file).split(path.sep).map(encodeURIComponent).join('/');
}

async function atomicDir(dir, fill) {
  if (fs.existsSync(dir)) return dir;
  const tmp = `${dir}.tmp-${process.pid}`;
  fs.rmSync(tmp, { recursive: true, force: true });
  fs.mkdirSync(tmp, { recursive: true });
  try {
    await fill(tmp);
    fs.renameSync(tmp, dir);
  } catch (e) {
    fs.rmSync(tmp, { recursive: true, force: true });
    throw e;
  }
  return dir;
}

/** The folder of a shared frame sequence, unpacked once into the cache. */
export function sequenceDir(name) {
  requireShared();
  const archive = path.join(SHARED, `${name}.tar.xz`);
  if (!fs.existsSync(archive)) throw new Skip(`${archive} absent`);
  return once(`seq:${name}`, async () => {
    const dir = path.join(CACHE, 'seq', name);
    await atomicDir(dir, (tmp) => run('tar', ['-xJf', archive, '-C', tmp]));
    const inner = path.join(dir, name);
    return fs.existsSync(inner) ? inner : dir;
  });
}

/** The main file of a shared glTF model folder. */
export function gltfModelFile(name) {
  requireShared();
  const dir = path.join(SHARED, 'gltf', name);
  if (!fs.existsSync(dir)) throw new Skip(`${dir} absent`);
  const files = fs.readdirSync(dir).filter((f) => /\.(glb|gltf)$/i.test(f)).sort();
  const pick = files.find((f) => f.toLowerCase().endsWith('.glb')) || files[0];
  if (!pick) throw new Error(`${dir}: no .glb or .gltf`);
  return path.join(dir, pick);
}

export function gltfModels() {
  requireShared();
  const dir = path.join(SHARED, 'gltf');
  return fs.readdirSync(dir).filter((n) => fs.statSync(path.join(dir, n)).isDirectory()).sort();
}

/** source: 'seq:NAME' or 'gltf:NAME'. Resolves to the input path given to pack and eval. */
async function sourcePath(source) {
  const [kind, name] = source.split(':');
  if (kind === 'seq') return sequenceDir(name);
  if (kind === 'gltf') return gltfModelFile(name);
  throw new Error(`unknown source ${source}`);
}

function defaultFrames(source) {
  const s = SEQUENCES.find((x) => `seq:${x.name}` === source);
  return s && s.frames ? s.frames : null;
}

/**
 * Packs a source with `morphpack pack`. spec: { source, args: [...], frames? }.
 * Resolves to { url, file, bytes, info } (info: `morphpack info --json`).
 */
export async function pack(spec) {
  const src = await sourcePath(spec.source);
  const frames = spec.frames === undefined ? defaultFrames(spec.source) : spec.frames;
  const args = spec.args || ['--target-kg', '0.1428', '--required'];
  const key = hash({ source: spec.source, frames, args, bin: binStamp() });
  const base = `${spec.source.replace(/[:/]/g, '-')}-${key}`;
  return once(`pack:${key}`, async () => {
    const dir = path.join(CACHE, 'packed');
    fs.mkdirSync(dir, { recursive: true });
    const file = path.join(dir, `${base}.glb`);
    if (!fs.existsSync(file)) {
      const tmp = `${file}.tmp-${process.pid}.glb`;
      await run(BIN, ['pack', src, ...(frames ? ['--frames', frames] : []), ...args, '-o', tmp, '--quiet']);
      fs.renameSync(tmp, file);
    }
    const infoFile = `${file}.info.json`;
    if (!fs.existsSync(infoFile)) fs.writeFileSync(infoFile, await run(BIN, ['info', file, '--json']));
    return { url: cacheUrl(file), file, bytes: fs.statSync(file).size, info: JSON.parse(fs.readFileSync(infoFile, 'utf8')), source: spec.source, frames };
  });
}

/** `morphpack eval SOURCE PACKED --json` of a pack() result. */
export async function evaluate(spec) {
  const p = await pack(spec);
  const src = await sourcePath(spec.source);
  const out = `${p.file}.eval.json`;
  return once(`eval:${out}`, async () => {
    if (!fs.existsSync(out)) {
      const j = await run(BIN, ['eval', src, p.file, ...(p.frames ? ['--frames', p.frames] : []), '--json']);
      fs.writeFileSync(out, j);
    }
    return JSON.parse(fs.readFileSync(out, 'utf8'));
  });
}

/** `morphpack unpack PACKED -o X.glb [--level L]`: the decoded form as standard glTF. */
export async function unpack(spec) {
  const p = await pack(spec);
  const level = spec.level === undefined ? null : spec.level;
  const out = `${p.file}.unpacked${level === null ? '' : '-L' + level}.glb`;
  return once(`unpack:${out}`, async () => {
    if (!fs.existsSync(out)) {
      const tmp = `${out}.tmp-${process.pid}.glb`;
      await run(BIN, ['unpack', p.file, '-o', tmp, ...(level === null ? [] : ['--level', String(level)])]);
      fs.renameSync(tmp, out);
    }
    return { url: cacheUrl(out), file: out, bytes: fs.statSync(out).size };
  });
}

// --- OBJ frames ----------------------------------------------------------------------------

function naturalCompare(a, b) {
  return a.localeCompare(b, 'en', { numeric: true });
}

/** Parses an OBJ: { positions: Float64Array(3V), triangles: Uint32Array } (polygons as fans). */
export function parseObj(text) {
  const pos = [];
  const tri = [];
  for (const line of text.split('\n')) {
    if (line.startsWith('v ')) {
      const p = line.trim().split(/\s+/);
      pos.push(Number(p[1]), Number(p[2]), Number(p[3]));
    } else if (line.startsWith('f ')) {
      const p = line.trim().split(/\s+/).slice(1).map((x) => parseInt(x, 10));
      const n = pos.length / 3;
      const idx = p.map((i) => (i < 0 ? n + i : i - 1));
      for (let k = 1; k + 1 < idx.length; k++) tri.push(idx[0], idx[k], idx[k + 1]);
    }
  }
  return { positions: Float64Array.from(pos), triangles: Uint32Array.from(tri) };
}

function objFiles(dir) {
  return fs.readdirSync(dir).filter((f) => /\.(obj)$/i.test(f)).sort(naturalCompare).map((f) => path.join(dir, f));
}

function nonDegenerate(t) {
  const out = [];
  for (let i = 0; i + 2 < t.length; i += 3) if (t[i] !== t[i + 1] && t[i + 1] !== t[i + 2] && t[i] !== t[i + 2]) out.push(t[i], t[i + 1], t[i + 2]);
  return out;
}

/**
 * order[sourceVertex] = packed vertex, for a file whose vertices pack --required renumbered
 * (spec A.15). Each packed vertex is matched to the source vertex nearest to it in two
 * frames at once (the decoded positions are within the codec's error of their source), then
 * the match is proven: it must be one to one and take every source triangle to a triangle of
 * the packed file (as a vertex set), so a wrong match fails instead of skewing the figure.
 */
export function vertexCorrespondence(srcA, srcB, packA, packB) {
  const V = srcA.positions.length / 3;
  const sa = srcA.positions, sb = srcB.positions, pa = packA.positions, pb = packB.positions;
  // A uniform grid over frame A's source positions.
  let lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < V; i++) for (let c = 0; c < 3; c++) { lo[c] = Math.min(lo[c], sa[3 * i + c]); hi[c] = Math.max(hi[c], sa[3 * i + c]); }
  const n = Math.max(1, Math.round(Math.cbrt(V / 2)));
  const size = [0, 1, 2].map((c) => (hi[c] - lo[c]) / n || 1);
  const cellOf = (x, c) => Math.min(n - 1, Math.max(0, Math.floor((x - lo[c]) / size[c])));
  const cells = new Map();
  for (let i = 0; i < V; i++) {
    const k = (cellOf(sa[3 * i], 0) * n + cellOf(sa[3 * i + 1], 1)) * n + cellOf(sa[3 * i + 2], 2);
    if (!cells.has(k)) cells.set(k, []);
    cells.get(k).push(i);
  }
  const order = new Int32Array(V).fill(-1);
  const taken = new Uint8Array(V);
  for (let j = 0; j < V; j++) {
    const cx = cellOf(pa[3 * j], 0), cy = cellOf(pa[3 * j + 1], 1), cz = cellOf(pa[3 * j + 2], 2);
    let best = -1, bestD = Infinity;
    for (let r = 0; r <= n; r++) {
      // Cells of Chebyshev ring r; stop once the ring is farther than the best match.
      const ringDist = Math.max(0, r - 1) * Math.min(...size);
      if (best >= 0 && ringDist * ringDist > bestD) break;
      for (let x = cx - r; x <= cx + r; x++) for (let y = cy - r; y <= cy + r; y++) for (let z = cz - r; z <= cz + r; z++) {
        if (Math.max(Math.abs(x - cx), Math.abs(y - cy), Math.abs(z - cz)) !== r) continue;
        if (x < 0 || y < 0 || z < 0 || x >= n || y >= n || z >= n) continue;
        const list = cells.get((x * n + y) * n + z);
        if (!list) continue;
        for (const i of list) {
          let d = 0;
          for (let c = 0; c < 3; c++) {
            const e = sa[3 * i + c] - pa[3 * j + c], f = sb[3 * i + c] - pb[3 * j + c];
            d += e * e + f * f;
          }
          if (d < bestD) { bestD = d; best = i; }
        }
      }
    }
    if (best < 0 || taken[best]) throw new Error(`vertex correspondence: packed vertex ${j} has no free source match`);
    taken[best] = 1;
    order[best] = j;
  }
  const key = (a, b, c) => [a, b, c].sort((x, y) => x - y).join(',');
  const packedTris = new Set();
  const pt = packA.triangles;
  for (let t = 0; t + 2 < pt.length; t += 3) packedTris.add(key(pt[t], pt[t + 1], pt[t + 2]));
  const st = srcA.triangles;
  let checked = 0;
  for (let t = 0; t + 2 < st.length; t += 3) {
    if (st[t] === st[t + 1] || st[t + 1] === st[t + 2] || st[t] === st[t + 2]) continue;
    if (!packedTris.has(key(order[st[t]], order[st[t + 1]], order[st[t + 2]])))
      throw new Error(`vertex correspondence: source triangle ${t / 3} is not a triangle of the packed file`);
    checked++;
  }
  if (checked !== packedTris.size) throw new Error(`vertex correspondence: ${checked} source triangles, ${packedTris.size} packed`);
  return order;
}

/**
 * The source frames of a packed frame sequence, as float32, in the packed file's glTF vertex
 * order (pack --required renumbers the vertices in the stream's order, spec A.15; the
 * correspondence is read from the triangles, which keep their order, as `morphpack eval`
 * does). Also checks the frame count against the pack.
 * Resolves to { url, vertices, frames }.
 */
export async function sourceFrames(spec) {
  const p = await pack(spec);
  if (!p.source.startsWith('seq:')) throw new Error('sourceFrames: only for frame sequences');
  const out = `${p.file}.source.f32`;
  const meta = `${out}.json`;
  return once(`source:${out}`, async () => {
    if (!fs.existsSync(meta)) {
      const src = await sourcePath(p.source);
      let files = objFiles(src);
      if (p.frames) {
        const [a, b] = p.frames.split(':').map(Number);
        files = files.slice(a, b);
      }
      // The packed file's frames (glTF vertex order) from `morphpack unpack -o DIR/`.
      const tmpDir = `${p.file}.frames-tmp-${process.pid}/`;
      fs.rmSync(tmpDir, { recursive: true, force: true });
      await run(BIN, ['unpack', p.file, '-o', tmpDir]);
      const unpackedFiles = objFiles(tmpDir);
      const u0 = parseObj(fs.readFileSync(unpackedFiles[0], 'utf8'));
      const um = parseObj(fs.readFileSync(unpackedFiles[unpackedFiles.length >> 1], 'utf8'));
      fs.rmSync(tmpDir, { recursive: true, force: true });
      const first = parseObj(fs.readFileSync(files[0], 'utf8'));
      const mid = parseObj(fs.readFileSync(files[files.length >> 1], 'utf8'));
      const V = first.positions.length / 3;
      if (V !== u0.positions.length / 3) throw new Error(`${src}: ${V} vertices, the packed file ${u0.positions.length / 3}`);
      if (unpackedFiles.length !== files.length) throw new Error(`${src}: ${files.length} frames, the packed file ${unpackedFiles.length}`);
      const order = vertexCorrespondence(first, mid, u0, um);
      const data = new Float32Array(files.length * V * 3);
      files.forEach((f, fi) => {
        const o = parseObj(fs.readFileSync(f, 'utf8'));
        if (o.positions.length !== 3 * V) throw new Error(`${f}: ${o.positions.length / 3} vertices, frame 0 has ${V}`);
        const base = fi * V * 3;
        for (let v = 0; v < V; v++) {
          const d = base + 3 * order[v];
          data[d] = o.positions[3 * v];
          data[d + 1] = o.positions[3 * v + 1];
          data[d + 2] = o.positions[3 * v + 2];
        }
      });
      fs.writeFileSync(out, Buffer.from(data.buffer));
      fs.writeFileSync(meta, JSON.stringify({ vertices: V, frames: files.length }));
    }
    const m = JSON.parse(fs.readFileSync(meta, 'utf8'));
    return { url: cacheUrl(out), vertices: m.vertices, frames: m.frames };
  });
}

/** A shell-built gltfpack -cc file of a frame sequence (for the benchmark), made as bench/run.py does. */
export async function gltfpackFile(spec) {
  const src = await sequenceDir(spec.name);
  const frames = spec.frames === undefined ? defaultFrames(`seq:${spec.name}`) : spec.frames;
  const gltfpack = path.join(REPO, 'tools', 'node', 'node_modules', '.bin', 'gltfpack');
  const peer = path.join(REPO, 'build', 'bench', 'peer_tool');
  if (!fs.existsSync(gltfpack)) throw new Skip(`gltfpack not installed (${gltfpack}; scripts/setup.sh)`);
  if (!fs.existsSync(peer)) throw new Skip(`peer_tool not built (${peer})`);
  const key = hash({ name: spec.name, frames, vp: spec.vp });
  const out = path.join(CACHE, 'gltfpack', `${spec.name}-vp${spec.vp}-${key}.glb`);
  return once(`gltfpack:${out}`, async () => {
    if (!fs.existsSync(out)) {
      fs.mkdirSync(path.dirname(out), { recursive: true });
      const work = `${out}.work-${process.pid}`;
      fs.rmSync(work, { recursive: true, force: true });
      fs.mkdirSync(work, { recursive: true });
      try {
        const prep = path.join(work, 'prep');
        await run(peer, ['prepare', src, '-o', prep, ...(frames ? ['--frames', frames] : [])]);
        const vc = path.join(work, 'vertex_cache.glb');
        await run(peer, ['write-gltf', prep, '-o', vc]);
        await run(gltfpack, ['-i', vc, '-o', out, '-cc', '-vp', String(spec.vp)]);
      } finally {
        fs.rmSync(work, { recursive: true, force: true });
      }
    }
    return { url: cacheUrl(out), file: out, bytes: fs.statSync(out).size };
  });
}

/** The conformance corpus cases (conformance/corpus.json) with their URLs. */
export function corpus() {
  const j = JSON.parse(fs.readFileSync(path.join(REPO, 'conformance', 'corpus.json'), 'utf8'));
  return j.cases.map((c) => ({ ...c, url: `/repo/conformance/${c.file}` }));
}

/** The decoder vectors (conformance/vectors/*.json) with their URLs. */
export function vectors() {
  const dir = path.join(REPO, 'conformance', 'vectors');
  return fs.readdirSync(dir).filter((f) => f.endsWith('.json')).sort().map((f) => ({ name: f.replace(/\.json$/, ''), url: `/repo/conformance/vectors/${f}` }));
}

export const handlers = {
  pack,
  evaluate,
  unpack,
  sourceFrames,
  gltfpackFile,
  corpus: async () => corpus(),
  vectors: async () => vectors(),
  sequences: async () => { requireShared(); return SEQUENCES; },
  gltfModels: async () => gltfModels(),
};

/** Dispatches one fixture request: resolves to {value} | {skip} | {error}. */
export async function handleFixture(kind, args) {
  const h = handlers[kind];
  if (!h) return { error: `unknown fixture ${kind}` };
  try {
    return { value: await h(args) };
  } catch (e) {
    if (e instanceof Skip) return { skip: e.message };
    return { error: e && e.message ? e.message : String(e) };
  }
}
