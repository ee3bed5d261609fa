// Types of morphpack/three: the GLTFLoader plugin of EXT_morph_pca_compression.
import type { AnimationClip, Group, Mesh, Object3D, SkinnedMesh, WebGLRenderer } from 'three';
import type { GLTFLoaderPlugin, GLTFParser, GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';

export declare const EXTENSION_NAME: 'EXT_morph_pca_compression';

/** Codes of spec/README.md section 6 (conformance/CODES.md) and the loader's own. */
export declare const RULE_CODES: Readonly<{
	EXT_NOT_DECLARED: 'EXT_NOT_DECLARED';
	EXT_REQUIRED_WITHOUT_FALLBACK: 'EXT_REQUIRED_WITHOUT_FALLBACK';
	EXT_PROPERTY_INVALID: 'EXT_PROPERTY_INVALID';
	SECTION_VIEW_INVALID: 'SECTION_VIEW_INVALID';
	SECTION_VIEW_SHARED: 'SECTION_VIEW_SHARED';
	SECTION_COUNT_MISMATCH: 'SECTION_COUNT_MISMATCH';
	HEADER_MISMATCH: 'HEADER_MISMATCH';
	STEP_MISMATCH: 'STEP_MISMATCH';
	PRIMITIVE_COUNT_MISMATCH: 'PRIMITIVE_COUNT_MISMATCH';
	PRIMITIVE_MODE_NOT_TRIANGLES: 'PRIMITIVE_MODE_NOT_TRIANGLES';
	VERTEX_MAP_INVALID: 'VERTEX_MAP_INVALID';
	VERTEX_MAP_OUT_OF_RANGE: 'VERTEX_MAP_OUT_OF_RANGE';
	TRIANGLE_COUNT_MISMATCH: 'TRIANGLE_COUNT_MISMATCH';
	TARGET_LAYOUT_INVALID: 'TARGET_LAYOUT_INVALID';
	CLIP_SAMPLER_INVALID: 'CLIP_SAMPLER_INVALID';
	CLIP_OUTPUT_INVALID: 'CLIP_OUTPUT_INVALID';
	CLIP_RANGE_INVALID: 'CLIP_RANGE_INVALID';
	CLIP_DUPLICATE: 'CLIP_DUPLICATE';
	WEIGHTS_CHANNEL_UNLISTED: 'WEIGHTS_CHANNEL_UNLISTED';
	DEFAULT_WEIGHTS_INVALID: 'DEFAULT_WEIGHTS_INVALID';
	STREAM_INVALID: 'STREAM_INVALID';
	MIN_MAX_MISMATCH: 'MIN_MAX_MISMATCH';
	FALLBACK_MISMATCH: 'FALLBACK_MISMATCH';
	CONNECTIVITY_LAYOUT_INVALID: 'CONNECTIVITY_LAYOUT_INVALID';
	CONNECTIVITY_MISMATCH: 'CONNECTIVITY_MISMATCH';
	DECODED_ACCESSOR_SPARSE: 'DECODED_ACCESSOR_SPARSE';
	/** Also: streamFeatures names a feature the decoder lacks (required form; checked before any section is fetched). */
	STREAM_FEATURES_MISMATCH: 'STREAM_FEATURES_MISMATCH';
	FALLBACK_BUFFER_INVALID: 'FALLBACK_BUFFER_INVALID';
	DERIVED_BOUNDS_INVALID: 'DERIVED_BOUNDS_INVALID';
	DECODED_ACCESSOR_SHARED: 'DECODED_ACCESSOR_SHARED';
	/** Checked with `validate: true` only (a loader need not check it, spec section 11). */
	EXT_UNUSED: 'EXT_UNUSED';
	FILE_INVALID: 'FILE_INVALID';
	GLTF_DATA_INVALID: 'GLTF_DATA_INVALID';
	/** The file requires the extension and the plugin was given no (supported) decoder. */
	DECODER_MISSING: 'DECODER_MISSING';
	/** Progressive loading stopped by options.signal, plugin.dispose() or geometry.dispose(). */
	ABORTED: 'ABORTED';
}>;

export type MorphPCACode = ( typeof RULE_CODES )[ keyof typeof RULE_CODES ];

/** What the loader rejects with: `code` names the rule, `pointer` the JSON field. */
export declare class MorphPCARuleError extends Error {
	readonly code: MorphPCACode;
	readonly pointer: string;
	readonly cause?: unknown;
}

/** The decoder the plugin needs: `MorphpackDecoder` of the package `morphpack`. */
export interface MorphPCADecoderLike {
	readonly supported: boolean;
	readonly ready: Promise<unknown>;
	/**
	 * The bitstream features (spec section 3.1 streamFeatures) it implements; when absent, every
	 * feature of this version: 'connectivity', 'staticTables'.
	 */
	readonly features?: readonly string[];
	readHeader( header: Uint8Array ): object;
	createStream( header: Uint8Array, triangles: Uint32Array | null ): object;
}

/** Dispatched on each mesh (Object3D event 'refine') and given to options.onRefine. */
export interface MorphPCARefineEvent {
	type: 'refine';
	/** LEVEL sections decoded so far (0 after COARSE). */
	levelsRefined: number;
	levelCount: number;
	/** true for the last LEVEL: the full decode. */
	final: boolean;
	/** glTF mesh index. */
	meshIndex: number;
	/** onRefine only: the three.js meshes of that glTF mesh. */
	objects?: Object3D[];
}

export interface GLTFMorphPCACompressionOptions {
	/**
	 * 'morph': three.js GPU morph targets (3K + 3 array-texture layers); 'cpu': positions (and
	 * normals) evaluated on the CPU when the scene's matrices update (before the renderer uploads
	 * attributes); 'auto' (default): 'morph' when 3K + 3 fits
	 * the morph target limit and no normals need recomputing, else 'cpu'. 'shader' (opt-in): the
	 * PCA evaluated in the vertex shader from a float coefficient texture (K / 4 texel fetches per
	 * vertex, 3 ceil(K / 4) + 1 uniform vectors of weights), stored normals; the object's materials
	 * are replaced by patched copies, and getVertexPosition gives frame 0.
	 */
	path?: 'auto' | 'morph' | 'cpu' | 'shader';
	/** The morph target limit of the device; default: from options.renderer, else 256. */
	maxMorphTargets?: number;
	/** A WebGLRenderer whose limits (MAX_ARRAY_TEXTURE_LAYERS, vertex uniforms) set maxMorphTargets. */
	renderer?: WebGLRenderer;
	/**
	 * 'auto' (default) and 'recompute': a primitive with NORMAL gets per-frame normals (its rest
	 * normals turned as the welded smooth normals turn, spec section 9; implies the CPU path);
	 * 'static': the rest normals as stored.
	 */
	normals?: 'auto' | 'recompute' | 'static';
	/**
	 * Where transport takes the rotation of each normal from: 'split' (default), the smooth normals
	 * over the primitive's own triangles (hard edges kept); 'welded', over the codec's welded
	 * vertices (measured worse on hard edges, spec 12.4).
	 */
	normalTopology?: 'split' | 'welded';
	/** Also check R1, R2, R22, R23, R29 and core data (GLB length, accessor ranges). Default false. */
	validate?: boolean;
	/**
	 * Fetch the buffers holding the sections with fetch() and show each mesh after COARSE, refining
	 * with every LEVEL. `true` for a .gltf with an external .bin (resolved against the loader's
	 * path); `{ url }` for a .glb parsed from its first bytes (the BIN chunk is fetched with a range
	 * request from `url`), or as the base URL of a .bin. `fetch` replaces globalThis.fetch.
	 */
	progressive?: boolean | { url?: string; fetch?: typeof fetch };
	/** Aborts progressive loading. */
	signal?: AbortSignal;
	/** Called after COARSE has been refined by each LEVEL (progressive). */
	onRefine?: ( event: MorphPCARefineEvent ) => void;
}

export interface MorphPCAInfo {
	path: 'morph' | 'cpu' | 'shader';
	normals: 'transport' | 'static';
	levelsRefined: number;
	levelCount: number;
	basisCount: number;
	vertexCount: number;
	frameCount: number;
	final: boolean;
	meshIndex: number;
}

export declare class GLTFMorphPCACompression implements GLTFLoaderPlugin {
	constructor( parser: GLTFParser, decoder: MorphPCADecoderLike | null, options?: GLTFMorphPCACompressionOptions );
	readonly name: 'EXT_morph_pca_compression';
	readonly parser: GLTFParser;
	/** true once a decoder is used for this file (false: no compressed mesh, or the fallback is used). */
	readonly active: boolean;
	/** Resolves when every compressed mesh is fully decoded; rejects (code ABORTED) on abort. */
	readonly complete: Promise<void>;
	/** Stops progressive loading. */
	dispose(): void;
	beforeRoot(): Promise<void>;
	afterRoot( result: GLTF ): Promise<void>;
	loadBufferView( index: number ): Promise<ArrayBuffer> | null;
	loadMesh( meshIndex: number ): Promise<Group | Mesh | SkinnedMesh> | null;
	loadAnimation( animationIndex: number ): Promise<AnimationClip> | null;
	/**
	 * Evaluates the CPU-path meshes under root for their current morphTargetInfluences (rendering
	 * does it by itself); returns how many were updated.
	 */
	static update( root: Object3D ): number;
	/** The plugin's state of a mesh, or null for a mesh it does not drive. */
	static getInfo( object: Object3D ): MorphPCAInfo | null;
}

/**
 * The 12-byte header and JSON chunk of a .glb by range requests: parse them with
 * GLTFLoader.parse and options.progressive = { url } to stream the BIN chunk.
 */
export declare function fetchGLBPrefix( url: string, init?: { fetch?: typeof fetch; signal?: AbortSignal } ): Promise<ArrayBuffer>;

/** The morph target limit of a renderer (min of array-texture layers and vertex uniforms - 64). */
export declare function morphTargetLimit( renderer: WebGLRenderer ): number | undefined;

/** Rest normals turned by the rotation of the welded smooth normals (the rule of spec section 9). */
export declare function transportNormals( rest: Float32Array, map: Uint32Array, n0: Float32Array, n1: Float32Array, out: Float32Array ): void;

/** The scaling of the decoded form (spec section 2): offset c, scale D, exponent e, basisScale 2^e per axis. */
export interface MorphPCADecodedForm {
	readonly legacy: boolean;
	readonly offset: readonly number[];
	readonly scale: readonly number[];
	readonly exponent: readonly number[];
	readonly basisScale: readonly number[];
}

/** The clip weights of spec section 2 with the form's scaling (default: the earlier form, c = 0, D = 1, e = 0). */
export declare function clipWeights( mean: Float32Array, basis: Float32Array, K: number, F: number, step: number, first: number, count: number, form?: MorphPCADecodedForm ): Float32Array;

/**
 * The box of codec vertices `vertices` over every frame of the decoded form (mean, basis, q as
 * the decoder gives them, vertex-major q), exact up to f64 rounding, without evaluating every
 * vertex at every frame (pruned by Cauchy-Schwarz bounds of the later basis terms).
 */
export declare function frameBox( mean: Float32Array, basis: Float32Array, q: Float32Array | Int32Array, K: number, F: number, step: number, vertices: Uint32Array ): { min: [ number, number, number ]; max: [ number, number, number ] };

export default GLTFMorphPCACompression;
