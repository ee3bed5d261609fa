// three.js GLTFLoader plugin for EXT_morph_pca_compression (spec/README.md).
//
//   import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
//   import { MorphpackDecoder } from 'morphpack';
//   import { GLTFMorphPCACompression } from 'morphpack/three';
//   const loader = new GLTFLoader();
//   loader.register( ( parser ) => new GLTFMorphPCACompression( parser, MorphpackDecoder ) );
//
// What it does per compressed mesh: decodes the stream (HEADER .. LEVEL 1, spec section 8) and
// supplies the decoded form of spec section 2 to the accessors three.js has already built
// (base POSITION, 3K + 3 morph targets, clip weights), so the meshes, materials, names and clips
// are the ones GLTFLoader makes of the unpacked file. Then, per primitive, one of two paths:
//   'morph': three.js's own GPU morph targets (3K + 3 array-texture layers);
//   'cpu':   no morph targets on the geometry; the positions (and normals) of the current
//            morphTargetInfluences are evaluated on the CPU into the position attribute when the
//            renderer updates the scene's matrices (Object3D.updateMatrixWorld, before it uploads
//            attributes), or by GLTFMorphPCACompression.update(root).
// The mixer drives mesh.morphTargetInfluences in both. Bounds hold every decoded frame: the file's
// animatedMin / animatedMax once the stream is whole, else computed from the decoded frames.
//
// Hooks used: beforeRoot, loadBufferView, loadMesh, loadAnimation, afterRoot (public plugin
// hooks); parser methods used: getDependency, loadMesh, loadAnimation (the defaults, as
// three's own GLTFMeshGpuInstancing calls parser.createNodeMesh).

import { Box3, BufferAttribute, BufferGeometry, DataTexture, FloatType, MeshDepthMaterial, MeshDistanceMaterial, NearestFilter, RGBADepthPacking, RGBAFormat, Sphere, Vector3 } from 'three';
import * as R from './rules.js';
import * as DF from './decoded_form.js';

export { RULE_CODES, MorphPCARuleError, EXTENSION_NAME } from './rules.js';

const NAME = R.EXTENSION_NAME;
const CODES = R.RULE_CODES;

// WebGL2's guaranteed minimum of MAX_ARRAY_TEXTURE_LAYERS (one layer per morph target in three.js).
const WEBGL2_MIN_ARRAY_TEXTURE_LAYERS = 256;
// Vertex uniform vectors a three.js material uses besides morphTargetInfluences[] (one vector
// per float in GLSL ES packing): matrices, morphTargetBaseInfluence, uv transforms, margin.
const UNIFORM_RESERVE = 64;

// The state of every geometry this plugin drives, for update() and the render hook.
const geometryStates = new WeakMap();

function ruleError( code, pointer, message, cause ) {

	return new R.MorphPCARuleError( code, pointer, message, cause );

}

function abortError( reason ) {

	const e = ruleError( CODES.ABORTED, '', 'loading was aborted' + ( reason && reason.message ? ': ' + reason.message : '' ) );
	e.name = 'AbortError';
	return e;

}

/** The morph target limit of a WebGLRenderer (array-texture layers, vertex uniform vectors). */
export function morphTargetLimit( renderer ) {

	if ( ! renderer || typeof renderer.getContext !== 'function' ) return undefined;
	const gl = renderer.getContext();
	if ( ! gl || typeof gl.getParameter !== 'function' ) return undefined;
	const layers = gl.getParameter( gl.MAX_ARRAY_TEXTURE_LAYERS ) || WEBGL2_MIN_ARRAY_TEXTURE_LAYERS;
	const uniforms = renderer.capabilities?.maxVertexUniforms ?? gl.getParameter( gl.MAX_VERTEX_UNIFORM_VECTORS );
	return Math.min( layers, uniforms ? uniforms - UNIFORM_RESERVE : layers );

}

// ---------------------------------------------------------------------------------------------
// Byte sources for progressive loading. A buffer (a .bin, or a .glb's BIN chunk from byte `base`
// of the resource) is fetched with HTTP range requests, one after the other: first every byte
// outside the LEVEL sections (indices, static attributes, times, HEADER .. COARSE), then the
// LEVEL sections coarse to fine, read as they arrive. Each buffer view resolves once its bytes
// are in. A server that ignores Range (status 200) gives the whole resource in one response.

class StreamedBuffer {

	constructor( url, base, length, signal, fetchImpl, deferred, limit = length ) {

		this.url = url;
		this.base = base;
		this.length = length;
		this.signal = signal;
		this.fetch = fetchImpl;
		this.bytes = new Uint8Array( length );
		// [ start, end, filled ] in request order; filled counts bytes in from start.
		// Bytes from `limit` on (the fallback marker, spec section 8.3) are never requested.
		const [ a, b ] = deferred || [ limit, limit ];
		this.segments = [ [ 0, a ], [ b, limit ], [ a, b ] ].filter( ( s ) => s[ 1 ] > s[ 0 ] ).map( ( s ) => ( { start: s[ 0 ], end: s[ 1 ], filled: 0 } ) );
		this.waiting = [];
		this.error = null;
		this.started = false;

	}

	view( offset, length ) {

		if ( ! this.started ) {

			this.started = true;
			this._run();

		}

		return new Promise( ( resolve, reject ) => {

			this.waiting.push( { offset, length, resolve, reject } );
			this._settle();

		} );

	}

	_has( offset, end ) {

		for ( const s of this.segments ) {

			const lo = Math.max( offset, s.start ), hi = Math.min( end, s.end );
			if ( lo < hi && s.start + s.filled < hi ) return false;

		}

		return true;

	}

	_settle() {

		this.waiting = this.waiting.filter( ( w ) => {

			if ( this._has( w.offset, w.offset + w.length ) ) {

				w.resolve( this.bytes.slice( w.offset, w.offset + w.length ).buffer );
				return false;

			}

			if ( this.error ) {

				w.reject( this.error );
				return false;

			}

			return true;

		} );

	}

	async _read( response, segment, skip ) {

		const reader = response.body.getReader();
		try {

			for ( ;; ) {

				const { done, value } = await reader.read();
				if ( done ) break;
				let chunk = value;
				if ( skip > 0 ) {

					const n = Math.min( skip, chunk.length );
					chunk = chunk.subarray( n );
					skip -= n;

				}

				const room = segment.end - segment.start - segment.filled;
				const n = Math.min( chunk.length, room );
				this.bytes.set( chunk.subarray( 0, n ), segment.start + segment.filled );
				segment.filled += n;
				this._settle();
				if ( segment.filled >= segment.end - segment.start ) break;

			}

		} finally {

			reader.cancel().catch( () => {} );

		}

		if ( segment.filled < segment.end - segment.start ) {

			throw new Error( `${this.url}: the response ended after ${segment.filled} of ${segment.end - segment.start} bytes` );

		}

	}

	async _run() {

		try {

			for ( const segment of this.segments ) {

				const from = this.base + segment.start, to = this.base + segment.end - 1;
				const response = await this.fetch( this.url, { headers: { Range: `bytes=${from}-${to}` }, signal: this.signal } );
				if ( ! response.ok ) throw new Error( `${this.url}: HTTP ${response.status}` );
				if ( response.status !== 206 ) {

					// No range support: the whole resource, in order.
					this.segments = [ { start: 0, end: this.length, filled: 0 } ];
					await this._read( response, this.segments[ 0 ], this.base );
					break;

				}

				await this._read( response, segment, 0 );

			}

		} catch ( e ) {

			this.error = this.signal && this.signal.aborted ? abortError( this.signal.reason ) : ruleError( CODES.GLTF_DATA_INVALID, '', e.message, e );

		}

		this._settle();

	}

}

/**
 * The first bytes of a .glb, its 12-byte header and JSON chunk, by two range requests: what
 * GLTFLoader.parse needs to start a progressive load of the BIN chunk (options.progressive.url).
 * Resolves an ArrayBuffer (a GLB of the JSON chunk alone: its header's length is its own).
 */
export async function fetchGLBPrefix( url, { fetch: fetchImpl = globalThis.fetch.bind( globalThis ), signal } = {} ) {

	const get = async ( from, to ) => {

		const r = await fetchImpl( url, { headers: { Range: `bytes=${from}-${to - 1}` }, signal } );
		if ( ! r.ok ) throw new Error( `${url}: HTTP ${r.status}` );
		const b = new Uint8Array( await r.arrayBuffer() );
		// A server without Range support sends everything.
		return r.status === 206 ? b : b.subarray( from, to );

	};

	const head = await get( 0, 20 );
	const dv = new DataView( head.buffer, head.byteOffset, head.byteLength );
	if ( head.length < 20 || dv.getUint32( 0, true ) !== 0x46546C67 || dv.getUint32( 16, true ) !== 0x4E4F534A ) {

		throw ruleError( CODES.FILE_INVALID, '', `${url}: not a .glb with a JSON chunk first` );

	}

	const jsonLength = dv.getUint32( 12, true );
	const out = new Uint8Array( 20 + jsonLength );
	out.set( head );
	out.set( await get( 20, 20 + jsonLength ), 20 );
	// The prefix's own length in the header, which GLTFLoader reads chunks up to.
	new DataView( out.buffer ).setUint32( 8, out.length, true );
	return out.buffer;

}

