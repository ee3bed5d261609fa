// gltf.js: the glTF side of the reference decoder (spec/README.md sections 2, 3, 4, 6, 8.3), for
// the tests and the measurement scripts: parse a .glb/.gltf, decode every EXT_morph_pca_compression
// stream with the triangle list derived as section 4 says, and check the decoded form (section 2,
// version 2 with decodedForm, else the earlier form) against the file: R20, R22, R23, R26 to R29.

import { createDecoder } from './morphpack_reference.js';

export const EXT = 'EXT_morph_pca_compression';

const NCOMP = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4 };
const SIZE = { 5121: 1, 5123: 2, 5125: 4, 5126: 4 };

// Parses a .glb or .gltf. loadUri(uri) returns the bytes of an external buffer (data URIs are
// decoded here).
export function parseGltf(u8, loadUri = null) {
  let json, bin = null;
  if (u8.length >= 12 && u8[0] === 0x67 && u8[1] === 0x6c && u8[2] === 0x54 && u8[3] === 0x46) {
    const dv = new DataView(u8.buffer, u8.byteOffset, u8.byteLength);
    let o = 12;
    while (o + 8 <= u8.length) {
      const len = dv.getUint32(o, true), type = dv.getUint32(o + 4, true);
      const chunk = u8.subarray(o + 8, o + 8 + len);
      if (type === 0x4e4f534a) json = JSON.parse(new TextDecoder().decode(chunk));
      else if (type === 0x004e4942) bin = chunk;
      o += 8 + len;
    }
  } else json = JSON.parse(new TextDecoder().decode(u8));
  const buffers = (json.buffers || []).map((b, i) => {
    if (b.uri === undefined) return i === 0 ? bin : null;
    const m = /^data:[^;,]*;base64,(.*)$/.exec(b.uri);
    if (m) return Uint8Array.from(atob(m[1]), (c) => c.charCodeAt(0));
    if (!loadUri) throw new Error(`buffers[${i}]: external uri ${b.uri} and no loader`);
    return loadUri(decodeURIComponent(b.uri));
  });
  const view = (i) => {
    const bv = json.bufferViews[i];
    return buffers[bv.buffer].subarray(bv.byteOffset || 0, (bv.byteOffset || 0) + bv.byteLength);
  };
  // Accessor values as a flat array of numbers; null without bufferView.
  const accessor = (i) => {
    const acc = json.accessors[i];
    if (acc.bufferView === undefined) return null;
    const bv = json.bufferViews[acc.bufferView], data = view(acc.bufferView);
    const n = NCOMP[acc.type], size = SIZE[acc.componentType], stride = bv.byteStride || n * size;
    const dv = new DataView(data.buffer, data.byteOffset, data.byteLength);
    const out = new Array(acc.count * n);
    for (let e = 0; e < acc.count; e++) {
      for (let c = 0; c < n; c++) {
        const o = (acc.byteOffset || 0) + e * stride + c * size;
        out[e * n + c] = acc.componentType === 5126 ? dv.getFloat32(o, true)
          : acc.componentType === 5125 ? dv.getUint32(o, true)
            : acc.componentType === 5123 ? dv.getUint16(o, true) : dv.getUint8(o);
      }
    }
    return out;
  };
  return { json, view, accessor };
}

// Section 4: the vertex maps and the derived triangle list of a mesh.
export function meshTriangles(g, mesh, ext) {
  const maps = [], tris = [];
  let offset = 0;
  mesh.primitives.forEach((p, i) => {
    const N = g.json.accessors[p.attributes.POSITION].count;
    const e = ext.primitives[i] || {};
    const map = e.vertexMap !== undefined ? g.accessor(e.vertexMap) : Array.from({ length: N }, (_, j) => offset + j);
    offset += N;
    maps.push(map);
    if (ext.sections.connectivity !== undefined) return;
    const idx = p.indices !== undefined ? g.accessor(p.indices) : Array.from({ length: N }, (_, j) => j);
    for (let t = 0; t + 2 < idx.length; t += 3) {
      const a = map[idx[t]], b = map[idx[t + 1]], c = map[idx[t + 2]];
      if (a !== b && b !== c && c !== a) tris.push(a, b, c);
    }
  });
  return { maps, triangles: ext.sections.connectivity !== undefined ? null : Uint32Array.from(tris) };
}

