// Progressive loading: the plugin fetches the .bin of a .gltf itself (range requests), shows the
// mesh after COARSE and refines with each LEVEL. The bytes come from a fetch stub that releases
// the LEVEL sections one at a time, so each state is checked against `morphpack unpack --level L`
// (the decoded form after L levels); abort through dispose(), an AbortSignal and geometry.dispose().
import { test } from 'node:test';
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { GLTFMorphPCACompression, RULE_CODES, fetchGLBPrefix } from 'morphpack/three';
import { arrayBufferOf, cached, haveCli, load, meshesOf, positionsAt, clipTimes, kgError, maxDifference, tolerance, sampleIndices } from './fixtures-three/support.js';

const skip = haveCli ? false : 'needs the native morphpack CLI (build/gltf-tools/morphpack)';
const LEVELS = 3;

function files() {

	const src = cached( 'blob-p.glb', [ 'sample', '--frames', '30', '--resolution', '16' ] );
	const gltf = cached( 'blob-progressive.gltf', [ 'pack', src, '--required', '--levels', String( LEVELS ) ] );
	const levels = [];
	for ( let l = 0; l <= LEVELS; l ++ ) levels.push( cached( `blob-progressive-level-${l}.glb`, [ 'unpack', gltf, '--level', String( l ) ] ) );
	const json = JSON.parse( readFileSync( gltf, 'utf8' ) );
	const bin = new Uint8Array( readFileSync( join( dirname( gltf ), json.buffers[ 0 ].uri ) ) );
	return { gltf, json, bin, levels };

}

// A fetch of the .bin that honours Range and sends bytes of [gateStart, gateEnd) only up to
// `gate.allowed`; everything else at once. Records the requests and their signals.
function gatedFetch( bin, gateStart, gateEnd ) {

	const gate = { allowed: gateStart, waiters: [], requests: [], signals: [] };
	gate.release = ( upTo ) => {

		gate.allowed = upTo;
		for ( const w of gate.waiters.splice( 0 ) ) w();

	};

	gate.fetch = async ( url, init = {} ) => {

		const range = /bytes=(\d+)-(\d*)/.exec( init.headers?.Range || '' );
		const from = range ? Number( range[ 1 ] ) : 0;
		const to = range && range[ 2 ] ? Number( range[ 2 ] ) + 1 : bin.length;
		gate.requests.push( [ url, from, to ] );
		gate.signals.push( init.signal );
		let pos = from;
		const body = new ReadableStream( {
			async pull( controller ) {

				if ( pos >= to ) return controller.close();
				for ( ;; ) {

					if ( init.signal?.aborted ) return controller.error( new DOMException( 'aborted', 'AbortError' ) );
					const limit = pos >= gateStart && pos < gateEnd ? Math.min( to, gate.allowed ) : to;
					if ( limit > pos ) {

						const end = Math.min( limit, pos + 64 );
						controller.enqueue( bin.slice( pos, end ) );
						pos = end;
						return;

					}

					await new Promise( ( r ) => {

						gate.waiters.push( r );
						init.signal?.addEventListener( 'abort', r, { once: true } );

					} );

				}

			},
		} );
		return new Response( body, { status: range ? 206 : 200 } );

	};

	return gate;

}

function levelRange( json ) {

	const x = json.meshes[ 0 ].extensions.EXT_morph_pca_compression;
	const ends = x.sections.levels.map( ( v ) => ( json.bufferViews[ v ].byteOffset || 0 ) + json.bufferViews[ v ].byteLength );
	const start = json.bufferViews[ x.sections.levels[ 0 ] ].byteOffset || 0;
	return { start, ends };

}

function nextRefine( mesh ) {

	return new Promise( ( resolve ) => mesh.addEventListener( 'refine', resolve, { once: true } ) );

}