// ---------------------------------------------------------------------------------------------
// Decoded data of one stream (a snapshot after COARSE or a LEVEL) and what is computed from it.

function evaluateFrame0( mean, basis, q, V, K, F, s, offset = DF.LEGACY_FORM.offset ) {

	// Frame 0's basis values, per axis, contiguous.
	const b0 = new Float64Array( 3 * K );
	for ( let k = 0; k < K; k ++ ) for ( let a = 0; a < 3; a ++ ) b0[ a * K + k ] = basis[ k * 3 * F + a * F ];
	const p = new Float32Array( 3 * V );
	for ( let v = 0; v < V; v ++ ) {

		const o = v * K;
		let x = 0, y = 0, z = 0;
		for ( let k = 0; k < K; k ++ ) {

			const c = q[ o + k ];
			x += c * b0[ k ]; y += c * b0[ K + k ]; z += c * b0[ 2 * K + k ];

		}

		p[ 3 * v ] = mean[ 0 ] + s * x + offset[ 0 ];
		p[ 3 * v + 1 ] = mean[ F ] + s * y + offset[ 1 ];
		p[ 3 * v + 2 ] = mean[ 2 * F ] + s * z + offset[ 2 ];

	}

	return p;

}

// The box of codec vertices `verts` over every frame 0 .. F - 1 of the decoded form (the keyframes:
// between them LINEAR or STEP weights stay in their hull), exact (f64), without evaluating every
// vertex at every frame: per vertex, frame and axis the first HEAD terms of the sum are computed
// and the rest bounded by Cauchy-Schwarz (|q_tail| |B_tail|); only pairs whose bound reaches the
// best value found so far get the next MID - HEAD terms (bounded again) and then the full sum.
// The f64 sums differ from the decoder's f32 positions by rounding only, far inside the tolerance
// the box is widened by.
const BOUND_HEAD = 4;
const BOUND_MID = 16;
const BOUND_BLOCK = 8;

function boundsSetUp( mean, basis, q, K, F, s, verts ) {

	const H = Math.min( BOUND_HEAD, K ), MID = Math.min( BOUND_MID, K ), J = 3 * F, NM = MID - H, NT = K - MID;
	const M = new Float64Array( J ), Bh = new Float64Array( J * BOUND_HEAD ), Bm = new Float64Array( J * Math.max( 1, NM ) ), Bt = new Float64Array( J * Math.max( 1, NT ) );
	const TBh = new Float64Array( J ), TBm = new Float64Array( J );
	let bmax = 0, mmax = 0;
	for ( let g = 0; g < F; g ++ ) for ( let a = 0; a < 3; a ++ ) {

		const j = 3 * g + a;
		M[ j ] = mean[ a * F + g ];
		let t = 0, tm = 0, th = 0;
		for ( let k = K - 1; k >= 0; k -- ) {

			const b = s * basis[ k * J + a * F + g ];
			t += b * b;
			if ( k < H ) Bh[ BOUND_HEAD * j + k ] = b;
			else if ( k < MID ) Bm[ NM * j + k - H ] = b;
			else Bt[ NT * j + k - MID ] = b;
			if ( k === MID ) tm = t;
			if ( k === H ) th = t;

		}

		TBh[ j ] = Math.sqrt( th ); TBm[ j ] = Math.sqrt( tm );
		bmax = Math.max( bmax, Math.sqrt( t ) ); mmax = Math.max( mmax, Math.abs( M[ j ] ) );

	}

	// Per block of BOUND_BLOCK frames and axis: the centre and half-range of the head terms over
	// the block's frames, the range of the mean and the largest tail norm (a bound of the whole
	// block, checked before its frames).
	const NB = Math.ceil( F / BOUND_BLOCK );
	const Bc = new Float64Array( 3 * NB * BOUND_HEAD ), Br = new Float64Array( 3 * NB * BOUND_HEAD );
	const Mhi = new Float64Array( 3 * NB ), Mlo = new Float64Array( 3 * NB ), Tmax = new Float64Array( 3 * NB );
	for ( let bl = 0; bl < NB; bl ++ ) for ( let a = 0; a < 3; a ++ ) {

		const u = 3 * bl + a;
		const g0 = bl * BOUND_BLOCK, g1 = Math.min( F, g0 + BOUND_BLOCK );
		Mhi[ u ] = - Infinity; Mlo[ u ] = Infinity;
		for ( let g = g0; g < g1; g ++ ) {

			const j = 3 * g + a;
			Mhi[ u ] = Math.max( Mhi[ u ], M[ j ] ); Mlo[ u ] = Math.min( Mlo[ u ], M[ j ] ); Tmax[ u ] = Math.max( Tmax[ u ], TBh[ j ] );

		}

		for ( let k = 0; k < BOUND_HEAD; k ++ ) {

			let lo = Infinity, hi = - Infinity;
			for ( let g = g0; g < g1; g ++ ) {

				const b = Bh[ BOUND_HEAD * ( 3 * g + a ) + k ];
				lo = Math.min( lo, b ); hi = Math.max( hi, b );

			}

			Bc[ BOUND_HEAD * u + k ] = 0.5 * ( lo + hi ); Br[ BOUND_HEAD * u + k ] = 0.5 * ( hi - lo );

		}

	}

	const n = verts.length;
	const TQh = new Float64Array( n ), TQm = new Float64Array( n );
	let qmax = 0;
	for ( let i = 0; i < n; i ++ ) {

		const o = verts[ i ] * K;
		let t = 0;
		for ( let k = K - 1; k >= 0; k -- ) {

			t += q[ o + k ] * q[ o + k ];
			if ( k === MID ) TQm[ i ] = Math.sqrt( t );
			if ( k === H ) TQh[ i ] = Math.sqrt( t );

		}

		qmax = Math.max( qmax, Math.sqrt( t ) );

	}

	return { K, F, NB, Bc, Br, Mhi, Mlo, Tmax, J, H, NM, NT, MID, M, Bh, Bm, Bt, TBh, TBm, TQh, TQm, q, verts,
		// Rounding of the f64 sums: a pair is skipped only when its bound is below by more.
		slack: 1e-9 * ( 1 + mmax + qmax * bmax ),
		hi: new Float64Array( 3 ).fill( - Infinity ), lo: new Float64Array( 3 ).fill( Infinity ),
		// Lower bounds of the maxima, upper bounds of the minima (for pruning).
		pHi: new Float64Array( 3 ).fill( - Infinity ), pLo: new Float64Array( 3 ).fill( Infinity ) };

}

function boundsOfVertex( c, i ) {

	const { K, F, NB, Bc, Br, Mhi, Mlo, Tmax, H, MID, NM, NT, M, Bh, Bm, Bt, TBh, TBm, q, pHi, pLo, hi, lo, slack } = c;
	const o = c.verts[ i ] * K;
	const tq = c.TQh[ i ], tm = c.TQm[ i ];
	const q0 = H > 0 ? q[ o ] : 0, q1 = H > 1 ? q[ o + 1 ] : 0, q2 = H > 2 ? q[ o + 2 ] : 0, q3 = H > 3 ? q[ o + 3 ] : 0;
	const a0 = Math.abs( q0 ), a1 = Math.abs( q1 ), a2 = Math.abs( q2 ), a3 = Math.abs( q3 );
	for ( let u = 0; u < 3 * NB; u ++ ) {

		const a = u % 3, bl = ( u - a ) / 3, w = BOUND_HEAD * u;
		const centre = q0 * Bc[ w ] + q1 * Bc[ w + 1 ] + q2 * Bc[ w + 2 ] + q3 * Bc[ w + 3 ];
		const spread = a0 * Br[ w ] + a1 * Br[ w + 1 ] + a2 * Br[ w + 2 ] + a3 * Br[ w + 3 ] + tq * Tmax[ u ] + slack;
		if ( Mhi[ u ] + centre + spread < pHi[ a ] && Mlo[ u ] + centre - spread > pLo[ a ] ) continue;
		const g1 = Math.min( F, ( bl + 1 ) * BOUND_BLOCK );
		for ( let g = bl * BOUND_BLOCK; g < g1; g ++ ) {

			const j = 3 * g + a, e = BOUND_HEAD * j;
			const h = M[ j ] + q0 * Bh[ e ] + q1 * Bh[ e + 1 ] + q2 * Bh[ e + 2 ] + q3 * Bh[ e + 3 ];
			const r = tq * TBh[ j ];
			let ph = pHi[ a ], pl = pLo[ a ];
			if ( h - r > ph ) pHi[ a ] = ph = h - r;
			if ( h + r < pl ) pLo[ a ] = pl = h + r;
			let up = h + r + slack >= ph, dn = h - r - slack <= pl;
			if ( ! up && ! dn ) continue;
			let sum = h;
			for ( let k = 0, m = NM * j, p = o + H; k < NM; k ++ ) sum += q[ p + k ] * Bm[ m + k ];
			const rr = tm * TBm[ j ];
			if ( sum - rr > ph ) pHi[ a ] = ph = sum - rr;
			if ( sum + rr < pl ) pLo[ a ] = pl = sum + rr;
			up = up && sum + rr + slack >= ph;
			dn = dn && sum - rr - slack <= pl;
			if ( ! up && ! dn ) continue;
			for ( let k = 0, m = NT * j, p = o + MID; k < NT; k ++ ) sum += q[ p + k ] * Bt[ m + k ];
			if ( sum > hi[ a ] ) hi[ a ] = sum;
			if ( sum < lo[ a ] ) lo[ a ] = sum;
			if ( sum > pHi[ a ] ) pHi[ a ] = sum;
			if ( sum < pLo[ a ] ) pLo[ a ] = sum;

		}

	}

}

