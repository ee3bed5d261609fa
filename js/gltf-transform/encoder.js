// The morphpack encoder for Node and the web: morphpack::Encode of lib/ built to WebAssembly
// (scripts/build-wasm-encoder.sh), driven through the flat C API of lib/wasm/encoder_api.cpp.
//
//   import { MorphpackEncoder } from 'morphpack/gltf-transform';
//   await MorphpackEncoder.ready;
//   const r = MorphpackEncoder.encode({ positions, vertexCount, frameCount, triangles }, { targetKG: 0.1428 });
//   r.sections -> [{ kind: 'HEADER', level: 0, bytes: Uint8Array }, ...], r.basisCount, r.kgError ...
//
// The encoder is single-threaded and synchronous (a glTF-Transform write() is synchronous).
// The module's only imports are the WASI clock (the encoder measures its own time) and the
// stdio calls of wasi-libc, which are given here: nothing is written anywhere.

import wasmBase64 from './morphpack_encoder_wasm.js';

const SECTION_NAMES = { 1: 'HEADER', 2: 'BASIS', 3: 'GROUPING', 4: 'COARSE', 5: 'LEVEL', 6: 'CONNECTIVITY' };
// StatusCode of lib/include/morphpack/types.hpp.
const STATUS_NAMES = ['ok', 'invalid argument', 'i/o error', 'parse error', 'unsupported', 'corrupt', 'internal error'];
// The option and statistic slots of lib/wasm/encoder_api.cpp, in its order.
const OPTION_COUNT = 9;
const STAT_COUNT = 8;

/** An error of the encoder (bad input or options, or the module ran out of memory). */
export class MorphpackEncodeError extends Error {

	constructor( message, status = 'internal error' ) {

		super( message );
		this.name = 'MorphpackEncodeError';
		this.status = status;

	}

}

let wasm = null; // { module, exports }
let readyPromise = null;

function base64ToBytes( text ) {

	if ( typeof Buffer === 'function' ) {

		const b = Buffer.from( text, 'base64' );
		return new Uint8Array( b.buffer, b.byteOffset, b.byteLength );

	}

	const bin = atob( text );
	const out = new Uint8Array( bin.length );
	for ( let i = 0; i < bin.length; i ++ ) out[ i ] = bin.charCodeAt( i );
	return out;

}

function imports( getMemory ) {

	const now = typeof performance !== 'undefined' ? () => performance.now() : () => Date.now();
	const ERRNO_BADF = 8, ERRNO_SPIPE = 70;
	return {
		wasi_snapshot_preview1: {
			// clock_time_get(id, precision, *timestamp): nanoseconds, monotonic for every clock.
			clock_time_get( _id, _precision, out ) {

				new DataView( getMemory().buffer ).setBigUint64( out, BigInt( Math.round( now() * 1e6 ) ), true );
				return 0;

			},
			// Output of wasi-libc (abort messages): accepted and dropped.
			fd_write( _fd, iovs, count, written ) {

				const dv = new DataView( getMemory().buffer );
				let n = 0;
				for ( let i = 0; i < count; i ++ ) n += dv.getUint32( iovs + i * 8 + 4, true );
				dv.setUint32( written, n, true );
				return 0;

			},
			fd_close() {

				return ERRNO_BADF;

			},
			fd_seek() {

				return ERRNO_SPIPE;

			},
		},
	};

}

function instantiate( module ) {

	let memory = null;
	const instance = new WebAssembly.Instance( module, imports( () => memory ) );
	memory = instance.exports.memory;
	instance.exports._initialize();
	if ( instance.exports.mpk_encode_option_count() !== OPTION_COUNT || instance.exports.mpk_encode_stat_count() !== STAT_COUNT ) {

		throw new Error( 'morphpack: the encoder wasm does not match encoder.js (rebuild with scripts/build-wasm-encoder.sh)' );

	}

	return { module, exports: instance.exports };

}

function exportsOrThrow() {

	if ( ! wasm ) throw new Error( 'morphpack: the encoder is not ready; await MorphpackEncoder.ready first' );
	return wasm.exports;

}

