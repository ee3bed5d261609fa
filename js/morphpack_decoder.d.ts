// Types of morphpack_decoder.js: the WebAssembly decoder of EXT_morph_pca_compression.

/** Bytes accepted wherever a section or a container is expected. */
export type Bytes = Uint8Array | ArrayBuffer | ArrayBufferView;

/** The HEADER section's fields (spec A.3). */
export interface MorphpackInfo {
  versionMajor: number;
  versionMinor: number;
  /** V: welded vertices the codec works on. */
  vertexCount: number;
  /** T: triangles of the full-resolution mesh. */
  triangleCount: number;
  /** F: frames. */
  frameCount: number;
  /** K: PCA basis vectors. */
  basisCount: number;
  /** n: decimation levels (0 = parallelogram prediction only). */
  levelCount: number;
  /** Quantization step of the PCA coefficients, in position units. */
  coefficientStep: number;
  /** A CONNECTIVITY section carries the triangles (spec A.15): create the stream with null. */
  hasConnectivity: boolean;
  /** BASIS, COARSE and LEVEL use static-table coding (spec A.16). */
  hasStaticTables: boolean;
}

/** The result codes of morphpack.h, plus MPK_ERROR_WORKER (-100) of decodeAsync. */
export declare const MorphpackResult: Readonly<{
  MPK_OK: 0;
  MPK_ERROR_ARGUMENT: -1;
  MPK_ERROR_TRUNCATED: -2;
  MPK_ERROR_MAGIC: -3;
  MPK_ERROR_VERSION: -4;
  MPK_ERROR_CHECKSUM: -5;
  MPK_ERROR_CORRUPT: -6;
  MPK_ERROR_TOPOLOGY: -7;
  MPK_ERROR_LIMIT: -8;
  MPK_ERROR_TRAILING: -9;
  MPK_ERROR_ORDER: -10;
  MPK_ERROR_MEMORY: -11;
  MPK_ERROR_WORKER: -100;
}>;

/**
 * Every failure of the decoder. message = `${section ? section + ': ' : ''}${codeName}: ${detail
 * || the result code's description}`.
 */
export declare class MorphpackError extends Error {
  constructor(code: number, detail?: string, section?: string);
  /** An mpk_result (negative), or -100 (MPK_ERROR_WORKER: the decoding worker stopped). */
  readonly code: number;
  /** 'MPK_ERROR_CORRUPT', ... */
  readonly codeName: string;
  /** mpk_decoder_last_message, or this module's explanation; may be ''. */
  readonly detail: string;
  /** The section being decoded ('HEADER', 'CONNECTIVITY', 'BASIS', 'GROUPING', 'COARSE',
   * 'LEVEL 3', 'container'), when known. */
  readonly section: string | undefined;
}

/** A stream being decoded, section by section, coarse to fine. Not thread-safe. */
export declare class MorphpackStream {
  private constructor();
  readonly info: MorphpackInfo;
  /** Sections added so far, HEADER (and CONNECTIVITY) included. */
  readonly sectionsDone: number;
  /** LEVEL sections decoded so far (0..levelCount). */
  readonly levelsRefined: number;
  /** The name of the section expected next ('BASIS', 'LEVEL 2', ...). */
  readonly nextSection: string;
  /** Adds the next section in spec A.2 order. Throws MorphpackError; a failed section leaves
   * the stream as it was, so a later correct section may still be added. */
  addSection(section: Bytes): this;
  /** Valid after BASIS. mean: 3F floats (x of every frame, then y, then z); basis: K*3F floats,
   * vector k at k*3F in the same layout. */
  getBasis(): { mean: Float32Array; basis: Float32Array };
  /** Valid after COARSE: V*K floats, vertex-major (vertex v at v*K). */
  getCoefficients(): Float32Array;
  /** Valid after COARSE: V*K quantized coefficients, the values every conforming decoder
   * reproduces bit for bit. */
  getQuantized(): Int32Array;
  /** Valid after COARSE: 3V floats, the positions of one frame (0..F-1). */
  getPositions(frame: number): Float32Array;
  /** Valid after COARSE: the triangles (3 indices each) of the current level of detail. */
  getTriangles(): Uint32Array;
  /** The full-resolution triangle list (given to createStream, or decoded from CONNECTIVITY). */
  getIndices(): Uint32Array;
  /** Frees the stream's wasm memory; idempotent. Any other call afterwards throws. */
  dispose(): void;
}

/** The result of decode() and decodeAsync(); every array is a copy the caller owns. */
export interface MorphpackDecoded {
  info: MorphpackInfo;
  sectionsDone: number;
  levelsRefined: number;
  mean: Float32Array;
  basis: Float32Array;
  coefficients: Float32Array;
  quantized: Int32Array;
  indices: Uint32Array;
}

export interface MorphpackDecoderApi {
  /** true when WebAssembly is available. */
  readonly supported: boolean;
  /** Resolves once the wasm is instantiated: the embedded copy (morphpack_decoder_wasm.js,
   * loaded on first access), unless instantiate() was called first. */
  readonly ready: Promise<void>;
  /** Uses a separate morphpack_decoder.wasm instead of the embedded one: a URL (fetched; a
   * file: URL is read from disk in Node), a Response, its bytes or a compiled
   * WebAssembly.Module. Call it before the first `ready`; streams of an earlier instance stop
   * working. */
  instantiate(
    source: string | URL | Response | ArrayBuffer | ArrayBufferView | WebAssembly.Module,
  ): Promise<MorphpackDecoderApi>;
  /** Bytes a stream may need at most (default 2 GiB). A stream whose estimate is above it is
   * refused with MPK_ERROR_LIMIT before anything is allocated; one that would take the live
   * streams together above it, with MPK_ERROR_MEMORY. */
  memoryLimit: number;
  /** The upper bound of the bytes a stream with this header needs (see docs/web.md). */
  estimateMemory(info: MorphpackInfo): number;
  /** The worker script for useWorkers (default: morphpack_worker.js beside this module). */
  workerUrl: string | URL | null;
  /** Reads a HEADER section. Throws MorphpackError. */
  readHeader(header: Bytes): MorphpackInfo;
  /** A stream from its HEADER section and the full-resolution triangle list (null when the
   * HEADER has the connectivity flag). */
  createStream(header: Bytes, triangles?: Uint32Array | ArrayLike<number> | null): MorphpackStream;
  /** Decodes a whole .mpk container (spec A.10). */
  decodeContainer(container: Bytes): MorphpackStream;
  /** One shot: the sections after HEADER, in order (at least through COARSE; fewer LEVEL
   * sections than the stream has give the partial result). */
  decode(header: Bytes, sections: Bytes[], triangles?: Uint32Array | ArrayLike<number> | null): MorphpackDecoded;
  /** Starts n decoding workers (browser module Workers or Node worker_threads); 0 stops them.
   * The promise resolves when they are started. */
  useWorkers(n: number): Promise<void>;
  /** decode() in a worker when useWorkers(n > 0) was called, else on this thread. Rejects with
   * MorphpackError (code -100 when the worker stopped before answering); never hangs. */
  decodeAsync(
    header: Bytes,
    sections: Bytes[],
    triangles?: Uint32Array | ArrayLike<number> | null,
  ): Promise<MorphpackDecoded>;
}

export declare const MorphpackDecoder: MorphpackDecoderApi;
export default MorphpackDecoder;
