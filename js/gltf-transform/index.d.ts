// Types of morphpack/gltf-transform: EXT_morph_pca_compression for glTF-Transform and the
// WebAssembly encoder.
import type { Extension, ExtensionProperty, Transform, ReaderContext, WriterContext, AnimationSampler, Animation, IProperty } from '@gltf-transform/core';

export declare const EXT_MORPH_PCA_COMPRESSION: 'EXT_morph_pca_compression';

/** The options of `morphpack pack`. At most one of targetKG, maxError, basis (+ step). */
export interface MorphpackOptions {
  /** Smallest stream with KG error <= targetKG (default 0.1428). */
  targetKG?: number;
  /** Smallest stream with the largest vertex error <= maxError x the bounding-box diagonal. */
  maxError?: number;
  /** A fixed basis count K (with step, the coefficient step; 0 or absent: from the bounding box). */
  basis?: number;
  step?: number;
  /** At most this many decimation levels (default: the encoder chooses; 0 with fastDecode). */
  levels?: number;
  /** Static-table coding (bitstream 1.2, spec A.16): decodes about twice as fast. */
  fastDecode?: boolean;
  /** Keep the vertex order and plain indices (no CONNECTIVITY section). */
  keepVertexOrder?: boolean;
  /** Also write the decoded form in buffer views (after the sections, with the fallback marker),
   * for loaders without the extension; the extension is then not required. */
  fallback?: boolean;
}

/** A damaged or unsupported file; `field` names the glTF field at fault. */
export declare class MorphpackFileError extends Error {
  constructor(message: string, field?: string);
  readonly field: string | undefined;
}

export interface MorphPCAStreamData {
  /** The extension object as read. */
  json: Record<string, unknown>;
  /** The section bytes in stream order (header, [connectivity], basis, grouping, coarse, levels). */
  sections: Uint8Array[];
  /** Per primitive: glTF vertex -> codec vertex. */
  vertexMaps: Uint32Array[];
  clips: { animation: Animation; sampler: AnimationSampler }[];
  /** A hash of the decoded data as read: a mesh whose hash is unchanged keeps its stream. */
  hash: number;
}

/** What a read kept of a compressed mesh (on the Mesh, under the extension's name). */
export declare class MorphPCAStream extends ExtensionProperty<IProperty & { stream: MorphPCAStreamData | null }> {
  static EXTENSION_NAME: 'EXT_morph_pca_compression';
  getStream(): MorphPCAStreamData | null;
  setStream(stream: MorphPCAStreamData | null): this;
}

/**
 * EXT_morph_pca_compression. Reading needs the dependency 'morphpack.decoder' (MorphpackDecoder of
 * 'morphpack', ready); writing also 'morphpack.encoder' (MorphpackEncoder, ready).
 */
export declare class EXTMorphPCACompression extends Extension {
  static readonly EXTENSION_NAME: 'EXT_morph_pca_compression';
  readonly extensionName: 'EXT_morph_pca_compression';
  setEncoderOptions(options?: MorphpackOptions): this;
  getEncoderOptions(): MorphpackOptions;
  install(key: string, dependency: unknown): this;
  preread(context: ReaderContext): this;
  read(context: ReaderContext): this;
  prewrite(context: WriterContext): this;
  write(context: WriterContext): this;
}

export interface MorphpackEncodeInput {
  /** Frame-major positions: positions[(f * vertexCount + v) * 3 + axis]. */
  positions: Float32Array | ArrayLike<number>;
  vertexCount: number;
  frameCount: number;
  /** 3 indices per triangle. */
  triangles: Uint32Array | ArrayLike<number>;
}

export interface MorphpackEncoderOptions extends Omit<MorphpackOptions, 'keepVertexOrder'> {
  /** Carry the triangles in the stream (CONNECTIVITY, spec A.15); the vertices are renumbered. */
  connectivity?: boolean;
  /** Bytes a container spends per basis vector outside the stream. */
  containerBytesPerBasis?: number;
  /** Weight of each vertex in the error target (spec A.12.8). */
  vertexWeights?: Float64Array | ArrayLike<number>;
}

export type MorphpackSectionKind = 'HEADER' | 'CONNECTIVITY' | 'BASIS' | 'GROUPING' | 'COARSE' | 'LEVEL';

export interface MorphpackEncoded {
  sections: { kind: MorphpackSectionKind; level: number; bytes: Uint8Array }[];
  basisCount: number;
  levelCount: number;
  step: number;
  kgError: number;
  maxError: number;
  bboxDiagonal: number;
  encodeSeconds: number;
  streamBytes: number;
  /** With connectivity: vertexOrder[v] is the stream index of input vertex v (else empty). */
  vertexOrder: Uint32Array;
  /** The triangle list the decoder produces. */
  triangles: Uint32Array;
}

export declare class MorphpackEncodeError extends Error {
  constructor(message: string, status?: string);
  /** 'invalid argument', 'unsupported', 'internal error', ... */
  readonly status: string;
}

export interface MorphpackEncoderApi {
  readonly ready: Promise<void>;
  readonly isReady: boolean;
  /** Throws MorphpackEncodeError. */
  encode(mesh: MorphpackEncodeInput, options?: MorphpackEncoderOptions): MorphpackEncoded;
}

export declare const MorphpackEncoder: MorphpackEncoderApi;

/** Compresses every morph-animated mesh when the document is written (draco()/meshopt() style). */
export declare function morphpack(options?: MorphpackOptions): Transform;
/** Removes the extension: the decoded form is written in ordinary buffer views. */
export declare function unmorphpack(): Transform;
