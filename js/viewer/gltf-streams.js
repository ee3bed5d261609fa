// Accessor reads and the codec's triangle list (spec section 4) from a parsed glTF: what a
// caller of the wasm decoder needs per compressed mesh (HEADER, sections in stream order,
// triangles). Used by the viewer (its decode timings) and the tests. No three.js.

import { parseContainer, EXTENSION } from './glb-inspect.js';

const COMPONENT = {
  5120: [Int8Array, 1], 5121: [Uint8Array, 1], 5122: [Int16Array, 2], 5123: [Uint16Array, 2],
  5125: [Uint32Array, 4], 5126: [Float32Array, 4],
};
const WIDTH = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT4: 16 };

export function viewBytes(doc, index) {
  const v = doc.json.bufferViews[index];
  if (!v) throw new Error(`bufferView ${index} absent`);
  const buffer = doc.buffers[v.buffer || 0];
  if (!buffer) throw new Error(`bufferView ${index}: buffer ${v.buffer || 0} not loaded`);
  const start = v.byteOffset || 0;
  if (start + v.byteLength > buffer.byteLength) throw new Error(`bufferView ${index} past the end of the buffer`);
  return buffer.subarray(start, start + v.byteLength);
}

/** Loads the buffers of a parsed file: the GLB's BIN chunk, data: URIs, or URIs relative to baseUrl. */
async function loadBuffers(doc, baseUrl) {
  doc.buffers = [];
  for (const [i, b] of (doc.json.buffers || []).entries()) {
    if (b.uri === undefined) doc.buffers.push(i === 0 ? doc.bin : null);
    else {
      const r = await fetch(new URL(b.uri, baseUrl));
      if (!r.ok) throw new Error(`buffer ${i} (${b.uri.slice(0, 60)}): HTTP ${r.status}`);
      doc.buffers.push(new Uint8Array(await r.arrayBuffer()));
    }
  }
}

/** The accessor's elements as a plain array of numbers (SCALAR) or flat components. */
export function readAccessor(doc, index) {
  const a = doc.json.accessors[index];
  if (!a) throw new Error(`accessor ${index} absent`);
  const [Type, size] = COMPONENT[a.componentType] || [];
  if (!Type) throw new Error(`accessor ${index}: componentType ${a.componentType}`);
  const n = WIDTH[a.type];
  const out = new Array(a.count * n).fill(0);
  if (a.bufferView === undefined) return out;
  const bytes = viewBytes(doc, a.bufferView);
  const stride = doc.json.bufferViews[a.bufferView].byteStride || size * n;
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const get = {
    5120: (o) => dv.getInt8(o), 5121: (o) => dv.getUint8(o), 5122: (o) => dv.getInt16(o, true),
    5123: (o) => dv.getUint16(o, true), 5125: (o) => dv.getUint32(o, true), 5126: (o) => dv.getFloat32(o, true),
  }[a.componentType];
  const base = a.byteOffset || 0;
  for (let i = 0; i < a.count; i++) for (let c = 0; c < n; c++) out[i * n + c] = get(base + i * stride + c * size);
  return out;
}

/**
 * The compressed meshes of a .glb with what a decoder needs: { mesh, ext, header, sections
 * (after the HEADER, stream order), triangles (Uint32Array or null with CONNECTIVITY) }.
 */
export async function compressedMeshes(bytes, baseUrl = globalThis.location ? globalThis.location.href : undefined) {
  const doc = parseContainer(bytes);
  await loadBuffers(doc, baseUrl);
  const out = [];
  (doc.json.meshes || []).forEach((mesh, mi) => {
    const ext = mesh.extensions && mesh.extensions[EXTENSION];
    if (!ext) return;
    const s = ext.sections;
    const order = [...(s.connectivity !== undefined ? [s.connectivity] : []), s.basis, s.grouping, s.coarse, ...s.levels];
    let triangles = null;
    if (s.connectivity === undefined) {
      const tri = [];
      let offset = 0;
      mesh.primitives.forEach((p, pi) => {
        const count = doc.json.accessors[p.attributes.POSITION].count;
        const mapIndex = ext.primitives[pi] && ext.primitives[pi].vertexMap;
        const map = mapIndex === undefined ? null : readAccessor(doc, mapIndex);
        const m = (j) => (map ? map[j] : offset + j);
        const idx = p.indices === undefined ? Array.from({ length: count }, (_, i) => i) : readAccessor(doc, p.indices);
        for (let t = 0; t + 2 < idx.length; t += 3) {
          const a = m(idx[t]), b = m(idx[t + 1]), c = m(idx[t + 2]);
          if (a !== b && b !== c && a !== c) tri.push(a, b, c);
        }
        offset += count;
      });
      triangles = Uint32Array.from(tri);
    }
    out.push({ mesh: mi, ext, header: viewBytes(doc, s.header), sections: order.map((i) => viewBytes(doc, i)), triangles });
  });
  return out;
}

export function fnv1a64(u8) {
  let h = 0xcbf29ce484222325n;
  for (let i = 0; i < u8.length; i++) h = ((h ^ BigInt(u8[i])) * 0x100000001b3n) & 0xffffffffffffffffn;
  return h.toString(16).padStart(16, '0');
}

export const bytesOf = (typed) => new Uint8Array(typed.buffer, typed.byteOffset, typed.byteLength);