test( 'progressive: shows after COARSE, refines with each LEVEL, each state the decoded form of its levels', { skip }, async ( t ) => {

	const f = files();
	const { start, ends } = levelRange( f.json );
	const gate = gatedFetch( f.bin, start, ends[ ends.length - 1 ] );
	const refines = [];
	const { gltf, plugin } = await load( readFileSync( f.gltf, 'utf8' ), {
		path: 'http://127.0.0.1/assets/',
		options: { progressive: { fetch: gate.fetch }, onRefine: ( e ) => refines.push( e ) },
	} );
	t.assert.ok( gate.requests.every( ( r ) => r[ 0 ] === 'http://127.0.0.1/assets/' + f.json.buffers[ 0 ].uri ), 'the .bin resolved against the loader path' );
	const mesh = meshesOf( gltf.scene )[ 0 ];
	t.assert.strictEqual( GLTFMorphPCACompression.getInfo( mesh ).levelsRefined, 0, 'shown after COARSE, before any LEVEL' );
	const all = clipTimes( gltf.animations[ 0 ] );
	const times = sampleIndices( all.length, 10 ).map( ( j ) => all[ j ] );
	const { gltf: full } = await load( arrayBufferOf( f.levels[ LEVELS ] ), { decoder: false } );
	const fullFrames = positionsAt( full, 0, times ).map( ( s ) => s.meshes[ 0 ] );
	const kg = [];
	for ( let l = 0; l <= LEVELS; l ++ ) {

		if ( l > 0 ) {

			const refined = nextRefine( mesh );
			gate.release( ends[ l - 1 ] );
			const e = await refined;
			t.assert.strictEqual( e.levelsRefined, l );
			t.assert.strictEqual( e.final, l === LEVELS );

		}

		const frames = positionsAt( gltf, 0, times ).map( ( s ) => s.meshes[ 0 ] );
		// This state is `morphpack unpack --level l`.
		const { gltf: ref } = await load( arrayBufferOf( f.levels[ l ] ), { decoder: false } );
		const refFrames = positionsAt( ref, 0, times ).map( ( s ) => s.meshes[ 0 ] );
		for ( let i = 0; i < times.length; i ++ ) {

			const { difference, magnitude } = maxDifference( frames[ i ], refFrames[ i ] );
			t.assert.ok( difference <= tolerance( magnitude ), `level ${l}, t=${times[ i ]}: ${difference}` );

		}

		kg.push( kgError( fullFrames, frames ) );

	}

	await plugin.complete;
	t.assert.deepStrictEqual( refines.map( ( e ) => e.levelsRefined ), [ 1, 2, 3 ] );
	for ( let l = 1; l <= LEVELS; l ++ ) t.assert.ok( kg[ l ] <= kg[ l - 1 ], `KG against the full decode: ${kg.join( ', ' )}` );
	t.assert.ok( kg[ 0 ] > 0 && kg[ LEVELS ] < 1e-3, `KG ${kg.join( ', ' )}` );
	t.diagnostic( `KG error against the full decode, level 0..${LEVELS}: ${kg.map( ( k ) => k.toFixed( 4 ) ).join( ', ' )}` );

} );

test( 'progressive, GPU morph path: each refinement gives a new geometry (three builds the morph texture once)', { skip }, async ( t ) => {

	const f = files();
	const { start, ends } = levelRange( f.json );
	const gate = gatedFetch( f.bin, start, ends[ ends.length - 1 ] );
	const { gltf, plugin } = await load( readFileSync( f.gltf, 'utf8' ), {
		path: 'http://127.0.0.1/assets/', options: { path: 'morph', progressive: { fetch: gate.fetch } },
	} );
	const mesh = meshesOf( gltf.scene )[ 0 ];
	const first = mesh.geometry;
	let disposed = false;
	first.addEventListener( 'dispose', () => disposed = true );
	const refined = nextRefine( mesh );
	gate.release( ends[ 0 ] );
	await refined;
	t.assert.notStrictEqual( mesh.geometry, first );
	t.assert.ok( disposed, 'the old geometry disposed' );
	t.assert.strictEqual( mesh.geometry.morphAttributes.position.length, first.morphAttributes.position.length );
	gate.release( ends[ ends.length - 1 ] );
	await plugin.complete;
	t.assert.ok( mesh.geometry.boundingSphere.radius > 0 );

} );

