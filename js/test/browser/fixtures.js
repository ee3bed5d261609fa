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
  // The model's file, in the folder or one level down (glTF/), as bench/run.py finds it.
  for (const d of [dir, ...fs.readdirSync(dir).map((n) => path.join(dir, n)).filter((p) => fs.statSync(p).isDirectory())]) {
    const files = fs.readdirSync(d).filter((f) => /\.(glb|gltf)$/i.test(f)).sort();
    const pick = files.find((f) => f.toLowerCase().endsWith('.glb')) || files[0];
    if (pick) return path.join(d, pick);
  }
  throw new Error(`${dir}: no .glb or .gltf`);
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

/** The packed file's triangle list in glTF vertex order (frame 0 of `morphpack unpack -o DIR/`). */
async function packedTriangles(p) {
  const out = `${p.file}.triangles.u32`;
  return once(`tris:${out}`, async () => {
    if (!fs.existsSync(out)) {
      const tmpDir = `${p.file}.frames-tmp-${process.pid}/`;
      fs.rmSync(tmpDir, { recursive: true, force: true });
      try {
        await run(BIN, ['unpack', p.file, '-o', tmpDir]);
        const o = parseObj(fs.readFileSync(objFiles(tmpDir)[0], 'utf8'));
        fs.writeFileSync(out, Buffer.from(o.triangles.buffer));
      } finally {
        fs.rmSync(tmpDir, { recursive: true, force: true });
      }
    }
    const b = fs.readFileSync(out);
    return new Uint32Array(b.buffer, b.byteOffset, b.byteLength / 4);
  });
}

/** Saves a body a page POSTs to /__upload?name=NAME (positions three.js computed). */
export function saveUpload(name, body) {
  if (!/^[A-Za-z0-9._-]{1,100}$/.test(name)) throw new Error(`bad upload name ${name}`);
  const dir = path.join(CACHE, 'uploads');
  fs.mkdirSync(dir, { recursive: true });
  fs.writeFileSync(path.join(dir, name), body);
}

/**
 * `morphpack eval SOURCE CANDIDATE --json` where the candidate is the frames a page computed
 * (uploaded as float32, frame after frame, xyz per glTF vertex of the packed file), written as
 * OBJ frames with the packed file's triangles: eval lines the stream's vertex order up with the
 * source by its own rule (spec A.15), so the figure is computed as eval computes its own.
 * spec: { source, upload, args? } (args: the pack arguments).
 */
export async function evaluatePositions(spec) {
  const p = await pack(spec);
  const src = await sourcePath(p.source);
  const file = path.join(CACHE, 'uploads', spec.upload);
  if (!/^[A-Za-z0-9._-]{1,100}$/.test(spec.upload) || !fs.existsSync(file)) throw new Error(`no upload ${spec.upload}`);
  const b = fs.readFileSync(file);
  const pos = new Float32Array(b.buffer, b.byteOffset, b.byteLength / 4);
  const tris = await packedTriangles(p);
  const V = p.info.meshes[0].gltfVertices;
  const F = pos.length / (3 * V);
  if (!Number.isInteger(F) || F < 1) throw new Error(`upload ${spec.upload}: ${pos.length} floats is not frames of ${V} vertices`);
  const dir = `${file}.obj-${process.pid}`;
  fs.rmSync(dir, { recursive: true, force: true });
  fs.mkdirSync(dir, { recursive: true });
  try {
    let faces = '';
    for (let t = 0; t < tris.length; t += 3) faces += `f ${tris[t] + 1} ${tris[t + 1] + 1} ${tris[t + 2] + 1}\n`;
    for (let f = 0; f < F; f++) {
      const lines = [];
      for (let v = 0; v < V; v++) {
        const o = 3 * (f * V + v);
        lines.push(`v ${pos[o]} ${pos[o + 1]} ${pos[o + 2]}`);
      }
      fs.writeFileSync(path.join(dir, `${f}.obj`), lines.join('\n') + '\n' + faces);
    }
    const out = await run(BIN, ['eval', src, dir, ...(p.frames ? ['--frames', p.frames] : []), '--json']);
    return JSON.parse(out);
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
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
  evaluatePositions,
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
