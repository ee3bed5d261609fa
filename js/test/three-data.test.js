// The plugin on the shared frame sequences (../shared/data, skipped when absent), packed
// `--required --target-kg 0.1428` once into the test cache: the positions three.js computes at
// sampled frames match `morphpack unpack`'s decoded form within spec section 10's tolerance, and
// a K >= 200 file plays on a device limited to 256 morph targets (array-texture layers).
import { test } from 'node:test';
import { cached, sharedSequence, haveCli, haveShared, load, arrayBufferOf, comparePlayback, checkBounds, meshesOf } from './fixtures-three/support.js';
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