test( 'progressive: dispose(), an AbortSignal and geometry.dispose() stop the loading', { skip }, async ( t ) => {

	const f = files();
	const { start, ends } = levelRange( f.json );
	const text = readFileSync( f.gltf, 'utf8' );
	const path = 'http://127.0.0.1/assets/';

	// plugin.dispose() after COARSE: no more refinements, `complete` rejects with ABORTED.
	{

		const gate = gatedFetch( f.bin, start, ends[ ends.length - 1 ] );
		const { gltf, plugin } = await load( text, { path, options: { progressive: { fetch: gate.fetch } } } );
		plugin.dispose();
		await t.assert.rejects( plugin.complete, ( e ) => e.code === RULE_CODES.ABORTED );
		t.assert.ok( gate.signals.some( ( s ) => s.aborted ), 'the request is aborted' );
		gate.release( ends[ ends.length - 1 ] );
		t.assert.strictEqual( GLTFMorphPCACompression.getInfo( meshesOf( gltf.scene )[ 0 ] ).levelsRefined, 0 );

	}

	// An AbortSignal aborted before COARSE arrives: the load itself rejects.
	{

		const coarseEnd = start; // hold every LEVEL byte and, below, the COARSE ones too
		const gate = gatedFetch( f.bin, 0, f.bin.length );
		gate.allowed = Math.floor( coarseEnd / 2 );
		const controller = new AbortController();
		const loading = load( text, { path, options: { progressive: { fetch: gate.fetch }, signal: controller.signal } } );
		await new Promise( ( r ) => setTimeout( r, 50 ) );
		controller.abort();
		await t.assert.rejects( loading, ( e ) => e.code === RULE_CODES.ABORTED );

	}

	// The mesh's geometry disposed: its refinement stops.
	{

		const gate = gatedFetch( f.bin, start, ends[ ends.length - 1 ] );
		const { gltf, plugin } = await load( text, { path, options: { progressive: { fetch: gate.fetch } } } );
		meshesOf( gltf.scene )[ 0 ].geometry.dispose();
		await t.assert.rejects( plugin.complete, ( e ) => e.code === RULE_CODES.ABORTED );
		t.assert.ok( gate.signals.some( ( s ) => s.aborted ), 'the request is aborted' );

	}

} );

test( 'progressive over a server without Range support: the whole .bin in one response', { skip }, async ( t ) => {

	const f = files();
	const fetch200 = async () => new Response( f.bin, { status: 200 } );
	const { gltf, plugin } = await load( readFileSync( f.gltf, 'utf8' ), { path: 'http://127.0.0.1/assets/', options: { progressive: { fetch: fetch200 } } } );
	await plugin.complete;
	t.assert.strictEqual( GLTFMorphPCACompression.getInfo( meshesOf( gltf.scene )[ 0 ] ).levelsRefined, LEVELS );

} );

