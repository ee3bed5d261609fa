// Encode time: the wasm encoder in Node against the native `morphpack pack`, side by side in one
// run, on the same input (a vertex-cache glTF of a shared OBJ sequence, built as `pack DIR`
// builds it) with the same options (pack's defaults: --target-kg 0.1428, the triangles in the
// stream). Prints the median of each over the runs, and their ratio.
//
//   node js/bench/encode_time.mjs [SEQUENCE (pdance)] [--runs N (3)] [--frames A:B]
//
// Measured: native = the whole `morphpack pack SRC.gltf -o OUT.glb` process (read, encode,
// write); wasm encode = MorphpackEncoder.encode alone; wasm pack = glTF-Transform read of the
// same file + write through EXTMorphPCACompression (weld, frames, encode, decode, decoded form).
// Needs ../shared/data and build/gltf-tools/morphpack.
import { execFileSync } from 'node:child_process';
import { mkdtempSync, rmSync, statSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { NodeIO } from '@gltf-transform/core';
import { unpartition } from '@gltf-transform/functions';
import { MorphpackDecoder } from 'morphpack';
import { EXTMorphPCACompression, MorphpackEncoder, morphpack } from 'morphpack/gltf-transform';
import { MORPHPACK, sharedSequence, haveCli, haveShared } from '../test/fixtures-three/support.js';
import { readObjFrames, vertexCacheDocument } from '../test/helpers/vertex_cache.js';
import { parseGltf, morphStreams } from '../test/helpers/gltf.js';

const args = process.argv.slice( 2 );
const opt = ( name, def ) => {

	const i = args.indexOf( name );
	if ( i < 0 ) return def;
	const v = args[ i + 1 ];
	args.splice( i, 2 );
	return v;

};

const runs = Number( opt( '--runs', '3' ) );
const [ b, e ] = ( opt( '--frames', '0:100000' ) ).split( ':' ).map( Number );
const name = args[ 0 ] || 'pdance';
if ( ! haveShared || ! haveCli ) {

	console.error( 'encode_time: needs ../shared/data and build/gltf-tools/morphpack' );
	process.exit( 1 );

}

await Promise.all( [ MorphpackDecoder.ready, MorphpackEncoder.ready ] );
const io = new NodeIO().registerExtensions( [ EXTMorphPCACompression ] ).registerDependencies( {
	'morphpack.decoder': MorphpackDecoder, 'morphpack.encoder': MorphpackEncoder,
} );
const dir = mkdtempSync( join( tmpdir(), 'morphpack-encode-time-' ) );
try {

	const frames = readObjFrames( sharedSequence( name ), b, e );
	const src = join( dir, `${name}.gltf` );
	await new NodeIO().write( src, vertexCacheDocument( frames, { name } ) );
	const median = ( xs ) => xs.slice().sort( ( x, y ) => x - y )[ xs.length >> 1 ];
	const native = [], encode = [], pack = [];
	let nativeFile, wasmFile, encoded;
	for ( let r = 0; r < runs; r ++ ) {

		let t = performance.now();
		nativeFile = join( dir, 'native.glb' );
		execFileSync( MORPHPACK, [ 'pack', src, '-o', nativeFile, '--quiet' ] );
		native.push( ( performance.now() - t ) / 1000 );

		t = performance.now();
		encoded = MorphpackEncoder.encode( frames, { targetKG: 0.1428, connectivity: true, containerBytesPerBasis: 330 } );
		encode.push( ( performance.now() - t ) / 1000 );

		t = performance.now();
		const doc = await io.read( src );
		await doc.transform( unpartition(), morphpack( {} ) );
		wasmFile = join( dir, 'wasm.glb' );
		await io.write( wasmFile, doc );
		pack.push( ( performance.now() - t ) / 1000 );
		console.error( `run ${r + 1}/${runs}: native ${native[ r ].toFixed( 2 )} s, wasm encode ${encode[ r ].toFixed( 2 )} s, wasm pack ${pack[ r ].toFixed( 2 )} s` );

	}

	const a = morphStreams( parseGltf( readFileSync( nativeFile ) ) )[ 0 ], w = morphStreams( parseGltf( readFileSync( wasmFile ) ) )[ 0 ];
	const same = a.sections.length === w.sections.length && [ a.header, ...a.sections ].every( ( s, i ) => Buffer.compare( Buffer.from( s ), Buffer.from( [ w.header, ...w.sections ][ i ] ) ) === 0 );
	const n = median( native ), x = median( encode ), p = median( pack );
	console.log( `${name}: ${frames.vertexCount} vertices, ${frames.frameCount} frames, ${runs} runs (medians), node ${process.version}` );
	console.log( `  native morphpack pack (whole process)   ${n.toFixed( 2 )} s   ${statSync( nativeFile ).size} bytes` );
	console.log( `  wasm MorphpackEncoder.encode            ${x.toFixed( 2 )} s   ${x / n < 10 ? ( x / n ).toFixed( 2 ) : ( x / n ).toFixed( 1 )} x native   stream ${encoded.streamBytes} bytes, K ${encoded.basisCount}, KG ${encoded.kgError.toFixed( 4 )}` );
	console.log( `  wasm glTF-Transform read + write        ${p.toFixed( 2 )} s   ${( p / n ).toFixed( 2 )} x native   ${statSync( wasmFile ).size} bytes` );
	console.log( `  section bytes native vs wasm: ${same ? 'identical' : 'different'}` );

} finally {

	rmSync( dir, { recursive: true, force: true } );

}
