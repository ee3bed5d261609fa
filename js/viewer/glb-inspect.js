// Reads a .glb or .gltf (no three.js needed) and breaks its bytes down per compressed mesh the
// way `morphpack info` does: JSON, the stream's sections (header, connectivity, basis,
// grouping, coarse, each level) and the rest of the file. Used by the viewer and the
// benchmarks; every offset read from the file is range-checked.

export const EXTENSION = 'EXT_morph_pca_compression';

export class GlbFormatError extends Error {
  constructor(message) {
    super(message);
    this.name = 'GlbFormatError';
  }
}

/**
 * Splits a file into { json, bin (Uint8Array|null), jsonBytes, fileBytes, container: 'glb'|'gltf' }.
 * @param {Uint8Array} bytes
 */
export function parseContainer(bytes) {
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (bytes.byteLength >= 12 && dv.getUint32(0, true) === 0x46546c67) {
    const version = dv.getUint32(4, true);
    if (version !== 2) throw new GlbFormatError(`GLB version ${version} (expected 2)`);
    const length = dv.getUint32(8, true);
    if (length > bytes.byteLength) throw new GlbFormatError(`GLB header says ${length} bytes, the file has ${bytes.byteLength} (truncated?)`);
    let offset = 12;
    let json = null, bin = null, jsonBytes = 0, binOffset = -1;
    while (offset + 8 <= length) {
      const chunkLength = dv.getUint32(offset, true);
      const type = dv.getUint32(offset + 4, true);
      const start = offset + 8;
      if (start + chunkLength > length) throw new GlbFormatError(`GLB chunk at byte ${offset} runs past the end of the file`);
      if (type === 0x4e4f534a) {
        const text = new TextDecoder().decode(bytes.subarray(start, start + chunkLength));
        try {
          json = JSON.parse(text);
        } catch (e) {
          throw new GlbFormatError(`GLB JSON chunk: ${e.message}`);
        }
        jsonBytes = chunkLength;
      } else if (type === 0x004e4942 && !bin) {
        bin = bytes.subarray(start, start + chunkLength);
        binOffset = start;
      }
      offset = start + chunkLength;
    }
    if (!json) throw new GlbFormatError('GLB without a JSON chunk');
    return { json, bin, binOffset, jsonBytes, fileBytes: bytes.byteLength, container: 'glb' };
  }
  let json;
  try {
    json = JSON.parse(new TextDecoder().decode(bytes));
  } catch (e) {
    throw new GlbFormatError(`neither a GLB nor glTF JSON: ${e.message}`);
  }
  return { json, bin: null, jsonBytes: bytes.byteLength, fileBytes: bytes.byteLength, container: 'gltf' };
}

function viewOf(json, index, what) {
  const views = json.bufferViews || [];
  if (!Number.isInteger(index) || index < 0 || index >= views.length) throw new GlbFormatError(`${what}: bufferView ${index} out of range (${views.length} views)`);
  const v = views[index];
  return { index, buffer: v.buffer || 0, byteOffset: v.byteOffset || 0, byteLength: v.byteLength };
}

/**
 * Per compressed mesh: { mesh, name, vertexCount, frameCount, basisCount, levelCount,
 * quantizationStep, kgError, maxError, gltfVertices, sections: [{ name, view, byteOffset,
 * byteLength }], bytes: { header, connectivity, basis, grouping, coarse, levels: [], stream } }
 * plus the file totals { fileBytes, jsonBytes, streamBytes, otherBytes }.
 */
export function inspect(bytes) {
  const c = parseContainer(bytes);
  const { json } = c;
  const meshes = [];
  (json.meshes || []).forEach((mesh, mi) => {
    const ext = mesh.extensions && mesh.extensions[EXTENSION];
    if (!ext) return;
    const s = ext.sections || {};
    const sections = [];
    const add = (name, idx) => {
      const v = viewOf(json, idx, `mesh ${mi} sections.${name}`);
      sections.push({ name, view: idx, byteOffset: v.byteOffset, byteLength: v.byteLength, buffer: v.buffer });
    };
    add('header', s.header);
    if (s.connectivity !== undefined) add('connectivity', s.connectivity);
    add('basis', s.basis);
    add('grouping', s.grouping);
    add('coarse', s.coarse);
    (s.levels || []).forEach((idx, i) => add(`level ${(s.levels.length - i)}`, idx));
    const bytesOf = (n) => sections.filter((x) => x.name === n).reduce((a, x) => a + x.byteLength, 0);
    let gltfVertices = 0;
    for (const p of mesh.primitives || []) {
      const a = p.attributes && p.attributes.POSITION;
      if (Number.isInteger(a) && json.accessors && json.accessors[a]) gltfVertices += json.accessors[a].count;
    }
    meshes.push({
      mesh: mi,
      name: mesh.name || `mesh ${mi}`,
      vertexCount: ext.vertexCount,
      frameCount: ext.frameCount,
      basisCount: ext.basisCount,
      levelCount: ext.levelCount,
      quantizationStep: ext.quantizationStep,
      kgError: ext.kgError,
      maxError: ext.maxError,
      gltfVertices,
      primitives: (mesh.primitives || []).length,
      sections,
      bytes: {
        header: bytesOf('header'),
        connectivity: bytesOf('connectivity'),
        basis: bytesOf('basis'),
        grouping: bytesOf('grouping'),
        coarse: bytesOf('coarse'),
        levels: sections.filter((x) => x.name.startsWith('level ')).map((x) => x.byteLength),
        stream: sections.reduce((a, x) => a + x.byteLength, 0),
      },
    });
  });
  const streamBytes = meshes.reduce((a, m) => a + m.bytes.stream, 0);
  return {
    container: c.container,
    fileBytes: c.fileBytes,
    jsonBytes: c.jsonBytes,
    streamBytes,
    otherBytes: c.fileBytes - c.jsonBytes - streamBytes,
    extensionRequired: (json.extensionsRequired || []).includes(EXTENSION),
    extensionsUsed: json.extensionsUsed || [],
    meshes,
    json,
    bin: c.bin,
    binOffset: c.binOffset,
  };
}

/** The byte position in the GLB at which each section of a mesh is complete (for progressive figures). */
export function sectionEnds(report) {
  if (report.container !== 'glb' || report.binOffset < 0) throw new GlbFormatError('section positions need a .glb with a BIN chunk');
  return report.meshes.map((m) => m.sections.map((s) => ({ name: s.name, end: report.binOffset + s.byteOffset + s.byteLength })));
}
