// gltf.js: the glTF side of the reference decoder (spec/README.md sections 2, 3, 4), for the
// tests and the measurement scripts: parse a .glb/.gltf, decode every EXT_morph_pca_compression
// stream with the triangle list derived as section 4 says, and compare the decoded form
// (section 2) with the accessors' min/max (R22) and data (R23).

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
const within = (x, y, M) => Math.abs(x - y) <= 2 ** -16 * (1 + M);

// Compares the decoded form (section 2) with the file's accessors: min/max of base and target
// POSITION (R22), and the data of accessors with a bufferView (R23): targets exactly, base
// positions and weights within section 10. Returns a list of mismatches (empty: all agree).
export function decodedFormMismatches(g, { mesh, ext, decoder: d, maps }) {
  const bad = [];
  const h = d.header, K = h.basisCount, F = h.frameCount, q = d.quantized();
  const { mean, basis } = d.basis();
  const frame0 = d.positions(0);
  mesh.primitives.forEach((p, i) => {
    const map = maps[i], where = `primitives[${i}]`;
    const base = g.json.accessors[p.attributes.POSITION];
    const hasBounds = (acc, name) => {
      const ok = Array.isArray(acc.min) && Array.isArray(acc.max) && acc.min.length === 3 && acc.max.length === 3;
      if (!ok) bad.push(`${where} ${name}: no min/max of 3 components`);
      return ok;
    };
    let M = 0;
    for (const v of map) for (let a = 0; a < 3; a++) M = Math.max(M, Math.abs(frame0[3 * v + a]));
    for (let a = 0; a < 3 && hasBounds(base, 'POSITION'); a++) {
      let lo = Infinity, hi = -Infinity;
      for (const v of map) { lo = Math.min(lo, frame0[3 * v + a]); hi = Math.max(hi, frame0[3 * v + a]); }
      if (!within(base.min[a], lo, M) || !within(base.max[a], hi, M)) bad.push(`${where} POSITION min/max[${a}] ${base.min[a]}/${base.max[a]}, decoded ${lo}/${hi}`);
    }
    const baseData = g.accessor(p.attributes.POSITION);
    if (baseData) {
      map.forEach((v, e) => {
        for (let a = 0; a < 3; a++) if (!within(baseData[3 * e + a], frame0[3 * v + a], M)) bad.push(`${where} POSITION ${e}.${a}: ${baseData[3 * e + a]}, decoded ${frame0[3 * v + a]}`);
      });
    }
    if (p.targets.length !== 3 * K + 3) bad.push(`${where}: ${p.targets.length} targets, 3K + 3 = ${3 * K + 3}`);
    p.targets.forEach((t, ti) => {
      const acc = g.json.accessors[t.POSITION];
      const value = (e, a) => (ti < 3 * K ? (a === ti % 3 ? q[map[e] * K + Math.floor(ti / 3)] : 0) : a === ti - 3 * K ? 1 : 0);
      for (let a = 0; a < 3 && hasBounds(acc, `targets[${ti}]`); a++) {
        let lo = Infinity, hi = -Infinity;
        for (let e = 0; e < map.length; e++) { lo = Math.min(lo, value(e, a)); hi = Math.max(hi, value(e, a)); }
        if (acc.min[a] !== lo || acc.max[a] !== hi) bad.push(`${where} targets[${ti}] min/max[${a}] ${acc.min[a]}/${acc.max[a]}, decoded ${lo}/${hi}`);
      }
      const data = g.accessor(t.POSITION);
      if (data) {
        for (let e = 0; e < map.length; e++) {
          for (let a = 0; a < 3; a++) if (data[3 * e + a] !== value(e, a)) bad.push(`${where} targets[${ti}] ${e}.${a}: ${data[3 * e + a]}, decoded ${value(e, a)}`);
        }
      }
    });
    if (ext.sections.connectivity !== undefined) {
      // The indices are the decoded triangle list (section 4); compared when they have data
      // (a file written after decoding), else only their count.
      const acc = g.json.accessors[p.indices], data = g.accessor(p.indices), tris = d.fullTriangles();
      if (acc.count !== 3 * h.triangleCount) bad.push(`${where} indices: count ${acc.count}, 3T = ${3 * h.triangleCount}`);
      else if (data && data.some((x, e) => x !== tris[e])) bad.push(`${where} indices differ from the decoded triangle list`);
    }
  });
  for (const [ci, clip] of ext.clips.entries()) {
    const sampler = g.json.animations[clip.animation].samplers[clip.sampler];
    const w = g.accessor(sampler.output);
    if (!w) continue;
    const expect = [];
    for (let jf = 0; jf < clip.frameCount; jf++) {
      const gf = clip.firstFrame + jf;
      for (let k = 0; k < K; k++) for (let a = 0; a < 3; a++) expect.push(h.step * (basis[k * 3 * F + a * F + gf] - basis[k * 3 * F + a * F]));
      for (let a = 0; a < 3; a++) expect.push(mean[a * F + gf] - mean[a * F]);
    }
    const M = expect.reduce((m, x) => Math.max(m, Math.abs(x)), 0);
    if (w.length !== expect.length) bad.push(`clips[${ci}]: ${w.length} weights, ${expect.length} expected`);
    else w.forEach((x, e) => { if (!within(x, expect[e], M)) bad.push(`clips[${ci}] weight ${e}: ${x}, decoded ${expect[e]}`); });
  }
  return bad;
}