/**
 * The box { min: [x, y, z], max: [x, y, z] } of codec vertices `verts` (indices) over every frame
 * of the decoded form (mean, basis, coefficients q (V*K, vertex-major), step s), exact up to f64
 * rounding.
 */
export function frameBox( mean, basis, q, K, F, s, verts ) {

	const c = boundsSetUp( mean, basis, q, K, F, s, verts );
	// Every 16th vertex first: the box of those is close to the whole one and prunes the rest
	// from the start (a vertex scanned twice changes nothing).
	if ( verts.length > 64 ) for ( let i = 0; i < verts.length; i += 16 ) boundsOfVertex( c, i );
	for ( let i = 0; i < verts.length; i ++ ) boundsOfVertex( c, i );
	return { min: Array.from( c.lo ), max: Array.from( c.hi ) };

}

/**
 * The clip weights of spec section 2 for codec frames first .. first + count - 1, scaled by the
 * form of decoded_form.js (`decodedForm(json)`; the earlier form when omitted).
 */
export function clipWeights( mean, basis, K, F, s, first, count, form = DF.LEGACY_FORM ) {

	return DF.clipWeights( mean, basis, K, F, s, first, count, form );

}

// Area-weighted vertex normals of a triangle list over positions p (3 per vertex), into n.
function accumulateNormals( p, tri, n ) {

	n.fill( 0 );
	for ( let t = 0; t < tri.length; t += 3 ) {

		const a = 3 * tri[ t ], b = 3 * tri[ t + 1 ], c = 3 * tri[ t + 2 ];
		const ux = p[ b ] - p[ a ], uy = p[ b + 1 ] - p[ a + 1 ], uz = p[ b + 2 ] - p[ a + 2 ];
		const vx = p[ c ] - p[ a ], vy = p[ c + 1 ] - p[ a + 1 ], vz = p[ c + 2 ] - p[ a + 2 ];
		const nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
		n[ a ] += nx; n[ a + 1 ] += ny; n[ a + 2 ] += nz;
		n[ b ] += nx; n[ b + 1 ] += ny; n[ b + 2 ] += nz;
		n[ c ] += nx; n[ c + 1 ] += ny; n[ c + 2 ] += nz;

	}

	for ( let i = 0; i < n.length; i += 3 ) {

		const l = Math.hypot( n[ i ], n[ i + 1 ], n[ i + 2 ] );
		if ( l > 0 ) {

			n[ i ] /= l; n[ i + 1 ] /= l; n[ i + 2 ] /= l;

		}

	}

}

/**
 * Normals of one frame by transport (the rule of spec section 9): each glTF vertex's own rest
 * normal `rest` turned by the smallest rotation that takes the smooth normal of its welded codec
 * vertex at frame 0 (`n0`) to the one at this frame (`n1`). Hard edges and authored normals are
 * kept; a rigid motion is followed exactly.
 */
export function transportNormals( rest, map, n0, n1, out ) {

	for ( let i = 0; i < map.length; i ++ ) {

		const c = 3 * map[ i ];
		const ax = n0[ c ], ay = n0[ c + 1 ], az = n0[ c + 2 ];
		const bx = n1[ c ], by = n1[ c + 1 ], bz = n1[ c + 2 ];
		const x = rest[ 3 * i ], y = rest[ 3 * i + 1 ], z = rest[ 3 * i + 2 ];
		const d = ax * bx + ay * by + az * bz;
		if ( ( ax === 0 && ay === 0 && az === 0 ) || ( bx === 0 && by === 0 && bz === 0 ) ) {

			out[ 3 * i ] = x; out[ 3 * i + 1 ] = y; out[ 3 * i + 2 ] = z;
			continue;

		}

		if ( d <= - 0.999 ) {

			// Turned over: the rotation axis is undefined; use the smooth normal itself.
			out[ 3 * i ] = bx; out[ 3 * i + 1 ] = by; out[ 3 * i + 2 ] = bz;
			continue;

		}

		// v = a x b; R x = x d + v x x + v (v . x) / (1 + d)
		const vx = ay * bz - az * by, vy = az * bx - ax * bz, vz = ax * by - ay * bx;
		const f = ( vx * x + vy * y + vz * z ) / ( 1 + d );
		out[ 3 * i ] = x * d + ( vy * z - vz * y ) + vx * f;
		out[ 3 * i + 1 ] = y * d + ( vz * x - vx * z ) + vy * f;
		out[ 3 * i + 2 ] = z * d + ( vx * y - vy * x ) + vz * f;

	}

}

// ---------------------------------------------------------------------------------------------

// The promise, or a rejection with code ABORTED as soon as one of the signals aborts.
function untilAborted( promise, signals ) {

	for ( const s of signals ) if ( s.aborted ) return Promise.reject( abortError( s.reason ) );
	return new Promise( ( resolve, reject ) => {

		const stop = ( e ) => {

			for ( const s of signals ) s.removeEventListener( 'abort', onAbort );
			return e;

		};

		const onAbort = ( e ) => reject( stop( abortError( e.target.reason ) ) );
		for ( const s of signals ) s.addEventListener( 'abort', onAbort );
		promise.then( ( v ) => {

			stop();
			resolve( v );

		}, ( e ) => reject( stop( e ) ) );

	} );

}

/** Per compressed mesh. */
class MeshState {

	constructor( x ) {

		this.x = x;
		this.meshes = new Set(); // three.js objects using this mesh's geometries
		this.prims = []; // PrimitiveState
		this.levelsRefined = 0;
		this.final = false;
		this.weights = null; // Promise of { mean, basis } after BASIS
		this.abort = new AbortController();

	}

}

/** Per primitive: the geometry and the CPU evaluation. */
class PrimitiveState {

	constructor( mesh, index ) {

		this.mesh = mesh; // MeshState
		this.index = index;
		this.geometry = null;
		this.path = 'morph';
		this.map = null; // Uint32Array: glTF vertex -> codec vertex
		this.normals = false;
		this.restNormals = null;
		this.lastInfluences = null;

	}

}

export class GLTFMorphPCACompression {

	/**
	 * @param {GLTFParser} parser
	 * @param {object} decoder MorphpackDecoder (import { MorphpackDecoder } from 'morphpack'), or null
	 * @param {object} [options] see GLTFMorphPCACompression.d.ts
	 */
	constructor( parser, decoder, options = {} ) {

		this.name = NAME;
		this.parser = parser;
		this.decoder = decoder || null;
		this.options = Object.assign( { path: 'auto', normals: 'auto', validate: false, progressive: false }, options );
		this.active = false;
		this.states = new Map(); // mesh index -> MeshState
		this.clipsByAnimation = new Map(); // animation index -> [ { state, clip } ]
		this.decodedViews = new Set(); // buffer views only the decoded-form accessors use
		this.streams = new Map(); // buffer index -> StreamedBuffer (progressive)
		this._abort = new AbortController();
		if ( this.options.signal ) {

			const s = this.options.signal;
			if ( s.aborted ) this._abort.abort( s.reason );
			else s.addEventListener( 'abort', () => this._abort.abort( s.reason ), { once: true } );

		}

		let resolve, reject;
		/** Resolves when every compressed mesh has its last LEVEL (at once, without progressive). */
		this.complete = new Promise( ( a, b ) => {

			resolve = a; reject = b;

		} );
		this.complete.catch( () => {} );
		this._complete = { resolve, reject };

	}