function readCString( x, p ) {

	const heap = new Uint8Array( x.memory.buffer );
	let end = p;
	while ( heap[ end ] !== 0 ) end ++;
	return new TextDecoder().decode( heap.subarray( p, end ) );

}

/**
 * The options of `morphpack pack` (gltf-tools/cli.cpp), as numbers for the C API:
 *   targetKG (default 0.1428) | maxError | basis (+ step): the rate control, one at most;
 *   levels: decimation levels, at most this many (default: the encoder chooses; 0 with fastDecode);
 *   fastDecode: static-table coding (bitstream 1.2, spec A.16);
 *   connectivity: the triangles in the stream (spec A.15);
 *   containerBytesPerBasis: bytes outside the stream per basis vector.
 */
export function encoderOptionArray( options = {} ) {

	const o = new Float64Array( OPTION_COUNT );
	const modes = [ options.targetKG !== undefined, options.maxError !== undefined, options.basis !== undefined || options.step !== undefined ].filter( Boolean ).length;
	if ( modes > 1 ) throw new MorphpackEncodeError( 'options: targetKG, maxError and basis/step exclude each other', 'invalid argument' );
	const positive = ( name ) => {

		const v = options[ name ];
		if ( typeof v !== 'number' || ! ( v > 0 ) || ! Number.isFinite( v ) ) throw new MorphpackEncodeError( `options.${name}: needs a positive number, got ${v}`, 'invalid argument' );
		return v;

	};

	o[ 0 ] = 0;
	o[ 1 ] = 0.1428;
	if ( options.targetKG !== undefined ) o[ 1 ] = positive( 'targetKG' );
	else if ( options.maxError !== undefined ) {

		o[ 0 ] = 1;
		o[ 2 ] = positive( 'maxError' );

	} else if ( options.basis !== undefined || options.step !== undefined ) {

		if ( ! Number.isInteger( options.basis ) || options.basis < 1 ) throw new MorphpackEncodeError( `options.basis: needs K >= 1 (an integer), got ${options.basis}`, 'invalid argument' );
		o[ 0 ] = 2;
		o[ 3 ] = options.basis;
		if ( options.step !== undefined && ! ( options.step >= 0 && Number.isFinite( options.step ) ) ) throw new MorphpackEncodeError( `options.step: needs a non-negative number, got ${options.step}`, 'invalid argument' );
		o[ 4 ] = options.step || 0;

	}

	if ( options.levels !== undefined ) {

		if ( ! Number.isInteger( options.levels ) || options.levels < 0 || options.levels > 1000 ) throw new MorphpackEncodeError( `options.levels: needs a count from 0 to 1000, got ${options.levels}`, 'invalid argument' );
		o[ 5 ] = options.levels;

	} else {

		// As pack: --fast-decode leaves the levels out unless asked for (their replay costs the
		// decoder what the static tables save).
		o[ 5 ] = options.fastDecode ? 0 : - 1;

	}

	o[ 6 ] = options.fastDecode ? 1 : 0;
	o[ 7 ] = options.connectivity ? 1 : 0;
	o[ 8 ] = options.containerBytesPerBasis || 0;
	return o;

}

