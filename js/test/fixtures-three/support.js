// Shared code of the three.js plugin tests (js/test/three*.test.js): the native morphpack CLI
// (files are packed once into a cache directory), loading with GLTFLoader.parse in Node, and
// the comparison of positions three.js computes.
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, statSync } from 'node:fs';
import { createHash } from 'node:crypto';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { AnimationMixer, LoopOnce, Vector3 } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { MorphpackDecoder } from 'morphpack';
import { GLTFMorphPCACompression } from 'morphpack/three';

const here = dirname( fileURLToPath( import.meta.url ) );
export const REPO = resolve( here, '../../..' );
export const MORPHPACK = process.env.MORPHPACK || join( REPO, 'build/gltf-tools/morphpack' );
export const SHARED = resolve( REPO, '../shared/data' );
export const CONFORMANCE = join( REPO, 'conformance' );
export const haveCli = existsSync( MORPHPACK );
export const haveShared = existsSync( SHARED );

// Node has fetch but no ProgressEvent, which three's FileLoader uses when it streams a response
// (external .bin of a .gltf). A minimal one, for the tests only.
globalThis.ProgressEvent ??= class ProgressEvent extends Event {

	constructor( type, init = {} ) {

		super( type );
		this.lengthComputable = Boolean( init.lengthComputable );
		this.loaded = init.loaded || 0;
		this.total = init.total || 0;

	}

};

const CACHE = process.env.MORPHPACK_THREE_CACHE || join( tmpdir(), 'morphpack-three-cache' );

function cliStamp() {

	const s = statSync( MORPHPACK );
	return `${s.size}:${s.mtimeMs}`;

}

/** Runs `morphpack ARGS... -o OUT` once per distinct command and CLI build; returns OUT's path. */
export function cached( name, args ) {

	mkdirSync( CACHE, { recursive: true } );
	const key = createHash( 'sha256' ).update( cliStamp() + '\0' + args.join( '\0' ) ).digest( 'hex' ).slice( 0, 12 );
	// morphpack writes its output only on success (a .gltf with its .bin beside it).
	const dir = join( CACHE, key );
	const out = join( dir, name );
	if ( existsSync( out ) ) return out;
	mkdirSync( dir, { recursive: true } );
	execFileSync( MORPHPACK, [ ...args, '-o', out, ...( args[ 0 ] === 'pack' ? [ '--quiet' ] : [] ) ], { stdio: [ 'ignore', 'ignore', 'pipe' ] } );
	return out;

}

/** A frame sequence of the shared data, unpacked once into the cache. */
export function sharedSequence( name ) {

	const dir = join( CACHE, 'src' );
	if ( ! existsSync( join( dir, name ) ) ) {

		mkdirSync( dir, { recursive: true } );
		execFileSync( 'tar', [ '-xJf', join( SHARED, `${name}.tar.xz` ), '-C', dir ] );

	}

	return join( dir, name );

}

export function arrayBufferOf( path ) {

	const b = readFileSync( path );
	return b.buffer.slice( b.byteOffset, b.byteOffset + b.byteLength );

}

/**
 * GLTFLoader.parse of bytes (or JSON text) with the plugin. decoder: MorphpackDecoder by default,
 * null for none, false for no plugin at all. Resolves { gltf, plugin }.
 */
export async function load( data, { decoder = MorphpackDecoder, options = {}, path = '' } = {} ) {

	const loader = new GLTFLoader();
	let plugin = null;
	if ( decoder !== false ) loader.register( ( parser ) => ( plugin = new GLTFMorphPCACompression( parser, decoder, options ) ) );
	const gltf = await loader.parseAsync( data, path );
	return { gltf, plugin };

}

export function meshesOf( root ) {

	const out = [];
	root.traverse( ( o ) => {

		if ( o.isMesh ) out.push( o );

	} );
	return out;

}

/** Keyframe times of a clip (every track of ours has the clip's sampler input). */
export function clipTimes( clip ) {

	return clip.tracks.length ? Array.from( clip.tracks[ 0 ].times ) : [ 0 ];

}

