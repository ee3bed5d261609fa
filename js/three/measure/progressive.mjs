// Measurement (not a test): progressive loading in Node, bytes received against the KG error of
// what is displayed. The plugin fetches the .bin of a packed .gltf itself (range requests; here a
// fetch of the local file that releases the LEVEL sections one at a time); after COARSE and after
// each LEVEL, the positions three.js computes at every keyframe are compared with the source
// frames (KG error, spec section 10).
//
//   node three/measure/progressive.mjs PACKED.gltf FRAMES_DIR
//   (pack FRAMES_DIR --required --keep-vertex-order --levels N -o PACKED.gltf: the source order)
import { readFileSync, readdirSync, statSync } from 'node:fs';
import { basename, dirname, join } from 'node:path';
import { AnimationMixer, LoopOnce, Vector3 } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { MorphpackDecoder } from 'morphpack';
import { GLTFMorphPCACompression } from '../GLTFMorphPCACompression.js';

const [ gltfPath, framesDir ] = process.argv.slice( 2 );
const text = readFileSync( gltfPath, 'utf8' );
const json = JSON.parse( text );
const bin = new Uint8Array( readFileSync( join( dirname( gltfPath ), json.buffers[ 0 ].uri ) ) );
const x = json.meshes[ 0 ].extensions.EXT_morph_pca_compression;
const view = ( v ) => json.bufferViews[ v ];
const levelStart = view( x.sections.levels[ 0 ] ).byteOffset || 0;
const levelEnds = x.sections.levels.map( ( v ) => ( view( v ).byteOffset || 0 ) + view( v ).byteLength );

// The source frames, natural order.
const names = readdirSync( framesDir ).filter( ( n ) => /\.obj$/i.test( n ) ).sort( ( a, b ) => a.localeCompare( b, undefined, { numeric: true } ) );
const readObj = ( p ) => {

	const v = [];
	for ( const line of readFileSync( p, 'utf8' ).split( '\n' ) ) if ( line.startsWith( 'v ' ) ) {

		const s = line.trim().split( /\s+/ );
		v.push( + s[ 1 ], + s[ 2 ], + s[ 3 ] );

	}

	return Float64Array.from( v );

};

// The gate: bytes outside the LEVEL sections at once, LEVEL bytes up to `allowed`.
let allowed = levelStart;
let wake = [];
let sent = 0;
const fetchImpl = async ( url, init ) => {

	const [ , a, b ] = /bytes=(\d+)-(\d+)/.exec( init.headers.Range );
	let pos = + a;
	const to = + b + 1;
	return new Response( new ReadableStream( { async pull( c ) {

		if ( pos >= to ) return c.close();
		while ( pos >= levelStart && pos < levelEnds[ levelEnds.length - 1 ] && pos >= allowed ) await new Promise( ( r ) => wake.push( r ) );
		const end = Math.min( to, pos + 4096, pos >= levelStart && pos < levelEnds[ levelEnds.length - 1 ] ? allowed : to );
		c.enqueue( bin.slice( pos, end ) );
		sent += end - pos;
		pos = end;

	} } ), { status: 206 } );

};

await MorphpackDecoder.ready;
const loader = new GLTFLoader();
let plugin;
loader.register( ( p ) => ( plugin = new GLTFMorphPCACompression( p, MorphpackDecoder, { progressive: { fetch: fetchImpl }, normals: 'static', path: process.env.MP_PATH || 'auto' } ) ) );
const gltf = await loader.parseAsync( text, 'http://127.0.0.1/' );
let mesh;
gltf.scene.traverse( ( o ) => o.isMesh && ! mesh && ( mesh = o ) );
const clip = gltf.animations[ 0 ];
const times = Array.from( clip.tracks[ 0 ].times );
const source = names.slice( 0, times.length ).map( ( n ) => readObj( join( framesDir, n ) ) );

function kg() {

	let num = 0, den = 0;
	const v = new Vector3();
	// A new mixer each time: a finished LoopOnce action stays paused.
	const mixer = new AnimationMixer( gltf.scene );
	const action = mixer.clipAction( clip );
	action.setLoop( LoopOnce, 1 ); action.clampWhenFinished = true; action.play();
	times.forEach( ( t, f ) => {

		mixer.setTime( t );
		GLTFMorphPCACompression.update( gltf.scene );
		const r = source[ f ], n = r.length / 3, c = [ 0, 0, 0 ];
		for ( let i = 0; i < n; i ++ ) for ( let a = 0; a < 3; a ++ ) c[ a ] += r[ 3 * i + a ] / n;
		for ( let i = 0; i < n; i ++ ) {

			mesh.getVertexPosition( i, v );
			const p = [ v.x, v.y, v.z ];
			for ( let a = 0; a < 3; a ++ ) {

				num += ( r[ 3 * i + a ] - p[ a ] ) ** 2;
				den += ( r[ 3 * i + a ] - c[ a ] ) ** 2;

			}

		}

	} );
	mixer.stopAllAction();
	mixer.uncacheRoot( gltf.scene );
	return 100 * Math.sqrt( num / den );

}

const jsonBytes = statSync( gltfPath ).size;
const total = jsonBytes + bin.length;
const report = ( label ) => {

	const bytes = jsonBytes + sent;
	console.log( `${label}: ${bytes} of ${total} bytes (${( 100 * bytes / total ).toFixed( 1 )} %: .gltf ${jsonBytes} + .bin ${sent} of ${bin.length}), KG error ${kg().toFixed( 4 )} against the source` );

};

console.log( `${basename( gltfPath )}: ${times.length} frames, K ${x.basisCount}, ${x.levelCount} levels` );
report( 'after COARSE (first display)' );
for ( let l = 0; l < levelEnds.length; l ++ ) {

	const refined = new Promise( ( r ) => mesh.addEventListener( 'refine', r, { once: true } ) );
	allowed = levelEnds[ l ];
	for ( const w of wake.splice( 0 ) ) w();
	await refined;
	report( `after LEVEL ${x.levelCount - l}` );

}

await plugin.complete;