	/** Stops progressive loading (pending refinements reject with code ABORTED). */
	dispose() {

		this._abort.abort( new Error( 'GLTFMorphPCACompression.dispose()' ) );

	}

	get _signal() {

		return this._abort.signal;

	}

	// -----------------------------------------------------------------------------------------
	// Hooks

	async beforeRoot() {

		const parser = this.parser;
		const json = parser.json;
		const meshes = json.meshes || [];
		const indices = [];
		meshes.forEach( ( m, i ) => {

			if ( m && m.extensions && m.extensions[ NAME ] !== undefined ) indices.push( i );

		} );
		const validate = this.options.validate;
		if ( validate ) R.checkUnused( json, indices.length );
		if ( indices.length === 0 ) {

			this._complete.resolve();
			return;

		}

		const required = ( json.extensionsRequired || [] ).includes( NAME );
		const decoder = this.decoder;
		if ( ! decoder || decoder.supported === false ) {

			if ( required ) {

				throw ruleError( CODES.DECODER_MISSING, '/extensionsRequired', 'the file requires the extension; give GLTFMorphPCACompression a decoder (MorphpackDecoder from \'morphpack\')' );

			}

			// Optional: the fallback accessors are loaded as plain glTF.
			this._complete.resolve();
			return;

		}

		await decoder.ready;

		const bufferLength = ( b ) => this._bufferLength( b );
		if ( validate ) R.checkContainer( json, bufferLength( 0 ) );
		const exts = indices.map( ( i ) => R.parseExtension( json, i ) );
		// Spec section 8.1 step 1: streamFeatures, from the JSON alone, before any section is
		// fetched. A name this version does not define is refused; a known feature the decoder
		// lacks (decoder.features, when it lists them) refuses the stream: the fallback is then
		// used, or, with the extension required, the file is refused.
		const supported = Array.isArray( decoder.features ) ? decoder.features : R.STREAM_FEATURES;
		for ( const x of exts ) {

			const lacking = R.checkStreamFeatureNames( x, supported );
			if ( lacking.length === 0 ) continue;
			const message = `the stream needs the bitstream feature${lacking.length > 1 ? 's' : ''} ${lacking.join( ', ' )}, which the decoder lacks`;
			if ( required ) throw ruleError( CODES.STREAM_FEATURES_MISMATCH, `${x.ptr}/streamFeatures`, message + ' (the extension is required: no fallback)' );
			this.unsupported = `${x.ptr}/streamFeatures: ${message}`;
			this._complete.resolve();
			return;

		}

		if ( validate ) R.checkDeclared( json, exts );
		for ( const x of exts ) R.checkSections( json, x, bufferLength );
		if ( validate ) R.checkCoreData( json, bufferLength, new Set( exts.flatMap( ( x ) => x.views ) ) );
		R.checkShared( json, exts );
		// R18 before the per-clip rules: a clip listed twice is reported as such, not as the
		// sampler problems that follow from it.
		R.checkDuplicateClips( exts );
		for ( const x of exts ) {

			R.checkPrimitives( json, x );
			R.checkClips( json, x );
			R.checkNotSparse( json, x );

		}

		for ( const x of exts ) {

			R.checkChannelsAndWeights( json, x );
			if ( validate ) R.checkFallbackDeclared( json, x );

		}

		R.checkDecodedShared( json, exts );

		this.fallbackMarkers = R.checkFallbackMarkers( json, exts );

		this.active = true;
		for ( const x of exts ) {

			const st = new MeshState( x );
			this.states.set( x.mesh, st );
			for ( const clip of x.clips ) {

				if ( ! this.clipsByAnimation.has( clip.animation ) ) this.clipsByAnimation.set( clip.animation, [] );
				this.clipsByAnimation.get( clip.animation ).push( { state: st, clip } );

			}

		}

		// Views that only decoded-form accessors use: their fallback bytes are never read.
		if ( ! validate ) {

			const decoded = new Set();
			for ( const x of exts ) for ( const a of R.decodedAccessors( json, x ) ) decoded.add( a );
			const other = new Set();
			( json.accessors || [] ).forEach( ( acc, i ) => {

				if ( acc.bufferView === undefined ) return;
				( decoded.has( i ) ? this.decodedViews : other ).add( acc.bufferView );
				if ( acc.sparse ) {

					other.add( acc.sparse.indices.bufferView );
					other.add( acc.sparse.values.bufferView );

				}

			} );
			( json.images || [] ).forEach( ( im ) => other.add( im.bufferView ) );
			for ( const v of other ) this.decodedViews.delete( v );

		}

		if ( this.options.progressive ) this._setUpStreams( exts );

		// Decode every stream from now on (in parallel with three's other loads).
		for ( const st of this.states.values() ) this._startDecode( st );
		const finals = [ ...this.states.values() ].map( ( st ) => st.finalPromise );
		Promise.all( finals ).then( () => this._complete.resolve(), ( e ) => this._complete.reject( e ) );

	}

	loadBufferView( index ) {

		if ( ! this.active ) return null;
		const bv = this.parser.json.bufferViews[ index ];
		const stream = this.streams.get( bv.buffer );
		if ( this.decodedViews.has( index ) ) return Promise.resolve( new ArrayBuffer( bv.byteLength ) );
		if ( stream ) return stream.view( bv.byteOffset || 0, bv.byteLength );
		return null;

	}

	loadMesh( meshIndex ) {

		const st = this.active ? this.states.get( meshIndex ) : undefined;
		if ( ! st ) return null;
		return Promise.all( [ this.parser.loadMesh( meshIndex ), st.coarsePromise ] ).then( ( [ object ] ) => {

			this._attach( st, object );
			return object;

		} );

	}

	loadAnimation( animationIndex ) {

		const clips = this.active ? this.clipsByAnimation.get( animationIndex ) : undefined;
		if ( ! clips ) return null;
		const parser = this.parser;
		return Promise.all( clips.map( async ( { state, clip } ) => {

			const [ basis, attribute ] = await Promise.all( [ state.basisPromise, parser.getDependency( 'accessor', clip.output ) ] );
			const x = state.x;
			const w = DF.clipWeights( basis.mean, basis.basis, x.K, x.F, basis.step, clip.firstFrame, clip.frameCount, x.form );
			const array = attribute.array;
			if ( this.options.validate && this.parser.json.accessors[ clip.output ].bufferView !== undefined ) {

				// Section 10: the magnitude is per axis, over the weights t with t mod 3 = a (3K + 3
				// is a multiple of 3, so element i drives axis i mod 3).
				const magnitude = [ 0, 0, 0 ];
				for ( let i = 0; i < w.length; i ++ ) magnitude[ i % 3 ] = Math.max( magnitude[ i % 3 ], Math.abs( w[ i ] ) );
				for ( let i = 0; i < w.length; i ++ ) {

					if ( ! ( Math.abs( array[ i ] - w[ i ] ) <= R.tolerance( magnitude[ i % 3 ] ) ) ) {

						const T = 3 * x.K + 3;
						R.failFallback( clip.output, `clip output accessors[${clip.output}]: frame ${Math.floor( i / T )} weight ${i % T} is ${array[ i ]}, the decoded form is ${w[ i ]}` );

					}

				}

			}

			array.set( w );

		} ) ).then( () => parser.loadAnimation( animationIndex ) );

	}

	async afterRoot( result ) {

		if ( ! this.active ) return;
		// A mesh no node uses was still decoded: its errors reject the load too.
		await Promise.all( [ ...this.states.values() ].map( ( st ) => st.coarsePromise ) );
		// Clones GLTFLoader made for nodes sharing a mesh share its geometry: register them too.
		for ( const scene of result.scenes ) {

			scene.traverse( ( o ) => {

				const ps = o.geometry ? geometryStates.get( o.geometry ) : undefined;
				if ( ! ps ) return;
				ps.mesh.meshes.add( o );
				this._hookObject( ps, o );

			} );

		}

	}

	// -----------------------------------------------------------------------------------------
	// Decoding

	_bufferLength( b ) {

		const def = ( this.parser.json.buffers || [] )[ b ];
		if ( def && def.uri === undefined && b === 0 ) {

			const glb = this.parser.extensions && this.parser.extensions.KHR_binary_glTF;
			if ( glb && glb.body ) return glb.body.byteLength;

		}

		return undefined;

	}

