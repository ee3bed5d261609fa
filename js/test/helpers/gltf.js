// glTF reading for the tests of js/ (no dependencies, no node: imports, so a browser test page
// can import it too). Reads what EXT_morph_pca_compression needs: the GLB container or a .gltf
// with data: URIs, buffer views, accessors, and the extension's streams with the codec's triangle
// list derived as spec/README.md section 4 says.
//
//   parseGltf(bytes, { loadUri })     -> { json, buffers: Uint8Array[] }
//       bytes: a .glb or a .gltf (UTF-8 JSON). Buffers: the GLB BIN chunk, data: URIs, or
//       loadUri(uri) -> Uint8Array for other URIs (throws without it).
//   bufferViewBytes(gltf, index)      -> Uint8Array (a view, not a copy)
//   readAccessor(gltf, index)         -> typed array of count * components elements
//                                        (byteStride honoured; throws on sparse accessors)
//   morphStreams(gltf)                -> one entry per mesh with the extension:
//       { mesh, name, ext, header, sections, triangles, vertexMaps, sectionNames }
//       header: Uint8Array; sections: Uint8Array[] after the HEADER in stream order;
//       sectionNames: the names of header + sections ('HEADER', 'CONNECTIVITY', 'BASIS', ...);
//       triangles: Uint32Array (section 4) or null when sections.connectivity is present;
//       vertexMaps: per primitive, Uint32Array glTF vertex -> codec vertex.
//   EXTENSION                         'EXT_morph_pca_compression'

export const EXTENSION = 'EXT_morph_pca_compression';

const GLB_MAGIC = 0x46546c67; // 'glTF'
const CHUNK_JSON = 0x4e4f534a;
const CHUNK_BIN = 0x004e4942;

function base64Bytes(text) {
  const bin = atob(text);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}

export function parseGltf(bytes, { loadUri } = {}) {
  const u8 = bytes instanceof Uint8Array ? bytes : new Uint8Array(bytes.buffer || bytes, bytes.byteOffset || 0, bytes.byteLength);
  const dv = new DataView(u8.buffer, u8.byteOffset, u8.byteLength);
  let json, bin = null;
  if (u8.byteLength >= 12 && dv.getUint32(0, true) === GLB_MAGIC) {
    const length = dv.getUint32(8, true);
    if (length > u8.byteLength) throw new Error(`GLB: length ${length} above the ${u8.byteLength} bytes given`);
    let at = 12;
    while (at + 8 <= length) {
      const size = dv.getUint32(at, true), type = dv.getUint32(at + 4, true);
      const data = u8.subarray(at + 8, at + 8 + size);
      if (data.byteLength !== size) throw new Error(`GLB: chunk at byte ${at} runs past the end`);
      if (type === CHUNK_JSON && json === undefined) json = JSON.parse(new TextDecoder().decode(data));
      else if (type === CHUNK_BIN && bin === null) bin = data;
      at += 8 + ((size + 3) & ~3);
    }
    if (json === undefined) throw new Error('GLB: no JSON chunk');
  } else {
    json = JSON.parse(new TextDecoder().decode(u8));
  }
  const buffers = (json.buffers || []).map((b, i) => {
    let data;
    if (b.uri === undefined) {
      if (i !== 0 || !bin) throw new Error(`buffers[${i}]: no uri and no GLB BIN chunk`);
      data = bin;
    } else if (b.uri.startsWith('data:')) {
      const comma = b.uri.indexOf(',');
      if (!/;base64$/.test(b.uri.slice(0, comma))) throw new Error(`buffers[${i}]: data URI not base64`);
      data = base64Bytes(b.uri.slice(comma + 1));
    } else if (loadUri) {
      data = loadUri(b.uri);
    } else {
      throw new Error(`buffers[${i}]: external uri ${b.uri} and no loadUri given`);
    }
    if (data.byteLength < b.byteLength) throw new Error(`buffers[${i}]: ${data.byteLength} bytes, declares ${b.byteLength}`);
    return data;
  });
  return { json, buffers };
}