/**
 * Positions of every mesh under gltf.scene, per sampled time of clip `clipIndex`:
 * [ { time, meshes: [ Float64Array(3N) ] } ], three.js's morph evaluation
 * (mesh.getVertexPosition) after mixer.setTime, and the plugin's CPU evaluation.
 */
export function positionsAt( gltf, clipIndex, times ) {

	const mixer = new AnimationMixer( gltf.scene );
	const clip = gltf.animations[ clipIndex ];
	// Once and clamped: at t = duration a repeating action would wrap to frame 0.
	const action = mixer.clipAction( clip );
	action.setLoop( LoopOnce, 1 );
	action.clampWhenFinished = true;
	action.play();
	const meshes = meshesOf( gltf.scene );
	const v = new Vector3();
	const out = [];
	for ( const time of times ) {

		mixer.setTime( time );
		GLTFMorphPCACompression.update( gltf.scene );
		out.push( { time, meshes: meshes.map( ( m ) => {

			const n = m.geometry.attributes.position.count;
			const p = new Float64Array( 3 * n );
			for ( let i = 0; i < n; i ++ ) {

				m.getVertexPosition( i, v );
				p[ 3 * i ] = v.x; p[ 3 * i + 1 ] = v.y; p[ 3 * i + 2 ] = v.z;

			}

			return p;

		} ) } );

	}

	mixer.stopAllAction();
	mixer.uncacheRoot( gltf.scene );
	return out;

}

/** Spec section 10: 2^-16 (1 + M). */
export function tolerance( magnitude ) {

	return Math.pow( 2, - 16 ) * ( 1 + Math.abs( magnitude ) );

}

/** The largest |a - b| and the largest |b| over two position arrays. */
export function maxDifference( a, b ) {

	let d = 0, m = 0;
	for ( let i = 0; i < a.length; i ++ ) {

		d = Math.max( d, Math.abs( a[ i ] - b[ i ] ) );
		m = Math.max( m, Math.abs( b[ i ] ) );

	}

	return { difference: d, magnitude: m };

}

/** KG error (spec section 10) of frames `test` against frames `ref` (arrays of Float64Array(3N)). */
export function kgError( ref, test ) {

	let num = 0, den = 0;
	for ( let f = 0; f < ref.length; f ++ ) {

		const r = ref[ f ], t = test[ f ];
		const n = r.length / 3;
		const c = [ 0, 0, 0 ];
		for ( let i = 0; i < n; i ++ ) for ( let a = 0; a < 3; a ++ ) c[ a ] += r[ 3 * i + a ] / n;
		for ( let i = 0; i < r.length; i ++ ) {

			num += ( r[ i ] - t[ i ] ) ** 2;
			den += ( r[ i ] - c[ i % 3 ] ) ** 2;

		}

	}

	return 100 * Math.sqrt( num ) / Math.sqrt( den );

}

/** Samples n indices of 0 .. count - 1, first and last included. */
export function sampleIndices( count, n ) {

	if ( count <= n ) return [ ...Array( count ).keys() ];
	const out = new Set();
	for ( let i = 0; i < n; i ++ ) out.add( Math.round( i * ( count - 1 ) / ( n - 1 ) ) );
	return [ ...out ];

}

/**
 * Compares a packed file as the plugin plays it with its `morphpack unpack` decoded form as
 * three.js plays it, clip by clip at sampled keyframes; checks bounds. Returns a summary.
 */
