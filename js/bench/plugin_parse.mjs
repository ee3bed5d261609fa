// Measurement (not a test): GLTFLoader.parse of packed .glb files with the three.js plugin in
// Node, wall clock and CPU time per parse (median of --reps after one warm-up), and with
// --decode-only the wasm decode alone (MorphpackDecoder.decode of the same streams) for
// comparison, and the time of the first read of every geometry's boundingSphere (the plugin
// computes the bounds then). Profile the stages with `node --cpu-prof bench/plugin_parse.mjs FILE`.
//
//   node bench/plugin_parse.mjs [--reps 9] [--path auto|morph|cpu] [--max-morph N] [--plugin FILE.js] FILE.glb...
import { readFileSync } from 'node:fs';
import { basename } from 'node:path';
import { performance } from 'node:perf_hooks';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { MorphpackDecoder } from 'morphpack';
import { pathToFileURL } from 'node:url';
import { parseGltf, morphStreams } from '../test/helpers/gltf.js';

const argv = process.argv.slice( 2 );
const opt = ( name, def ) => {

	const i = argv.indexOf( name );
	if ( i < 0 ) return def;
	const v = argv[ i + 1 ];
	argv.splice( i, 2 );
	return v;

};

const reps = Number( opt( '--reps', 9 ) );
const path = opt( '--path', 'auto' );
const maxMorphTargets = Number( opt( '--max-morph', 2048 ) ); // SwiftShader's layer count
const pluginPath = opt( '--plugin', null ); // another copy of the plugin, to compare versions
const { GLTFMorphPCACompression } = await import( pluginPath ? pathToFileURL( pluginPath ).href : '../three/GLTFMorphPCACompression.js' );
const median = ( v ) => [ ...v ].sort( ( a, b ) => a - b )[ v.length >> 1 ];

await MorphpackDecoder.ready;
for ( const file of argv ) {

	const b = readFileSync( file );
	const wall = [], cpu = [], dec = [], bnd = [];
	let info = null;
	let streams = null;
	try {

		streams = morphStreams( parseGltf( new Uint8Array( b.buffer, b.byteOffset, b.byteLength ) ) );

	} catch ( e ) {

		streams = null;

	}

	for ( let r = 0; r <= reps; r ++ ) {

		const loader = new GLTFLoader();
		let plugin;
		loader.register( ( p ) => ( plugin = new GLTFMorphPCACompression( p, MorphpackDecoder, { path, maxMorphTargets } ) ) );
		const c0 = process.cpuUsage();
		const t0 = performance.now();
		const gltf = await loader.parseAsync( b.buffer.slice( b.byteOffset, b.byteOffset + b.byteLength ), '' );
		await plugin.complete;
		const t1 = performance.now();
		const c = process.cpuUsage( c0 );
		if ( r > 0 ) {

			wall.push( t1 - t0 );
			cpu.push( ( c.user + c.system ) / 1000 );

		}

		const b0 = process.cpuUsage();
		gltf.scene.traverse( ( o ) => o.geometry && o.geometry.boundingSphere );
		const bc = process.cpuUsage( b0 );
		if ( r > 0 ) bnd.push( ( bc.user + bc.system ) / 1000 );
		gltf.scene.traverse( ( o ) => {

			if ( ! info && GLTFMorphPCACompression.getInfo( o ) ) info = GLTFMorphPCACompression.getInfo( o );

		} );
		if ( streams ) {

			const d0 = performance.now();
			for ( const s of streams ) MorphpackDecoder.decode( s.header, s.sections, s.triangles );
			if ( r > 0 ) dec.push( performance.now() - d0 );

		}

	}

	const i = info || {};
	console.log( `${basename( file )}: V ${i.vertexCount} K ${i.basisCount} F ${i.frameCount} path ${i.path}; parse ${median( wall ).toFixed( 1 )} ms wall, ${median( cpu ).toFixed( 1 )} ms CPU; bounds when first read ${median( bnd ).toFixed( 1 )} ms CPU` +
		( dec.length ? `; wasm decode alone ${median( dec ).toFixed( 1 )} ms` : '' ) + ` (medians of ${reps})` );

}