	_setUpStreams( exts ) {

		const json = this.parser.json;
		const opt = this.options.progressive;
		const fetchImpl = ( typeof opt === 'object' && opt.fetch ) || globalThis.fetch.bind( globalThis );
		const buffers = new Set();
		for ( const x of exts ) for ( const v of x.views ) buffers.add( json.bufferViews[ v ].buffer );
		for ( const b of buffers ) {

			const def = json.buffers[ b ];
			let url, start = 0;
			if ( def.uri !== undefined ) {

				if ( def.uri.startsWith( 'data:' ) ) continue; // already in memory
				const path = this.parser.options.path || '';
				const base = ( typeof opt === 'object' && opt.url ) || globalThis.location?.href;
				try {

					url = new URL( def.uri, base ? new URL( path, base ) : new URL( path ) ).href;

				} catch ( e ) {

					url = path + def.uri;

				}

			} else {

				// The GLB's BIN chunk: its bytes start after the 12-byte header, the JSON chunk
				// (8 + its length, the JSON text with its padding) and the BIN chunk's 8 bytes.
				const glb = this.parser.extensions.KHR_binary_glTF;
				if ( typeof opt !== 'object' || ! opt.url || ! glb ) continue;
				url = opt.url;
				const jsonLength = new TextEncoder().encode( glb.content ).length;
				start = 12 + 8 + jsonLength + 8;

			}

			// The LEVEL sections of this buffer come last.
			let lo = Infinity, hi = - Infinity;
			for ( const x of exts ) for ( const v of x.sections.levels ) {

				const bv = json.bufferViews[ v ];
				if ( bv.buffer !== b ) continue;
				lo = Math.min( lo, bv.byteOffset || 0 );
				hi = Math.max( hi, ( bv.byteOffset || 0 ) + bv.byteLength );

			}

			const deferred = lo < hi ? [ lo, hi ] : null;
			// Without validate the fallback data is never read: stop at the buffer's marker.
			const marker = this.options.validate ? undefined : this.fallbackMarkers.get( b );
			const limit = marker !== undefined && marker >= hi ? marker : def.byteLength;
			this.streams.set( b, new StreamedBuffer( url, start, def.byteLength, this._signal, fetchImpl, deferred, limit ) );

		}

	}

	async _sectionBytes( st, i ) {

		const v = st.x.views[ i ];
		const bv = this.parser.json.bufferViews[ v ];
		const pending = this.parser.getDependency( 'bufferView', v );
		// Only streamed bytes can be waited for long enough to abort.
		const buffer = await ( this.streams.size ? untilAborted( pending, [ this._signal, st.abort.signal ] ) : pending );
		if ( buffer.byteLength !== bv.byteLength ) {

			throw ruleError( CODES.SECTION_VIEW_INVALID, `${st.x.ptr}/sections/${st.x.viewNames[ i ]}`, `bufferViews[${v}] has ${buffer.byteLength} of its ${bv.byteLength} bytes` );

		}

		return new Uint8Array( buffer );

	}

	_startDecode( st ) {

		let coarse, basis, final;
		st.coarsePromise = new Promise( ( a, b ) => coarse = { a, b } );
		st.basisPromise = new Promise( ( a, b ) => basis = { a, b } );
		st.finalPromise = new Promise( ( a, b ) => final = { a, b } );
		for ( const p of [ st.coarsePromise, st.basisPromise, st.finalPromise ] ) p.catch( () => {} );
		this._decode( st, coarse, basis ).then( final.a, ( e ) => {

			coarse.b( e );
			basis.b( e );
			final.b( e );

		} );

	}

	async _decode( st, coarse, basisReady ) {

		const parser = this.parser;
		const json = parser.json;
		const x = st.x;
		const decoder = this.decoder;
		const conn = x.sections.connectivity !== undefined;
		const arrayOf = ( a ) => a >= 0 ? parser.getDependency( 'accessor', a ).then( ( attr ) => attr.array ) : null;
		const [ mapArrays, indexArrays ] = await Promise.all( [
			Promise.all( x.prims.map( ( p ) => arrayOf( p.vertexMap ) ) ),
			conn ? [] : Promise.all( x.prims.map( ( p ) => arrayOf( p.indices ) ) ),
		] );
		const { maps, triangles } = R.buildTriangleList( x, mapArrays, indexArrays );
		st.maps = maps;

		const header = await this._sectionBytes( st, 0 );
		const streamError = ( i, e ) => {

			if ( e && e.code === CODES.ABORTED ) return e;
			if ( e instanceof R.MorphPCARuleError ) return e;
			const v = x.views[ i ];
			return ruleError( CODES.STREAM_INVALID, `${x.ptr}/sections/${x.viewNames[ i ]}`, `${x.viewNames[ i ]} section (bufferViews[${v}]): ${e && e.message}`, e );

		};

		let info;
		try {

			info = decoder.readHeader( header );

		} catch ( e ) {

			throw streamError( 0, e );

		}

		R.checkHeader( json, x, info, triangles ? triangles.length / 3 : 0 );
		R.checkStreamFeatures( x, info );
		let stream;
		try {

			stream = decoder.createStream( header, triangles );

		} catch ( e ) {

			throw streamError( 0, e );

		}

		st.info = info;
		const progressive = this.streams.size > 0;
		const coarseIndex = x.views.length - x.n - 1;
		try {

			// Without progressive, every view is in memory: add them all before the first query
			// (the decoder then never computes the predictions of unrefined levels).
			const last = progressive ? coarseIndex : x.views.length - 1;
			const bytes = await Promise.all( x.views.slice( 1, last + 1 ).map( ( v, j ) => this._sectionBytes( st, j + 1 ) ) );
			for ( let i = 1; i <= last; i ++ ) {

				try {

					stream.addSection( bytes[ i - 1 ] );

				} catch ( e ) {

					throw streamError( i, e );

				}

				if ( conn && i === 1 ) {

					st.triangles = stream.getIndices();
					if ( st.triangles.length !== 3 * info.triangleCount ) throw streamError( 1, new Error( `the decoder gives ${st.triangles.length / 3} triangles, the HEADER's T is ${info.triangleCount}` ) );

				}

				if ( x.viewNames[ i ] === 'basis' ) {

					const b = stream.getBasis();
					st.basis = { mean: b.mean, basis: b.basis, step: info.coefficientStep };
					basisReady.a( st.basis );

				}

			}

			if ( ! conn ) st.triangles = triangles;
			st.levelsRefined = progressive ? 0 : x.n;
			this._snapshot( st, stream );
			coarse.a();
			if ( ! progressive ) {

				st.final = true;
				return;

			}

			await st.coarsePromise;
			for ( let i = coarseIndex + 1; i < x.views.length; i ++ ) {

				const b = await this._sectionBytes( st, i );
				try {

					stream.addSection( b );

				} catch ( e ) {

					throw streamError( i, e );

				}

				st.levelsRefined = i - coarseIndex;
				this._snapshot( st, stream );
				st.final = st.levelsRefined === x.n;
				this._refined( st );

			}

		} finally {

			stream.dispose();

		}

	}

	// Coefficients of the stream's current state -> per primitive data (frame 0 positions, bounds).
	_snapshot( st, stream ) {

		const x = st.x;
		const { mean, basis, step } = st.basis;
		const q = stream.getQuantized();
		st.q = new Float32Array( q ); // |q| < 2^24 (A.9): exact in f32
		st.p0 = evaluateFrame0( mean, basis, q, x.V, x.K, x.F, step );
		// The base POSITION of section 2: frame 0 + c (frame 0 itself in the earlier form).
		st.base = x.form.legacy ? st.p0 : evaluateFrame0( mean, basis, q, x.V, x.K, x.F, step, x.form.offset );
		st.codecPositions = null;
		st.codecInfluences = null;
		st.restSmooth = null;
		st.smooth = null;
		for ( const ps of st.prims ) ps.restSplit = null;
		if ( st.prims.length ) for ( const ps of st.prims ) this._fill( ps );

	}

	// -----------------------------------------------------------------------------------------
	// Geometry