test( 'progressive over a .glb: its JSON by range requests, then the BIN chunk streamed', { skip }, async ( t ) => {

	const src = cached( 'blob-p.glb', [ 'sample', '--frames', '30', '--resolution', '16' ] );
	const file = cached( 'blob-progressive.glb', [ 'pack', src, '--required', '--levels', String( LEVELS ) ] );
	const glb = new Uint8Array( readFileSync( file ) );
	const jsonLength = new DataView( glb.buffer, glb.byteOffset ).getUint32( 12, true );
	const json = JSON.parse( new TextDecoder().decode( glb.subarray( 20, 20 + jsonLength ) ) );
	const binStart = 20 + jsonLength + 8;
	const { start, ends } = levelRange( json );
	const gate = gatedFetch( glb, binStart + start, binStart + ends[ ends.length - 1 ] );
	const url = 'http://127.0.0.1/assets/blob.glb';
	const prefix = await fetchGLBPrefix( url, { fetch: gate.fetch } );
	t.assert.strictEqual( prefix.byteLength, 20 + jsonLength );
	const { gltf, plugin } = await load( prefix, { path: 'http://127.0.0.1/assets/', options: { progressive: { url, fetch: gate.fetch } } } );
	const mesh = meshesOf( gltf.scene )[ 0 ];
	t.assert.strictEqual( GLTFMorphPCACompression.getInfo( mesh ).levelsRefined, 0 );
	t.assert.ok( gate.requests.slice( 2 ).every( ( r ) => r[ 1 ] >= binStart ), 'only BIN chunk bytes after the JSON' );
	gate.release( binStart + ends[ ends.length - 1 ] );
	await plugin.complete;
	const { gltf: full } = await load( glb.buffer.slice( glb.byteOffset, glb.byteOffset + glb.byteLength ) );
	const times = clipTimes( full.animations[ 0 ] );
	const a = positionsAt( gltf, 0, times ), b = positionsAt( full, 0, times );
	a.forEach( ( s, i ) => t.assert.deepStrictEqual( Array.from( s.meshes[ 0 ] ), Array.from( b[ i ].meshes[ 0 ] ) ) );

} );

test( 'progressive, fallback form: the bytes after the buffer\'s fallback marker are never requested', { skip }, async ( t ) => {

	const src = cached( 'blob-p.glb', [ 'sample', '--frames', '30', '--resolution', '16' ] );
	const gltfFile = cached( 'blob-progressive-fallback.gltf', [ 'pack', src, '--fallback', '--levels', String( LEVELS ) ] );
	const json = JSON.parse( readFileSync( gltfFile, 'utf8' ) );
	const bin = new Uint8Array( readFileSync( join( dirname( gltfFile ), json.buffers[ 0 ].uri ) ) );
	const marker = json.buffers[ 0 ].extensions?.EXT_morph_pca_compression?.fallbackByteOffset;
	t.assert.ok( marker > 0 && marker < bin.length, `the writer marks the fallback data (${marker} of ${bin.length} bytes)` );
	const gate = gatedFetch( bin, 0, 0 );
	const { gltf, plugin } = await load( readFileSync( gltfFile, 'utf8' ), { path: 'http://127.0.0.1/assets/', options: { progressive: { fetch: gate.fetch } } } );
	await plugin.complete;
	t.assert.strictEqual( GLTFMorphPCACompression.getInfo( meshesOf( gltf.scene )[ 0 ] ).levelsRefined, LEVELS );
	t.assert.ok( gate.requests.length > 0 && gate.requests.every( ( [ , , to ] ) => to <= marker ), `requests ${JSON.stringify( gate.requests.map( ( r ) => r.slice( 1 ) ) )}, marker ${marker}` );
	// It plays the stream's decoded form: the same as the fallback data.
	const { gltf: reference } = await load( arrayBufferOf( cached( 'blob-progressive-fallback-unpacked.glb', [ 'unpack', gltfFile ] ) ), { decoder: false } );
	const times = clipTimes( gltf.animations[ 0 ] );
	const at = [ times[ 0 ], times[ 7 ], times[ times.length - 1 ] ];
	const a = positionsAt( gltf, 0, at ), b = positionsAt( reference, 0, at );
	for ( let i = 0; i < at.length; i ++ ) {

		const { difference, magnitude } = maxDifference( a[ i ].meshes[ 0 ], b[ i ].meshes[ 0 ] );
		t.assert.ok( difference <= tolerance( magnitude ), `t=${at[ i ]}: differs by ${difference}` );

	}

} );