// Decodes every compressed mesh: [{ mesh, ext, decoder, maps, progressive }], progressive
// holding q after COARSE and after each LEVEL section. Throws MorphpackError.
export function decodeGltfStreams(g) {
  const out = [];
  for (const mesh of g.json.meshes || []) {
    const ext = mesh.extensions && mesh.extensions[EXT];
    if (!ext) continue;
    const sec = ext.sections;
    const { maps, triangles } = meshTriangles(g, mesh, ext);
    const order = [sec.header];
    if (sec.connectivity !== undefined) order.push(sec.connectivity);
    order.push(sec.basis, sec.grouping, sec.coarse, ...sec.levels);
    const decoder = createDecoder(g.view(order[0]), triangles);
    const progressive = [];
    for (const v of order.slice(1)) {
      decoder.addSection(g.view(v));
      if (decoder.sectionsDecoded > decoder.header.sectionCount - decoder.header.levelCount - 1) progressive.push(decoder.quantized());
    }
    out.push({ mesh, ext, decoder, maps, progressive });
  }
  return out;
}

// Section 10's tolerance.
const tolerance = (M) => 2 ** -16 * (1 + M);
const within = (x, y, M) => Math.abs(x - y) <= tolerance(M);
// Section 10's magnitude for weights, per axis: element t of a weight list (3K + 3 per frame, a
// multiple of 3) drives axis t mod 3.
const axisMagnitudes = (w) => w.reduce((m, x, t) => { m[t % 3] = Math.max(m[t % 3], Math.abs(x)); return m; }, [0, 0, 0]);
const f32 = Math.fround;

// The decoded form's scaling (sections 2, 3.5): c, D as float32 (the JSON number rounded to
// nearest float32), e integers. A file without decodedForm is of the earlier form (version 1):
// c = 0, D = 1, e = 0.
export function decodedFormOf(ext) {
  const f = ext.decodedForm;
  if (f === undefined) return { version: 1, c: [0, 0, 0], D: [1, 1, 1], e: [0, 0, 0] };
  return { version: 2, c: f.baseOffset.map(f32), D: f.meanScale.map(f32), e: f.basisExponent.slice() };
}

// The decoded positions p_v(g) in f64 from m, B_k, s and q (section 2, A.1.1): a function of
// (v, g, a). q defaults to the decoder's current q.
export function positionsF64(d, q = d.quantized()) {
  const h = d.header, K = h.basisCount, F = h.frameCount, s = h.step;
  const { mean, basis } = d.basis();
  return (v, g, a) => {
    const j = a * F + g;
    let p = mean[j];
    for (let k = 0; k < K; k++) p += q[v * K + k] * s * basis[k * 3 * F + j];
    return p;
  };
}

// The weights of section 2 in f64: clip frame values for codec frame g (3K + 3 values), and
// the rest weights (codec frame 0).
export function weightsF64(d, form, g) {
  const h = d.header, K = h.basisCount, F = h.frameCount, { mean, basis } = d.basis();
  const out = [];
  for (let k = 0; k < K; k++) for (let a = 0; a < 3; a++) out.push(h.step * (basis[k * 3 * F + a * F + g] - basis[k * 3 * F + a * F]) * 2 ** -form.e[a]);
  for (let a = 0; a < 3; a++) out.push((mean[a * F + g] - mean[a * F] - form.c[a]) / form.D[a]);
  return out;
}

const FEATURES = [[1, 'connectivity'], [2, 'staticTables']];