	_attach( st, object ) {

		const meshes = object.isMesh ? [ object ] : object.children.filter( ( c ) => c.isMesh );
		const json = this.parser.json;
		const limit = this.options.maxMorphTargets ?? morphTargetLimit( this.options.renderer ) ?? WEBGL2_MIN_ARRAY_TEXTURE_LAYERS;
		const T = 3 * st.x.K + 3;
		meshes.forEach( ( mesh, p ) => {

			const ps = new PrimitiveState( st, p );
			ps.geometry = mesh.geometry;
			ps.map = st.maps[ p ];
			const primDef = json.meshes[ st.x.mesh ].primitives[ p ];
			const hasNormal = mesh.geometry.attributes.normal !== undefined;
			const normals = this.options.normals;
			ps.normals = hasNormal ? normals !== 'static' : normals === 'recompute';
			ps.split = this.options.normalTopology !== 'welded';
			if ( ps.normals && hasNormal && normals === 'auto' && turnsOver( st, ps, mesh.geometry ) ) {

				// The surface turns inside out in places (normals recomputed from positions flip):
				// the stored normals are then the better guess (spec section 9).
				ps.normals = false;

			}

			if ( this.options.validate ) this._validateData( st, ps, primDef, mesh.geometry );
			if ( ps.normals && hasNormal ) ps.restNormals = new Float32Array( mesh.geometry.attributes.normal.array );
			if ( ps.normals && ! hasNormal ) {

				// Asked for: smooth normals over the welded vertices, per frame.
				mesh.geometry.setAttribute( 'normal', new BufferAttribute( new Float32Array( 3 * mesh.geometry.attributes.position.count ), 3 ) );

			}

			const path = this.options.path;
			if ( path === 'morph' || path === 'cpu' || path === 'shader' ) ps.path = path;
			else ps.path = T <= limit && ! ps.normals ? 'morph' : 'cpu';
			if ( ps.path !== 'morph' ) mesh.geometry.morphAttributes = {};
			if ( ps.path === 'shader' ) {

				// The shader evaluates positions only: the stored normals.
				ps.normals = false;
				ps.restNormals = null;
				const S = Math.ceil( st.x.K / 4 );
				const N = ps.map.length;
				const width = Math.max( 1, Math.min( 4096, N * S ) );
				const height = Math.max( 1, Math.ceil( N * S / width ) );
				ps.shader = { S, width, texture: new DataTexture( new Float32Array( 4 * width * height ), width, height, RGBAFormat, FloatType ) };
				ps.shader.texture.minFilter = ps.shader.texture.magFilter = NearestFilter;

			}
			geometryStates.set( mesh.geometry, ps );
			st.prims.push( ps );
			st.meshes.add( mesh );
			this._fill( ps );
			if ( ps.path === 'cpu' ) updatePrimitive( ps, mesh );
			this._hookObject( ps, mesh );
			mesh.geometry.addEventListener( 'dispose', ps.onDispose = ( e ) => {

				if ( e.target !== ps.geometry || ps.swapping || st.final ) return;
				st.abort.abort( new Error( 'the geometry was disposed' ) );
				// Nothing left to stream for: stop the requests.
				if ( [ ...this.states.values() ].every( ( s ) => s.final || s.abort.signal.aborted ) ) this._abort.abort( new Error( 'every geometry was disposed' ) );

			} );

		} );

	}

	_hookObject( ps, object ) {

		if ( ps.path === 'shader' ) return this._hookShader( ps, object );
		if ( ps.path !== 'cpu' || object.updateMatrixWorld.__morphpack ) return;
		// WebGLRenderer uploads changed attributes while it projects the scene, after
		// scene.updateMatrixWorld() and before any onBeforeRender: positions written in
		// onBeforeRender would be drawn one frame late. So the evaluation runs with the matrices.
		const previous = object.updateMatrixWorld;
		const hook = function ( force ) {

			previous.call( this, force );
			const state = geometryStates.get( this.geometry );
			if ( state && state.path === 'cpu' ) updatePrimitive( state, this );

		};
		hook.__morphpack = true;
		object.updateMatrixWorld = hook;

	}

	// The shader path: the object's own copies of its materials, whose vertex shader adds
	// sum_k q_k (w_3k, w_3k+1, w_3k+2) + (w_3K, ..) to the frame-0 position, q from a float
	// texture (4 coefficients a texel), the weights in a uniform array re-ordered per axis.
	_hookShader( ps, object ) {

		if ( object.userData.__morphpackShader === ps ) return;
		const { S, width, texture } = ps.shader;
		const K = ps.mesh.x.K;
		// The weights of section 2 times the targets' scales: q 2^e per basis target, D per mean target.
		const bs = ps.mesh.x.form.basisScale, D = ps.mesh.x.form.scale;
		const weights = new Float32Array( 4 * ( 3 * S + 1 ) );
		const uniforms = { mpCoefficients: { value: texture }, mpWeights: { value: weights } };
		const declarations = `
uniform highp sampler2D mpCoefficients;
uniform vec4 mpWeights[ ${3 * S + 1} ];
vec3 mpOffset() {
	vec3 o = mpWeights[ ${3 * S} ].xyz;
	int base = gl_VertexID * ${S};
	for ( int j = 0; j < ${S}; j ++ ) {
		int t = base + j;
		vec4 c = texelFetch( mpCoefficients, ivec2( t % ${width}, t / ${width} ), 0 );
		o += vec3( dot( c, mpWeights[ j ] ), dot( c, mpWeights[ ${S} + j ] ), dot( c, mpWeights[ ${2 * S} + j ] ) );
	}
	return o;
}
`;
		const patch = ( material ) => {

			const m = material.clone();
			const previous = m.onBeforeCompile;
			m.onBeforeCompile = ( shader, renderer ) => {

				previous.call( m, shader, renderer );
				Object.assign( shader.uniforms, uniforms );
				shader.vertexShader = shader.vertexShader
					.replace( '#include <common>', '#include <common>\n' + declarations )
					.replace( '#include <begin_vertex>', '#include <begin_vertex>\n\ttransformed += mpOffset();' );

			};

			const key = m.customProgramCacheKey.bind( m );
			m.customProgramCacheKey = () => `${key()}|morphpack-pca:${S}:${width}`;
			return m;

		};

		object.material = Array.isArray( object.material ) ? object.material.map( patch ) : patch( object.material );
		object.customDepthMaterial = patch( new MeshDepthMaterial( { depthPacking: RGBADepthPacking } ) );
		object.customDistanceMaterial = patch( new MeshDistanceMaterial() );
		object.userData.__morphpackShader = ps;
		Object.defineProperty( object.userData, '__morphpackShader', { enumerable: false } );
		const previous = object.onBeforeRender;
		object.onBeforeRender = function ( ...args ) {

			const w = this.morphTargetInfluences;
			for ( let k = 0; k < K; k ++ ) {

				const j = 4 * ( k >> 2 ) + ( k & 3 );
				weights[ j ] = w[ 3 * k ] * bs[ 0 ];
				weights[ 4 * S + j ] = w[ 3 * k + 1 ] * bs[ 1 ];
				weights[ 8 * S + j ] = w[ 3 * k + 2 ] * bs[ 2 ];

			}

			weights[ 12 * S ] = w[ 3 * K ] * D[ 0 ]; weights[ 12 * S + 1 ] = w[ 3 * K + 1 ] * D[ 1 ]; weights[ 12 * S + 2 ] = w[ 3 * K + 2 ] * D[ 2 ];
			return previous.apply( this, args );

		};

	}

	// Writes the decoded form (or, on the CPU path, the frame-0 positions) into the geometry.
	_fill( ps ) {

		const st = ps.mesh;
		const x = st.x;
		const K = x.K, T = 3 * K + 3;
		const g = ps.geometry;
		const map = ps.map;
		const N = map.length;
		const q = st.q;
		if ( x.sections.connectivity !== undefined && g.index ) {

			const index = g.index;
			if ( index.array.length === st.triangles.length && index.version === 0 ) {

				index.array.set( st.triangles );
				index.needsUpdate = true;

			}

		}

		const pos = g.attributes.position;
		for ( let i = 0; i < N; i ++ ) {

			const c = 3 * map[ i ];
			pos.array[ 3 * i ] = st.base[ c ];
			pos.array[ 3 * i + 1 ] = st.base[ c + 1 ];
			pos.array[ 3 * i + 2 ] = st.base[ c + 2 ];

		}

		pos.needsUpdate = true;
		if ( ps.path === 'morph' ) {

			const targets = g.morphAttributes.position;
			for ( let t = 0; t < T; t ++ ) {

				const arr = targets[ t ].array;
				const k = Math.floor( t / 3 ), axis = t % 3;
				// The other two axes stay 0 after the first fill (refinements change q only).
				if ( ! ps.filledOnce ) arr.fill( 0 );
				// Section 2: q * 2^e_axis (exact), the mean targets D_axis.
				if ( k < K ) {

					const f = x.form.basisScale[ axis ];
					for ( let i = 0; i < N; i ++ ) arr[ 3 * i + axis ] = q[ map[ i ] * K + k ] * f;

				} else for ( let i = 0; i < N; i ++ ) arr[ 3 * i + axis ] = x.form.scale[ axis ];

				targets[ t ].needsUpdate = true;

			}

		} else if ( ps.path === 'shader' ) {

			const { S, texture } = ps.shader;
			const data = texture.image.data;
			for ( let i = 0; i < N; i ++ ) {

				const o = map[ i ] * K;
				for ( let k = 0; k < K; k ++ ) data[ 4 * S * i + k ] = q[ o + k ];

			}

			texture.needsUpdate = true;

		} else {

			ps.lastInfluences = null;

		}

		this._bounds( ps );
		if ( ps.path === 'morph' && ps.filledOnce ) this._swapGeometry( ps );
		ps.filledOnce = true;

	}

