// Reference decoder of the EXT_morph_pca_compression bitstream (spec/bitstream.md).

/** A rejected stream: `rule` is the spec's rule id ('A.3-5', 'A.15-1', ...), `code` the result-code name of A.11. */
export class MorphpackError extends Error {
  readonly rule: string;
  readonly code:
    | 'MPK_ERROR_ARGUMENT' | 'MPK_ERROR_TRUNCATED' | 'MPK_ERROR_MAGIC' | 'MPK_ERROR_VERSION'
    | 'MPK_ERROR_CHECKSUM' | 'MPK_ERROR_CORRUPT' | 'MPK_ERROR_TOPOLOGY' | 'MPK_ERROR_LIMIT'
    | 'MPK_ERROR_TRAILING' | 'MPK_ERROR_ORDER';
}

export const SECTION: { HEADER: 1; BASIS: 2; GROUPING: 3; COARSE: 4; LEVEL: 5; CONNECTIVITY: 6 };

/** CRC-32/ISO-HDLC of A.2.2. */
export function crc32(bytes: Uint8Array): number;

/** The HEADER fields of A.3 (the section with its framing). */
export interface Header {
  versionMajor: number;
  versionMinor: number;
  flags: number;
  vertexCount: number;
  triangleCount: number;
  frameCount: number;
  basisCount: number;
  levelCount: number;
  reserved: number;
  stepBits: number;
  step: number;
  levelVertexCounts: number[];
  /** Flag bit 0 (1.1): the stream carries its triangles (A.15). */
  hasConnectivity: boolean;
  /** Flag bit 1 (1.2): static-table coding (A.16). */
  staticTables: boolean;
  /** 4 + c + n (A.2.1). */
  sectionCount: number;
}

/** Reads and checks a HEADER section (A.2.2, A.3). Throws MorphpackError. */
export function readHeader(section: Uint8Array): Header;

export interface Basis {
  /** step_i and order_i of A.5.1, i = 0 .. K (0 is the mean). */
  steps: number[];
  orders: number[];
  /** Quantized values (A.5.2), (K + 1) x 3F. */
  quantized: Int32Array;
  /** Dequantized mean (3F) and basis (K x 3F), A.5.3. */
  mean: Float32Array;
  basis: Float32Array;
}

export interface Decoder {
  readonly header: Header;
  /** Adds the next section (framing included) in stream order. A section that fails throws and leaves the state unchanged (A.11). */
  addSection(bytes: Uint8Array): void;
  /** Sections accepted, the HEADER included. */
  readonly sectionsDecoded: number;
  readonly levelsDecoded: number;
  readonly complete: boolean;
  /** The full-resolution triangle list (A.9.2, or decoded from CONNECTIVITY, A.15); null until known. */
  fullTriangles(): Uint32Array | null;
  /** Needs BASIS. */
  basis(): Basis;
  /** q of every vertex in the current progressive state (A.8.5), V x K vertex-major. Needs COARSE. */
  quantized(): Int32Array;
  /** The triangles of M_(n - levelsDecoded) (A.8.5). Needs COARSE. */
  triangles(): Uint32Array;
  /** Positions of one frame (A.1.1, evaluated in binary32 as A.13 describes), x y z per vertex. Needs COARSE. */
  positions(frame: number): Float32Array;
}

/**
 * Creates a decoder from the HEADER section and the full-resolution triangle list (3T indices),
 * or null when the HEADER has flag bit 0 (the CONNECTIVITY section then follows the HEADER).
 */
export function createDecoder(header: Uint8Array, triangles?: ArrayLike<number> | null): Decoder;

export interface Container {
  version: number;
  vertexCount: number;
  triangleCount: number;
  /** Version 1: the triangle list; version 2: null. */
  triangles: Uint32Array | null;
  sections: Uint8Array[];
}

/** Splits an .mpk container (A.10-1 .. A.10-7). */
export function parseContainer(bytes: Uint8Array): Container;

/** Decodes a whole .mpk container (A.10); onSection is called after each section i (0 = HEADER). */
export function decodeContainer(bytes: Uint8Array, onSection?: ((decoder: Decoder, index: number) => void) | null): Decoder;