// Checks a decoded mesh against the rules of section 6 that need the decoded stream: R20
// (rest weights), R22 (min/max), R23 (accessor data), R26 (no sparse), R27 (streamFeatures),
// R29 (derived box, animatedMin/Max). Returns [{ rule, message }] (empty: all hold).
export function meshViolations(g, { mesh, ext, decoder: d, maps }) {
  const bad = [];
  const report = (rule, message) => bad.push({ rule, message });
  const form = decodedFormOf(ext);
  const h = d.header, K = h.basisCount, F = h.frameCount, q = d.quantized();
  const pos = positionsF64(d, q);
  const acc = (i) => g.json.accessors[i];
  const meshIndex = g.json.meshes.indexOf(mesh);

  // R27: streamFeatures names exactly the features whose HEADER flags are set.
  if (ext.streamFeatures !== undefined) {
    const expect = FEATURES.filter(([bit]) => h.flags & bit).map(([, name]) => name);
    const got = ext.streamFeatures;
    const same = Array.isArray(got) && got.length === expect.length && new Set(got).size === got.length && expect.every((x) => got.includes(x));
    if (!same) report('R27', `streamFeatures ${JSON.stringify(got)}, HEADER flags 0x${h.flags.toString(16)} give ${JSON.stringify(expect)}`);
  }

  // R20: the rest weights (3K zeros, then -c_a / D_a); earlier form: zeros, mesh.weights optional.
  const rest = weightsF64(d, form, 0);
  // Section 10's magnitude per axis: the weights t with t mod 3 = a.
  const restM = axisMagnitudes(rest);
  const checkRest = (w, where) => {
    if (!Array.isArray(w) || w.length !== 3 * K + 3) { report('R20', `${where}: ${Array.isArray(w) ? w.length : 'no'} weights, 3K + 3 = ${3 * K + 3}`); return; }
    w.forEach((x, t) => { if (typeof x !== 'number' || !within(x, rest[t], restM[t % 3])) report('R20', `${where}[${t}] ${x}, rest weight ${rest[t]}`); });
  };
  if (mesh.weights !== undefined) checkRest(mesh.weights, 'mesh.weights');
  else if (form.version === 2) report('R20', 'mesh.weights absent');
  (g.json.nodes || []).forEach((n, ni) => { if (n.mesh === meshIndex && n.weights !== undefined) checkRest(n.weights, `nodes[${ni}].weights`); });

  // R26: no accessor of the decoded form is sparse.
  const sparse = (i, where) => { if (i !== undefined && acc(i) && acc(i).sparse !== undefined) report('R26', `${where}: accessor ${i} is sparse`); };

  mesh.primitives.forEach((p, i) => {
    const map = maps[i], where = `primitives[${i}]`;
    sparse(p.attributes.POSITION, `${where} POSITION`);
    (p.targets || []).forEach((t, ti) => sparse(t.POSITION, `${where} targets[${ti}]`));
    if (ext.sections.connectivity !== undefined) sparse(p.indices, `${where} indices`);
    const base = acc(p.attributes.POSITION);
    const hasBounds = (a, name) => {
      const ok = Array.isArray(a.min) && Array.isArray(a.max) && a.min.length === 3 && a.max.length === 3;
      if (!ok) report('R22', `${where} ${name}: no min/max of 3 components`);
      return ok;
    };
    // Base POSITION (section 2): frame 0 + c, in f64; min/max (R22) and data (R23) within the
    // tolerance of section 10, M over all vertices and axes of the primitive.
    const baseValue = (e, a) => pos(map[e], 0, a) + form.c[a];
    let M = 0;
    for (let e = 0; e < map.length; e++) for (let a = 0; a < 3; a++) M = Math.max(M, Math.abs(baseValue(e, a)));
    const baseBounds = hasBounds(base, 'POSITION');
    for (let a = 0; a < 3 && baseBounds; a++) {
      let lo = Infinity, hi = -Infinity;
      for (let e = 0; e < map.length; e++) { lo = Math.min(lo, baseValue(e, a)); hi = Math.max(hi, baseValue(e, a)); }
      if (!within(base.min[a], lo, M) || !within(base.max[a], hi, M)) report('R22', `${where} POSITION min/max[${a}] ${base.min[a]}/${base.max[a]}, decoded ${lo}/${hi}`);
    }
    const baseData = g.accessor(p.attributes.POSITION);
    if (baseData) {
      for (let e = 0; e < map.length; e++) {
        for (let a = 0; a < 3; a++) if (!within(baseData[3 * e + a], baseValue(e, a), M)) report('R23', `${where} POSITION ${e}.${a}: ${baseData[3 * e + a]}, decoded ${baseValue(e, a)}`);
      }
    }
    // Targets: q * 2^e_a and D_a, exact in float32: min/max compared as float32, data exactly
    // (=== equates +0 and -0, "up to the sign of zero").
    if (p.targets.length !== 3 * K + 3) report('R23', `${where}: ${p.targets.length} targets, 3K + 3 = ${3 * K + 3}`);
    const grow = [0, 0, 0];
    p.targets.forEach((t, ti) => {
      const ta = acc(t.POSITION);
      const value = (e, a) => (ti < 3 * K ? (a === ti % 3 ? q[map[e] * K + Math.floor(ti / 3)] * 2 ** form.e[a] : 0) : a === ti - 3 * K ? form.D[a] : 0);
      const bounds = hasBounds(ta, `targets[${ti}]`);
      for (let a = 0; a < 3 && bounds; a++) {
        grow[a] = Math.max(grow[a], Math.abs(ta.min[a]), Math.abs(ta.max[a]));
        let lo = Infinity, hi = -Infinity;
        for (let e = 0; e < map.length; e++) { lo = Math.min(lo, value(e, a)); hi = Math.max(hi, value(e, a)); }
        if (f32(ta.min[a]) !== lo || f32(ta.max[a]) !== hi) report('R22', `${where} targets[${ti}] min/max[${a}] ${ta.min[a]}/${ta.max[a]}, decoded ${lo}/${hi}`);
      }
      const data = g.accessor(t.POSITION);
      if (data) {
        for (let e = 0; e < map.length; e++) {
          for (let a = 0; a < 3; a++) if (data[3 * e + a] !== value(e, a)) report('R23', `${where} targets[${ti}] ${e}.${a}: ${data[3 * e + a]}, decoded ${value(e, a)}`);
        }
      }
    });
    if (ext.sections.connectivity !== undefined) {
      // The indices are the decoded triangle list (section 4); compared when they have data
      // (a file written after decoding), else only their count.
      const ia = acc(p.indices), data = g.accessor(p.indices), tris = d.fullTriangles();
      if (ia.count !== 3 * h.triangleCount) report('R24', `${where} indices: count ${ia.count}, 3T = ${3 * h.triangleCount}`);
      else if (data && data.some((x, e) => x !== tris[e])) report('R23', `${where} indices differ from the decoded triangle list`);
    }
    // R29 (version 2 only): the derived box of 2.1 (base min/max grown on each axis by the
    // largest |min|, |max| of that axis over the targets, from the JSON numbers in f64) contains
    // every decoded position of the primitive in every codec frame; animatedMin/Max bound the
    // same positions, each side within the tolerance of section 10.
    if (form.version !== 2) return;
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    let PM = 0;
    const verts = [...new Set(map)];
    for (let gf = 0; gf < F; gf++) {
      for (const v of verts) {
        for (let a = 0; a < 3; a++) {
          const x = pos(v, gf, a);
          if (x < lo[a]) lo[a] = x;
          if (x > hi[a]) hi[a] = x;
          PM = Math.max(PM, Math.abs(x));
        }
      }
    }
    if (baseBounds) {
      for (let a = 0; a < 3; a++) {
        const dlo = base.min[a] - grow[a], dhi = base.max[a] + grow[a];
        if (lo[a] < dlo || hi[a] > dhi) report('R29', `${where} axis ${a}: decoded positions ${lo[a]} .. ${hi[a]} outside the derived box ${dlo} .. ${dhi}`);
      }
    }
    const pe = ext.primitives[i] || {};
    for (const [name, side] of [['animatedMin', lo], ['animatedMax', hi]]) {
      const box = pe[name];
      if (box === undefined) continue;
      if (!Array.isArray(box) || box.length !== 3) { report('R29', `${where} ${name}: not 3 numbers`); continue; }
      for (let a = 0; a < 3; a++) {
        const x = f32(box[a]);
        if (!within(x, side[a], PM)) report('R29', `${where} ${name}[${a}] ${box[a]}, decoded positions reach ${side[a]} (tolerance ${tolerance(PM)})`);
      }
    }
  });

  // Clip weights (R23): section 2's values, within section 10's tolerance, M over the clip's
  // weights of the same axis.
  for (const [ci, clip] of ext.clips.entries()) {
    const sampler = g.json.animations[clip.animation].samplers[clip.sampler];
    sparse(sampler.output, `clips[${ci}] output`);
    const w = g.accessor(sampler.output);
    if (!w) continue;
    const expect = [];
    for (let jf = 0; jf < clip.frameCount; jf++) expect.push(...weightsF64(d, form, clip.firstFrame + jf));
    const M = axisMagnitudes(expect);
    if (w.length !== expect.length) report('R23', `clips[${ci}]: ${w.length} weights, ${expect.length} expected`);
    else w.forEach((x, e) => { if (!within(x, expect[e], M[e % 3])) report('R23', `clips[${ci}] weight ${e}: ${x}, decoded ${expect[e]}`); });
  }
  return bad;
}