export function bufferViewBytes(gltf, index) {
  const v = gltf.json.bufferViews[index];
  if (!v) throw new Error(`bufferViews[${index}] does not exist`);
  const buf = gltf.buffers[v.buffer];
  const start = v.byteOffset || 0;
  if (start + v.byteLength > buf.byteLength) throw new Error(`bufferViews[${index}] runs past its buffer`);
  return buf.subarray(start, start + v.byteLength);
}

const COMPONENTS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };
const TYPES = {
  5120: Int8Array, 5121: Uint8Array, 5122: Int16Array, 5123: Uint16Array, 5125: Uint32Array, 5126: Float32Array,
};

export function readAccessor(gltf, index) {
  const a = gltf.json.accessors[index];
  if (!a) throw new Error(`accessors[${index}] does not exist`);
  if (a.sparse) throw new Error(`accessors[${index}]: sparse accessors are not read by this helper`);
  const Type = TYPES[a.componentType], n = COMPONENTS[a.type];
  const out = new Type(a.count * n);
  if (a.bufferView === undefined) return out; // zeros, as core glTF says
  const view = gltf.json.bufferViews[a.bufferView];
  const bytes = bufferViewBytes(gltf, a.bufferView);
  const size = Type.BYTES_PER_ELEMENT;
  const stride = view.byteStride || n * size;
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const get = {
    5120: (o) => dv.getInt8(o), 5121: (o) => dv.getUint8(o), 5122: (o) => dv.getInt16(o, true),
    5123: (o) => dv.getUint16(o, true), 5125: (o) => dv.getUint32(o, true), 5126: (o) => dv.getFloat32(o, true),
  }[a.componentType];
  const base = a.byteOffset || 0;
  for (let i = 0; i < a.count; i++) {
    for (let c = 0; c < n; c++) out[i * n + c] = get(base + i * stride + c * size);
  }
  return out;
}

function positionCount(gltf, prim) {
  return gltf.json.accessors[prim.attributes.POSITION].count;
}

export function morphStreams(gltf) {
  const out = [];
  (gltf.json.meshes || []).forEach((mesh, m) => {
    const ext = mesh.extensions && mesh.extensions[EXTENSION];
    if (!ext) return;
    const s = ext.sections;
    const names = ['HEADER'];
    const views = [s.header];
    if (s.connectivity !== undefined) {
      views.push(s.connectivity);
      names.push('CONNECTIVITY');
    }
    views.push(s.basis, s.grouping, s.coarse, ...(s.levels || []));
    names.push('BASIS', 'GROUPING', 'COARSE', ...(s.levels || []).map((_, i) => `LEVEL ${ext.levelCount - i}`));
    const bytes = views.map((v) => bufferViewBytes(gltf, v));
    // Vertex maps (section 3.3, 4): the vertexMap accessor or the concatenation map.
    let offset = 0;
    const vertexMaps = mesh.primitives.map((prim, i) => {
      const n = positionCount(gltf, prim);
      const e = (ext.primitives && ext.primitives[i]) || {};
      let map;
      if (e.vertexMap !== undefined) {
        map = Uint32Array.from(readAccessor(gltf, e.vertexMap));
      } else {
        map = new Uint32Array(n);
        for (let j = 0; j < n; j++) map[j] = offset + j;
      }
      offset += n;
      return map;
    });
    let triangles = null;
    if (s.connectivity === undefined) {
      const list = [];
      mesh.primitives.forEach((prim, i) => {
        const map = vertexMaps[i];
        const idx = prim.indices !== undefined ? readAccessor(gltf, prim.indices) : null;
        const count = idx ? idx.length : map.length;
        for (let t = 0; t + 2 < count; t += 3) {
          const a = map[idx ? idx[t] : t], b = map[idx ? idx[t + 1] : t + 1], c = map[idx ? idx[t + 2] : t + 2];
          if (a === b || b === c || a === c) continue; // welded to a degenerate triangle
          list.push(a, b, c);
        }
      });
      triangles = Uint32Array.from(list);
    }
    out.push({
      mesh: m,
      name: mesh.name,
      ext,
      header: bytes[0],
      sections: bytes.slice(1),
      sectionNames: names,
      triangles,
      vertexMaps,
    });
  });
  return out;
}