export function comparePlayback( t, packed, reference, { frames = 8 } = {} ) {

	const pm = meshesOf( packed.scene ), rm = meshesOf( reference.scene );
	t.assert.deepStrictEqual( pm.map( ( m ) => m.name ), rm.map( ( m ) => m.name ), 'the same meshes' );
	t.assert.deepStrictEqual( packed.animations.map( ( a ) => a.name ), reference.animations.map( ( a ) => a.name ), 'the same clips' );
	for ( let i = 0; i < pm.length; i ++ ) {

		t.assert.deepStrictEqual( Object.keys( pm[ i ].geometry.attributes ).sort(), Object.keys( rm[ i ].geometry.attributes ).sort(), `mesh ${pm[ i ].name}: the same attributes` );
		t.assert.strictEqual( pm[ i ].material.type, rm[ i ].material.type );
		t.assert.strictEqual( pm[ i ].morphTargetInfluences.length, rm[ i ].morphTargetInfluences.length );

	}

	let worst = 0;
	packed.animations.forEach( ( clip, c ) => {

		const ref = reference.animations[ c ];
		t.assert.deepStrictEqual( clip.tracks.map( ( k ) => k.name ), ref.tracks.map( ( k ) => k.name ), `clip ${clip.name}: the same tracks` );
		t.assert.ok( Math.abs( clip.duration - ref.duration ) < 1e-6 );
		const all = clipTimes( clip );
		const times = sampleIndices( all.length, frames ).map( ( j ) => all[ j ] );
		const a = positionsAt( packed, c, times ), b = positionsAt( reference, c, times );
		for ( let f = 0; f < times.length; f ++ ) {

			for ( let m = 0; m < pm.length; m ++ ) {

				const { difference, magnitude } = maxDifference( a[ f ].meshes[ m ], b[ f ].meshes[ m ] );
				worst = Math.max( worst, difference / tolerance( magnitude ) );
				t.assert.ok( difference <= tolerance( magnitude ), `clip ${clip.name} t=${times[ f ]} mesh ${pm[ m ].name}: |difference| ${difference} > tolerance ${tolerance( magnitude )}` );

			}

		}

	} );
	return { worstRatio: worst };

}

/** Every position of every keyframe of every clip lies in the geometry's box and sphere; the box is tight. */
export function checkBounds( t, gltf ) {

	const meshes = meshesOf( gltf.scene );
	const lo = meshes.map( () => [ Infinity, Infinity, Infinity ] ), hi = meshes.map( () => [ - Infinity, - Infinity, - Infinity ] );
	gltf.animations.forEach( ( clip, c ) => {

		const frames = positionsAt( gltf, c, clipTimes( clip ) );
		for ( const f of frames ) {

			f.meshes.forEach( ( p, m ) => {

				const g = meshes[ m ].geometry;
				const box = g.boundingBox, sphere = g.boundingSphere;
				const eps = tolerance( Math.max( ...box.min.toArray().map( Math.abs ), ...box.max.toArray().map( Math.abs ) ) );
				for ( let i = 0; i < p.length; i += 3 ) {

					const v = new Vector3( p[ i ], p[ i + 1 ], p[ i + 2 ] );
					for ( let a = 0; a < 3; a ++ ) {

						lo[ m ][ a ] = Math.min( lo[ m ][ a ], p[ i + a ] );
						hi[ m ][ a ] = Math.max( hi[ m ][ a ], p[ i + a ] );

					}

					t.assert.ok( box.clone().expandByScalar( eps ).containsPoint( v ), `mesh ${meshes[ m ].name}: vertex ${i / 3} at t=${f.time} outside the bounding box` );
					t.assert.ok( v.distanceTo( sphere.center ) <= sphere.radius + eps, `mesh ${meshes[ m ].name}: vertex ${i / 3} at t=${f.time} outside the bounding sphere` );

				}

			} );

		}

	} );
	meshes.forEach( ( mesh, m ) => {

		const box = mesh.geometry.boundingBox;
		const size = box.getSize( new Vector3() ).length();
		// Honest: the box is the hull of the frames (the keyframes are the codec frames), widened
		// by at most section 10's tolerance on each side.
		const slack = 1e-5 * size + 2 * tolerance( Math.max( ...lo[ m ].map( Math.abs ), ...hi[ m ].map( Math.abs ) ) );
		for ( let a = 0; a < 3; a ++ ) {

			t.assert.ok( Math.abs( box.min.getComponent( a ) - lo[ m ][ a ] ) <= slack, `mesh ${mesh.name}: box min[${a}] ${box.min.getComponent( a )}, frames ${lo[ m ][ a ]}` );
			t.assert.ok( Math.abs( box.max.getComponent( a ) - hi[ m ][ a ] ) <= slack, `mesh ${mesh.name}: box max[${a}] ${box.max.getComponent( a )}, frames ${hi[ m ][ a ]}` );

		}

		t.assert.ok( mesh.geometry.boundingSphere.radius <= 0.5 * size * 1.0001 + 1e-9, 'the sphere is no larger than the box\'s half-diagonal' );

	} );

}