// The decoded-form comparison alone (R20, R22, R23, R24 count), as messages; for the
// measurement scripts.
export function decodedFormMismatches(g, m) {
  return meshViolations(g, m).filter((x) => ['R20', 'R22', 'R23', 'R24'].includes(x.rule)).map((x) => `${x.rule} ${x.message}`);
}

// R28, the fallback marker (section 8.3): fallbackByteOffset an integer from 0 to the buffer's
// byteLength, and every buffer view of that buffer whose bytes reach fallbackByteOffset or
// beyond used only by accessors of the decoded form. Returns [{ rule, message }].
export function bufferViolations(g) {
  const bad = [], json = g.json;
  const decoded = new Set();
  for (const mesh of json.meshes || []) {
    const ext = mesh.extensions && mesh.extensions[EXT];
    if (!ext) continue;
    for (const p of mesh.primitives) {
      decoded.add(p.attributes.POSITION);
      for (const t of p.targets || []) decoded.add(t.POSITION);
      if (ext.sections && ext.sections.connectivity !== undefined && p.indices !== undefined) decoded.add(p.indices);
    }
    for (const clip of ext.clips || []) {
      const a = json.animations && json.animations[clip.animation];
      const s = a && a.samplers[clip.sampler];
      if (s) decoded.add(s.output);
    }
  }
  // Users of each buffer view: [description, isDecodedFormAccessor].
  const users = new Map();
  const use = (view, who, ok) => { if (view === undefined) return; if (!users.has(view)) users.set(view, []); users.get(view).push([who, ok]); };
  (json.accessors || []).forEach((a, i) => {
    use(a.bufferView, `accessors[${i}]`, decoded.has(i));
    if (a.sparse) {
      use(a.sparse.indices && a.sparse.indices.bufferView, `accessors[${i}].sparse.indices`, false);
      use(a.sparse.values && a.sparse.values.bufferView, `accessors[${i}].sparse.values`, false);
    }
  });
  (json.images || []).forEach((im, i) => use(im.bufferView, `images[${i}]`, false));
  (json.meshes || []).forEach((mesh, mi) => {
    const ext = mesh.extensions && mesh.extensions[EXT];
    if (!ext || !ext.sections) return;
    const s = ext.sections;
    for (const [name, v] of [['header', s.header], ['connectivity', s.connectivity], ['basis', s.basis], ['grouping', s.grouping], ['coarse', s.coarse], ...(s.levels || []).map((v, l) => [`levels[${l}]`, v])]) {
      use(v, `meshes[${mi}] sections.${name}`, false);
    }
  });
  (json.buffers || []).forEach((b, bi) => {
    const m = b.extensions && b.extensions[EXT];
    if (!m) return;
    const off = m.fallbackByteOffset;
    if (!Number.isInteger(off) || off < 0 || off > b.byteLength) {
      bad.push({ rule: 'R28', message: `buffers[${bi}] fallbackByteOffset ${off}: not an integer from 0 to byteLength ${b.byteLength}` });
      return;
    }
    (json.bufferViews || []).forEach((bv, vi) => {
      if (bv.buffer !== bi || (bv.byteOffset || 0) + bv.byteLength <= off) return;
      for (const [who, ok] of users.get(vi) || []) {
        if (!ok) bad.push({ rule: 'R28', message: `buffers[${bi}] fallbackByteOffset ${off}: bufferViews[${vi}] (bytes ${bv.byteOffset || 0} .. ${(bv.byteOffset || 0) + bv.byteLength - 1}) is used by ${who}` });
      }
    });
  });
  return bad;
}