function encodeWith( x, mesh, options ) {

	const { vertexCount: V, frameCount: F } = mesh;
	if ( ! Number.isInteger( V ) || V < 1 || ! Number.isInteger( F ) || F < 1 ) throw new MorphpackEncodeError( `encode: vertexCount ${V} and frameCount ${F} must be positive integers`, 'invalid argument' );
	if ( ! mesh.positions || mesh.positions.length !== V * F * 3 ) throw new MorphpackEncodeError( `encode: positions hold ${mesh.positions && mesh.positions.length} values, ${V} vertices x ${F} frames x 3 need ${V * F * 3}`, 'invalid argument' );
	const tris = mesh.triangles || new Uint32Array( 0 );
	const opt = encoderOptionArray( options );
	const weights = options.vertexWeights;
	if ( weights && weights.length !== V ) throw new MorphpackEncodeError( `encode: ${weights.length} vertex weights for ${V} vertices`, 'invalid argument' );
	const allocs = [];
	const alloc = ( bytes ) => {

		const p = x.malloc( Math.max( bytes, 1 ) );
		if ( p === 0 ) throw new MorphpackEncodeError( `encode: could not allocate ${bytes} bytes in the encoder's memory`, 'internal error' );
		allocs.push( p );
		return p;

	};

	let r = 0;
	try {

		const pPos = alloc( V * F * 12 );
		new Float32Array( x.memory.buffer, pPos, V * F * 3 ).set( mesh.positions );
		const pTri = alloc( tris.length * 4 );
		new Uint32Array( x.memory.buffer, pTri, tris.length ).set( tris );
		const pOpt = alloc( opt.byteLength );
		new Float64Array( x.memory.buffer, pOpt, opt.length ).set( opt );
		let pW = 0;
		if ( weights ) {

			pW = alloc( V * 8 );
			new Float64Array( x.memory.buffer, pW, V ).set( weights );

		}

		r = x.mpk_encode( pPos, V, F, pTri, tris.length, pOpt, pW );
		for ( const p of allocs ) x.free( p );
		allocs.length = 0;
		const status = x.mpk_encode_status( r );
		if ( status !== 0 ) throw new MorphpackEncodeError( `encode: ${readCString( x, x.mpk_encode_message( r ) )}`, STATUS_NAMES[ status ] || 'internal error' );
		const sections = [];
		const n = x.mpk_encode_section_count( r );
		for ( let i = 0; i < n; i ++ ) {

			const kind = SECTION_NAMES[ x.mpk_encode_section_kind( r, i ) ];
			const p = x.mpk_encode_section_data( r, i ), size = x.mpk_encode_section_size( r, i );
			sections.push( { kind, level: x.mpk_encode_section_level( r, i ), bytes: new Uint8Array( x.memory.buffer, p, size ).slice() } );

		}

		const stats = new Float64Array( x.memory.buffer, x.mpk_encode_stats( r ), STAT_COUNT ).slice();
		const copyU32 = ( p, count ) => count ? new Uint32Array( x.memory.buffer, p, count ).slice() : new Uint32Array( 0 );
		return {
			sections,
			basisCount: stats[ 0 ],
			levelCount: stats[ 1 ],
			step: stats[ 2 ],
			kgError: stats[ 3 ],
			maxError: stats[ 4 ],
			bboxDiagonal: stats[ 5 ],
			encodeSeconds: stats[ 6 ],
			streamBytes: stats[ 7 ],
			vertexOrder: copyU32( x.mpk_encode_vertex_order( r ), x.mpk_encode_vertex_order_size( r ) ),
			triangles: copyU32( x.mpk_encode_triangles( r ), x.mpk_encode_triangles_size( r ) ),
		};

	} finally {

		if ( r ) x.mpk_encode_free( r );
		for ( const p of allocs ) x.free( p );

	}

}

export const MorphpackEncoder = {

	/** Resolves once the wasm (embedded, base64) is instantiated. */
	get ready() {

		if ( ! readyPromise ) {

			readyPromise = WebAssembly.compile( base64ToBytes( wasmBase64 ) ).then( ( module ) => {

				wasm = instantiate( module );

			} );

		}

		return readyPromise;

	},

	/** true once `ready` has resolved. */
	get isReady() {

		return wasm !== null;

	},

	/**
	 * Encodes a dynamic mesh: { positions (frame-major, V * F * 3), vertexCount, frameCount,
	 * triangles (3 indices each) } with the options of encoderOptionArray plus vertexWeights.
	 * Throws MorphpackEncodeError.
	 */
	encode( mesh, options = {} ) {

		const x = exportsOrThrow();
		try {

			return encodeWith( x, mesh, options );

		} catch ( e ) {

			if ( e instanceof WebAssembly.RuntimeError ) {

				// A trap (an allocation the engine refused) leaves the heap unusable: a fresh instance.
				wasm = instantiate( wasm.module );
				throw new MorphpackEncodeError( `encode: the WebAssembly encoder trapped (${e.message}); a mesh of ${mesh.vertexCount} vertices x ${mesh.frameCount} frames may need more than its 4 GiB`, 'internal error' );

			}

			throw e;

		}

	},

};

export default MorphpackEncoder;
