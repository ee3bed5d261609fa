// Test helpers shared by the js/ tests (Node only: they read files with node:fs).
//
//   ROOT, VECTORS, CONFORMANCE          absolute paths in the repository
//   fnv1a64(typedArray)                 FNV-1a 64 of the bytes, 16 hex digits (the vectors' hashes)
//   readVectors()                       every conformance/vectors/*.json with its files loaded:
//                                       { name, json, mpk, quantized: Int32Array, positions: Float32Array }
//   parseContainer(u8)                  an .mpk container (spec A.10) split into
//                                       { version, vertexCount, triangleCount, triangles: Uint32Array|null,
//                                         sections: Uint8Array[] } (sections[0] is the HEADER)
import { readFileSync, readdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

export const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..', '..');
export const VECTORS = join(ROOT, 'conformance', 'vectors');
export const CONFORMANCE = join(ROOT, 'conformance');

export function fnv1a64(typed) {
  const u8 = new Uint8Array(typed.buffer, typed.byteOffset, typed.byteLength);
  // Two 32-bit halves: BigInt per byte is slow on large arrays.
  let hi = 0xcbf29ce4, lo = 0x84222325;
  for (let i = 0; i < u8.length; i++) {
    lo = (lo ^ u8[i]) >>> 0;
    // (hi:lo) * (2^40 + 0x1b3) mod 2^64: lo * 0x1b3 < 2^41 is exact in a double.
    const p = lo * 0x1b3;
    const carry = Math.floor(p / 4294967296);
    hi = (Math.imul(hi, 0x1b3) + carry + (lo << 8)) >>> 0;
    lo = p >>> 0;
  }
  return hi.toString(16).padStart(8, '0') + lo.toString(16).padStart(8, '0');
}

const u32 = (u8, at) => (u8[at] | (u8[at + 1] << 8) | (u8[at + 2] << 16) | (u8[at + 3] << 24)) >>> 0;

export function parseContainer(u8) {
  const version = u32(u8, 4), vertexCount = u32(u8, 8), triangleCount = u32(u8, 12), count = u32(u8, 16);
  let at = 20;
  const sizes = [];
  for (let i = 0; i < count; i++, at += 4) sizes.push(u32(u8, at));
  let triangles = null;
  if (version === 1) {
    triangles = new Uint32Array(3 * triangleCount);
    for (let i = 0; i < triangles.length; i++, at += 4) triangles[i] = u32(u8, at);
  }
  const sections = [];
  for (const s of sizes) {
    sections.push(u8.subarray(at, at + s));
    at += s;
  }
  return { version, vertexCount, triangleCount, triangles, sections };
}

function bytes(path) {
  const b = readFileSync(path);
  return new Uint8Array(b.buffer, b.byteOffset, b.byteLength);
}

export function readVectors() {
  return readdirSync(VECTORS)
    .filter((f) => f.endsWith('.json'))
    .sort()
    .map((f) => {
      const json = JSON.parse(readFileSync(join(VECTORS, f), 'utf8'));
      const q = bytes(join(VECTORS, json.quantized)).slice();
      const p = bytes(join(VECTORS, json.positions)).slice();
      return {
        name: f.slice(0, -5),
        json,
        mpk: bytes(join(VECTORS, json.stream)),
        quantized: new Int32Array(q.buffer),
        positions: new Float32Array(p.buffer),
      };
    });
}
