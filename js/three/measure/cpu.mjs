// Measurement (not a test): in Node, GLTFLoader.parse time of packed files with the plugin
// (decode, decoded form, bounds over every frame) and the CPU path's cost per frame, positions
// (CPU time of this process, process.cpuUsage, so that a loaded machine does not inflate it)
// only and with transported (or, without NORMAL, smooth) normals.
//
//   node three/measure/cpu.mjs PACKED.glb...       (from js/)
import { readFileSync } from 'node:fs';
import { basename } from 'node:path';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { MorphpackDecoder } from 'morphpack';
import { GLTFMorphPCACompression } from '../GLTFMorphPCACompression.js';

await MorphpackDecoder.ready;
for ( const file of process.argv.slice( 2 ) ) {

	const b = readFileSync( file );
	const row = [];
	for ( const normals of [ 'static', 'recompute' ] ) {

		const loader = new GLTFLoader();
		loader.register( ( p ) => new GLTFMorphPCACompression( p, MorphpackDecoder, { path: 'cpu', normals } ) );
		const c0 = process.cpuUsage();
		const gltf = await loader.parseAsync( b.buffer.slice( b.byteOffset, b.byteOffset + b.byteLength ), '' );
		const cl = process.cpuUsage( c0 );
		const load = ( cl.user + cl.system ) / 1000;
		const meshes = [];
		gltf.scene.traverse( ( o ) => o.isMesh && meshes.push( o ) );
		const info = GLTFMorphPCACompression.getInfo( meshes[ 0 ] );
		const n = 100;
		const c1 = process.cpuUsage();
		for ( let i = 0; i < n; i ++ ) {

			for ( const m of meshes ) m.morphTargetInfluences[ 0 ] = ( i + 1 ) * 1e-6; // a new frame each time
			GLTFMorphPCACompression.update( gltf.scene );

		}

		const c = process.cpuUsage( c1 );
		const frame = ( c.user + c.system ) / 1000 / n; // CPU time: the machine may be shared
		if ( normals === 'static' ) row.push( `${basename( file )}: V ${info.vertexCount}, K ${info.basisCount}, F ${info.frameCount}; parse ${load.toFixed( 0 )} ms CPU; CPU path per frame (CPU time): positions ${frame.toFixed( 2 )} ms` );
		else row.push( `positions + normals ${frame.toFixed( 2 )} ms` );

	}

	console.log( row.join( ', ' ) );

}