	// The geometry's box and sphere hold every decoded frame. They are computed when first read
	// (three.js reads them for culling at the first render, Box3.setFromObject, raycasting), so
	// that building the scene does not wait for them; the data of this snapshot are kept for it.
	_bounds( ps ) {

		const st = ps.mesh;
		const x = st.x;
		const { mean, basis, step } = st.basis;
		const q = st.q, map = ps.map, final = st.final;
		let result = null;
		ps.computeBounds = () => {

			if ( result ) return result;
			const box = new Box3();
			const sphere = new Sphere();
			// Once the stream is whole, a file of version 2 gives the primitive's box of every
			// decoded frame (animatedMin / animatedMax, spec section 3.3 and R29): no frame is
			// evaluated. A coarser state, or a file without them, evaluates the frames.
			const own = x.primitives[ ps.index ];
			if ( final && own && own.animatedMin && own.animatedMax && map.length ) {

				const lo = own.animatedMin.map( Math.fround ), hi = own.animatedMax.map( Math.fround );
				const e = R.tolerance( Math.max( ...lo.map( Math.abs ), ...hi.map( Math.abs ) ) );
				box.min.set( lo[ 0 ] - e, lo[ 1 ] - e, lo[ 2 ] - e );
				box.max.set( hi[ 0 ] + e, hi[ 1 ] + e, hi[ 2 ] + e );
				box.getCenter( sphere.center );
				sphere.radius = 0.5 * box.getSize( new Vector3() ).length() * ( 1 + 1e-7 );

			} else if ( map.length ) {

				const seen = new Uint8Array( x.V );
				const verts = [];
				for ( let i = 0; i < map.length; i ++ ) if ( ! seen[ map[ i ] ] ) {

					seen[ map[ i ] ] = 1;
					verts.push( map[ i ] );

				}

				const b = frameBox( mean, basis, q, x.K, x.F, step, Uint32Array.from( verts ) );
				const e = R.tolerance( Math.max( ...b.min.map( Math.abs ), ...b.max.map( Math.abs ) ) );
				box.min.set( b.min[ 0 ] - e, b.min[ 1 ] - e, b.min[ 2 ] - e );
				box.max.set( b.max[ 0 ] + e, b.max[ 1 ] + e, b.max[ 2 ] + e );
				// Centred on the box, the radius its half-diagonal: holds the box, so every frame.
				box.getCenter( sphere.center );
				sphere.radius = 0.5 * box.getSize( new Vector3() ).length() * ( 1 + 1e-7 );

			}

			result = { box, sphere };
			return result;

		};

		lazyBounds( ps.geometry, ps.computeBounds );

	}

	// three.js builds a geometry's morph texture once: a refined geometry is a new one.
	_swapGeometry( ps ) {

		const old = ps.geometry;
		const g = new BufferGeometry();
		g.name = old.name;
		g.index = old.index;
		for ( const name in old.attributes ) g.setAttribute( name, old.attributes[ name ] );
		for ( const name in old.morphAttributes ) g.morphAttributes[ name ] = old.morphAttributes[ name ].slice();
		g.morphTargetsRelative = old.morphTargetsRelative;
		for ( const group of old.groups ) g.addGroup( group.start, group.count, group.materialIndex );
		g.drawRange = { ...old.drawRange };
		g.userData = old.userData;
		lazyBounds( g, ps.computeBounds );
		ps.geometry = g;
		geometryStates.set( g, ps );
		g.addEventListener( 'dispose', ps.onDispose );
		for ( const o of ps.mesh.meshes ) if ( o.geometry === old ) o.geometry = g;
		ps.swapping = true;
		old.removeEventListener( 'dispose', ps.onDispose );
		old.dispose();
		ps.swapping = false;

	}

	_refined( st ) {

		const event = { type: 'refine', levelsRefined: st.levelsRefined, levelCount: st.x.n, final: st.final, meshIndex: st.x.mesh };
		for ( const o of st.meshes ) o.dispatchEvent( { ...event, target: undefined } );
		if ( this.options.onRefine ) this.options.onRefine( { ...event, objects: [ ...st.meshes ] } );

	}

	// R22, R23 and R29 on the data three.js loaded from the file (validate mode), before it is
	// replaced: the decoded form of section 2 with the file's decodedForm (targets q 2^e and D).
	_validateData( st, ps, primDef, geometry ) {

		const json = this.parser.json;
		const x = st.x;
		const K = x.K;
		const form = x.form;
		const map = ps.map;
		const N = map.length;
		const lo = [ Infinity, Infinity, Infinity ], hi = [ - Infinity, - Infinity, - Infinity ];
		for ( let i = 0; i < N; i ++ ) for ( let a = 0; a < 3; a ++ ) {

			const v = baseValue( st, map[ i ], a );
			lo[ a ] = Math.min( lo[ a ], v ); hi[ a ] = Math.max( hi[ a ], v );

		}

		const magnitude = Math.max( ...lo.map( Math.abs ), ...hi.map( Math.abs ) );
		const posIndex = primDef.attributes.POSITION;
		if ( N ) R.checkMinMax( json, posIndex, `base POSITION accessors[${posIndex}]`, lo, hi, false, magnitude );
		const targets = primDef.targets;
		for ( let t = 0; t < targets.length; t ++ ) {

			const axis = t % 3;
			const tlo = [ 0, 0, 0 ], thi = [ 0, 0, 0 ];
			if ( N ) {

				let a = Infinity, b = - Infinity;
				for ( let i = 0; i < N; i ++ ) {

					const v = DF.targetValue( st.q, map[ i ] * K, K, t, form );
					a = Math.min( a, v ); b = Math.max( b, v );

				}

				tlo[ axis ] = a; thi[ axis ] = b;
				R.checkMinMax( json, targets[ t ].POSITION, `target ${t} POSITION accessors[${targets[ t ].POSITION}]`, tlo, thi, true, 0 );

			}

		}

		// R29: the box engines derive from min/max, and animatedMin / animatedMax.
		if ( N && ! form.legacy ) {

			const { mean, basis, step } = st.basis;
			const b = frameBox( mean, basis, st.q, K, x.F, step, uniqueVertices( map, x.V ) );
			R.checkDerivedBounds( json, x, ps.index, b.min, b.max );

		}

		// R23: fallback data, where the file has it.
		if ( json.accessors[ posIndex ].bufferView !== undefined ) {

			const arr = geometry.attributes.position.array;
			for ( let i = 0; i < N; i ++ ) for ( let a = 0; a < 3; a ++ ) {

				const want = baseValue( st, map[ i ], a );
				if ( ! ( Math.abs( arr[ 3 * i + a ] - want ) <= R.tolerance( magnitude ) ) ) {

					R.failFallback( posIndex, `base POSITION accessors[${posIndex}]: vertex ${i} axis ${a} is ${arr[ 3 * i + a ]}, the decoded form is ${want}` );

				}

			}

		}

		const morph = geometry.morphAttributes.position || [];
		for ( let t = 0; t < targets.length; t ++ ) {

			const ai = targets[ t ].POSITION;
			if ( json.accessors[ ai ].bufferView === undefined || ! morph[ t ] ) continue;
			const arr = morph[ t ].array;
			const axis = t % 3;
			for ( let i = 0; i < N; i ++ ) for ( let a = 0; a < 3; a ++ ) {

				const want = a !== axis ? 0 : DF.targetValue( st.q, map[ i ] * K, K, t, form );
				if ( Math.fround( arr[ 3 * i + a ] ) !== Math.fround( want ) ) {

					R.failFallback( ai, `target ${t} POSITION accessors[${ai}]: vertex ${i} axis ${a} is ${arr[ 3 * i + a ]}, the decoded form is ${want}` );

				}

			}

		}

	}

	/**
	 * Evaluates the CPU-path meshes under `root` for their current morphTargetInfluences (the
	 * renderer does this itself before drawing; call it to read positions without rendering,
	 * e.g. after mixer.update() for raycasting or in Node). Returns the number of meshes updated.
	 */
	static update( root ) {

		let n = 0;
		root.traverse( ( o ) => {

			const ps = o.geometry ? geometryStates.get( o.geometry ) : undefined;
			if ( ps && ps.path === 'cpu' ) {

				updatePrimitive( ps, o );
				n ++;

			}

		} );
		return n;

	}

