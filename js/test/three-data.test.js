// The plugin on the shared frame sequences (../shared/data, skipped when absent), packed
// `--required --target-kg 0.1428` once into the test cache: the positions three.js computes at
// sampled frames match `morphpack unpack`'s decoded form within spec section 10's tolerance, and
// a K >= 200 file plays on a device limited to 256 morph targets (array-texture layers).
import { test } from 'node:test';
import { readdirSync } from 'node:fs';
import { join } from 'node:path';
import { AnimationMixer, LoopOnce, Vector3 } from 'three';
import { cached, sharedSequence, haveCli, haveShared, load, arrayBufferOf, comparePlayback, checkBounds, meshesOf, SHARED } from './fixtures-three/support.js';
import { GLTFMorphPCACompression } from 'morphpack/three';

const skip = ! haveShared ? 'needs ../shared/data (the shared test data), absent'
	: ! haveCli ? 'needs the native morphpack CLI (build/gltf-tools/morphpack)' : false;

const SEQUENCES = [
	[ 'chickenCrossing', [ '--frames', '0:350' ] ],
	[ 'vellum_drape', [] ],
	[ 'horse-gallop', [] ],
	[ 'pdance', [] ],
	[ 'pcow', [] ],
	[ 'samba', [] ],
];

function packed( name, extra, kg = '0.1428' ) {

	const file = cached( `${name}-${kg}.glb`, [ 'pack', sharedSequence( name ), ...extra, '--required', '--target-kg', kg ] );
	return { file, unpacked: cached( `${name}-${kg}-unpacked.glb`, [ 'unpack', file ] ) };

}

test( 'shared sequences play like their decoded form', { skip, timeout: 20 * 60 * 1000 }, async ( t ) => {

	for ( const [ name, extra ] of SEQUENCES ) {

		await t.test( name, async ( t ) => {

			const { file, unpacked } = packed( name, extra );
			const { gltf } = await load( arrayBufferOf( file ) );
			const { gltf: reference } = await load( arrayBufferOf( unpacked ), { decoder: false } );
			const info = GLTFMorphPCACompression.getInfo( meshesOf( gltf.scene )[ 0 ] );
			// The default limit is WebGL2's 256 layers.
			t.assert.strictEqual( info.path, 3 * info.basisCount + 3 <= 256 ? 'morph' : 'cpu' );
			comparePlayback( t, gltf, reference, { frames: 5 } );

		} );

	}

} );

test( 'bounds contain every frame of a shared sequence', { skip }, async ( t ) => {

	const { file } = packed( 'vellum_drape', [] );
	const { gltf } = await load( arrayBufferOf( file ) );
	checkBounds( t, gltf );

} );

test( 'K >= 200 plays on a device limited to 256 morph targets (pcow at KG 0.05)', { skip, timeout: 20 * 60 * 1000 }, async ( t ) => {

	const { file, unpacked } = packed( 'pcow', [], '0.05' );
	const { gltf } = await load( arrayBufferOf( file ), { options: { maxMorphTargets: 256 } } );
	const mesh = meshesOf( gltf.scene )[ 0 ];
	const info = GLTFMorphPCACompression.getInfo( mesh );
	t.assert.ok( info.basisCount >= 200, `K = ${info.basisCount}` );
	t.assert.strictEqual( info.path, 'cpu' );
	t.assert.strictEqual( mesh.geometry.morphAttributes.position, undefined, 'no morph texture of 3K + 3 > 256 layers' );
	const { gltf: reference } = await load( arrayBufferOf( unpacked ), { decoder: false } );
	comparePlayback( t, gltf, reference, { frames: 8 } );
	checkBounds( t, gltf );

} );

// Normals (spec section 9) on the Khronos samples of ../shared/data/gltf, against the source's
// own per-frame normals (base NORMAL + weighted NORMAL targets).
async function sourceAndPacked( name ) {

	const dir = join( SHARED, 'gltf', name, 'glTF' );
	const gltfFile = readdirSync( dir ).find( ( f ) => f.endsWith( '.gltf' ) );
	const source = cached( `${name}-source.glb`, [ 'unpack', join( dir, gltfFile ) ] );
	const file = cached( `${name}-keep.glb`, [ 'pack', source, '--required', '--keep-vertex-order' ] );
	return { source: ( await load( arrayBufferOf( source ), { decoder: false } ) ).gltf, packed: ( await load( arrayBufferOf( file ) ) ).gltf };

}

function meanNormalError( source, packed ) {

	const clip = packed.animations[ 0 ];
	const times = Array.from( clip.tracks[ 0 ].times ).filter( ( _, i ) => i % 4 === 0 );
	const play = ( g ) => {

		const m = new AnimationMixer( g.scene );
		const a = m.clipAction( g.animations.find( ( c ) => c.name === clip.name ) );
		a.setLoop( LoopOnce, 1 ); a.clampWhenFinished = true; a.play();
		return m;

	};

	const ms = play( source ), mp = play( packed );
	const s = meshesOf( source.scene )[ 0 ], p = meshesOf( packed.scene )[ 0 ];
	let sum = 0, count = 0;
	for ( const time of times ) {

		ms.setTime( time ); mp.setTime( time );
		GLTFMorphPCACompression.update( packed.scene );
		const n = Float64Array.from( s.geometry.attributes.normal.array );
		s.morphTargetInfluences.forEach( ( w, t ) => {

			const a = s.geometry.morphAttributes.normal?.[ t ]?.array;
			if ( a && w ) for ( let i = 0; i < n.length; i ++ ) n[ i ] += w * a[ i ];

		} );
		const q = p.geometry.attributes.normal.array;
		for ( let i = 0; i < n.length; i += 3 ) {

			const u = new Vector3( n[ i ], n[ i + 1 ], n[ i + 2 ] ), v = new Vector3( q[ i ], q[ i + 1 ], q[ i + 2 ] );
			sum += u.angleTo( v ) * 180 / Math.PI;
			count ++;

		}

	}

	return sum / count;

}

test( 'normals: hard edges follow the deformation; a surface that turns over keeps its stored normals', { skip }, async ( t ) => {

	// AnimatedMorphCube: flat faces (split vertices) deformed. The stored normals are off by
	// 2.4 deg on average (spec/rationale.md section 4); transported over the primitive's own triangles, far less.
	const cube = await sourceAndPacked( 'AnimatedMorphCube' );
	t.assert.strictEqual( GLTFMorphPCACompression.getInfo( meshesOf( cube.packed.scene )[ 0 ] ).normals, 'transport' );
	const e = meanNormalError( cube.source, cube.packed );
	t.assert.ok( e < 1, `AnimatedMorphCube: mean ${e} deg from the source's normals` );
	// AnimatedMorphSphere: its recomputed normals flip where the surface folds; the source keeps
	// its rest normals, and so does the plugin (normals 'auto').
	const sphere = await sourceAndPacked( 'AnimatedMorphSphere' );
	const info = GLTFMorphPCACompression.getInfo( meshesOf( sphere.packed.scene )[ 0 ] );
	t.assert.strictEqual( info.normals, 'static' );
	t.assert.strictEqual( info.path, 'morph', 'static normals: the GPU morph path where it fits' );
	t.assert.ok( meanNormalError( sphere.source, sphere.packed ) < 0.1 );

} );