	/** The plugin's state of a mesh: { path, levelsRefined, levelCount, basisCount, normals } or null. */
	static getInfo( object ) {

		const ps = object && object.geometry ? geometryStates.get( object.geometry ) : undefined;
		if ( ! ps ) return null;
		const st = ps.mesh;
		return { path: ps.path, normals: ps.normals ? 'transport' : 'static', levelsRefined: st.levelsRefined, levelCount: st.x.n,
			basisCount: st.x.K, vertexCount: st.x.V, frameCount: st.x.F, final: st.final, meshIndex: st.x.mesh };

	}

}

// Whether, at up to 8 sampled frames, more than 1 % of the primitive's vertices have smooth
// normals (over its own triangles) turned by more than 90 degrees from frame 0.
function turnsOver( st, ps, geometry ) {

	const x = st.x, K = x.K, F = x.F, map = ps.map, N = map.length;
	const idx = geometry.index ? geometry.index.array : Uint32Array.from( { length: N }, ( _, i ) => i );
	const { mean, basis, step } = st.basis;
	const p = new Float32Array( 3 * N ), n0 = new Float32Array( 3 * N ), n1 = new Float32Array( 3 * N );
	const frame = ( g ) => {

		const w = clipWeights( mean, basis, K, F, step, g, 1 );
		for ( let i = 0; i < N; i ++ ) {

			const c = map[ i ];
			for ( let a = 0; a < 3; a ++ ) {

				let v = st.p0[ 3 * c + a ] + w[ 3 * K + a ];
				for ( let k = 0; k < K; k ++ ) v += st.q[ c * K + k ] * w[ 3 * k + a ];
				p[ 3 * i + a ] = v;

			}

		}

	};

	frame( 0 );
	accumulateNormals( p, idx, n0 );
	let flipped = 0, total = 0;
	const samples = Math.min( 8, F - 1 );
	for ( let j = 1; j <= samples; j ++ ) {

		frame( Math.round( j * ( F - 1 ) / samples ) );
		accumulateNormals( p, idx, n1 );
		for ( let i = 0; i < 3 * N; i += 3 ) {

			if ( n0[ i ] * n1[ i ] + n0[ i + 1 ] * n1[ i + 1 ] + n0[ i + 2 ] * n1[ i + 2 ] < 0 ) flipped ++;
			total ++;

		}

	}

	return total > 0 && flipped > 0.01 * total;

}

// boundingBox and boundingSphere of a geometry, from compute() when first read; an assignment
// (e.g. by computeBoundingBox) replaces them.
function lazyBounds( geometry, compute ) {

	for ( const [ name, key ] of [ [ 'boundingBox', 'box' ], [ 'boundingSphere', 'sphere' ] ] ) {

		let own;
		Object.defineProperty( geometry, name, {
			configurable: true,
			enumerable: true,
			get: () => own !== undefined ? own : compute()[ key ],
			set: ( v ) => {

				own = v;

			},
		} );

	}

}

// Axis a of the base POSITION of codec vertex c (section 2: frame 0 + c_a), in f64.
function baseValue( st, c, a ) {

	const x = st.x;
	const { mean, basis, step } = st.basis;
	return DF.baseValue( mean, basis, st.q, x.K, x.F, step, c, a, x.form );

}

// The distinct codec vertices of a vertex map, in first-use order.
function uniqueVertices( map, V ) {

	const seen = new Uint8Array( V );
	const verts = [];
	for ( let i = 0; i < map.length; i ++ ) if ( ! seen[ map[ i ] ] ) {

		seen[ map[ i ] ] = 1;
		verts.push( map[ i ] );

	}

	return Uint32Array.from( verts );

}

// The CPU path: positions (and normals) of the object's morphTargetInfluences.
function updatePrimitive( ps, object ) {

	const w = object.morphTargetInfluences;
	const st = ps.mesh;
	const x = st.x;
	const K = x.K, V = x.V, T = 3 * K + 3;
	if ( ! w || w.length < T || ! st.q ) return;
	if ( ps.lastInfluences && ps.lastObject === object ) {

		let same = true;
		for ( let t = 0; t < T && same; t ++ ) same = ps.lastInfluences[ t ] === w[ t ];
		if ( same ) return;

	}

	// Codec positions, shared by the primitives of one mesh for equal influences.
	let cp = st.codecPositions;
	let fresh = false;
	if ( ! cp || ! st.codecInfluences || st.codecInfluences.some( ( v, t ) => v !== w[ t ] ) ) {

		cp = st.codecPositions || ( st.codecPositions = new Float32Array( 3 * V ) );
		st.codecInfluences = Float64Array.from( w.slice( 0, T ) );
		// base + sum of weight * target (section 2): targets q 2^e and D.
		const q = st.q, p0 = st.base, bs = x.form.basisScale, D = x.form.scale;
		const wm0 = w[ 3 * K ] * D[ 0 ], wm1 = w[ 3 * K + 1 ] * D[ 1 ], wm2 = w[ 3 * K + 2 ] * D[ 2 ];
		const wx = new Float64Array( K ), wy = new Float64Array( K ), wz = new Float64Array( K );
		for ( let k = 0; k < K; k ++ ) {

			wx[ k ] = w[ 3 * k ] * bs[ 0 ]; wy[ k ] = w[ 3 * k + 1 ] * bs[ 1 ]; wz[ k ] = w[ 3 * k + 2 ] * bs[ 2 ];

		}

		for ( let v = 0, o = 0; v < V; v ++, o += K ) {

			let sx = 0, sy = 0, sz = 0;
			for ( let k = 0; k < K; k ++ ) {

				const c = q[ o + k ];
				sx += c * wx[ k ]; sy += c * wy[ k ]; sz += c * wz[ k ];

			}

			cp[ 3 * v ] = p0[ 3 * v ] + sx + wm0;
			cp[ 3 * v + 1 ] = p0[ 3 * v + 1 ] + sy + wm1;
			cp[ 3 * v + 2 ] = p0[ 3 * v + 2 ] + sz + wm2;

		}

		fresh = true;

	}

	const g = object.geometry;
	const pos = g.attributes.position;
	const map = ps.map;
	const arr = pos.array;
	for ( let i = 0; i < map.length; i ++ ) {

		const c = 3 * map[ i ];
		arr[ 3 * i ] = cp[ c ]; arr[ 3 * i + 1 ] = cp[ c + 1 ]; arr[ 3 * i + 2 ] = cp[ c + 2 ];

	}

	pos.needsUpdate = true;
	if ( ps.normals && g.attributes.normal && ps.split && ps.restNormals ) {

		// Over the primitive's own triangles (glTF vertices, splits kept).
		const idx = g.index ? g.index.array : ( ps.sequence || ( ps.sequence = Uint32Array.from( { length: map.length * 3 / 3 }, ( _, i ) => i ) ) );
		if ( ! ps.restSplit ) {

			const p0 = new Float32Array( 3 * map.length );
			for ( let i = 0; i < map.length; i ++ ) for ( let a = 0; a < 3; a ++ ) p0[ 3 * i + a ] = st.p0[ 3 * map[ i ] + a ];
			ps.restSplit = new Float32Array( 3 * map.length );
			accumulateNormals( p0, idx, ps.restSplit );
			ps.identity = Uint32Array.from( { length: map.length }, ( _, i ) => i );

		}

		ps.splitNow = ps.splitNow || new Float32Array( 3 * map.length );
		accumulateNormals( arr, idx, ps.splitNow );
		transportNormals( ps.restNormals, ps.identity, ps.restSplit, ps.splitNow, g.attributes.normal.array );
		g.attributes.normal.needsUpdate = true;

	} else if ( ps.normals && g.attributes.normal ) {

		if ( ! st.restSmooth ) {

			st.restSmooth = new Float32Array( 3 * V );
			accumulateNormals( st.p0, st.triangles, st.restSmooth );

		}

		if ( fresh || ! st.smooth ) {

			st.smooth = st.smooth || new Float32Array( 3 * V );
			accumulateNormals( cp, st.triangles, st.smooth );

		}

		const out = g.attributes.normal.array;
		if ( ps.restNormals ) transportNormals( ps.restNormals, map, st.restSmooth, st.smooth, out );
		else for ( let i = 0; i < map.length; i ++ ) {

			const c = 3 * map[ i ];
			out[ 3 * i ] = st.smooth[ c ]; out[ 3 * i + 1 ] = st.smooth[ c + 1 ]; out[ 3 * i + 2 ] = st.smooth[ c + 2 ];

		}

		g.attributes.normal.needsUpdate = true;

	}

	ps.lastInfluences = Float64Array.from( w.slice( 0, T ) );
	ps.lastObject = object;

}

export default GLTFMorphPCACompression;
