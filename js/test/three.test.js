// The three.js plugin in Node (GLTFLoader.parse, no WebGL) on generated files: playback against
// `morphpack unpack`'s decoded form, the two paths, bounds, normals, the fallback / required /
// no-decoder behaviours. Needs the native CLI (build/gltf-tools/morphpack) to make the files.
import { test } from 'node:test';
import { readFileSync } from 'node:fs';
import { AnimationMixer, Vector3 } from 'three';
import { MorphpackDecoder } from 'morphpack';
import { GLTFMorphPCACompression, RULE_CODES, transportNormals, frameBox } from 'morphpack/three';
import { arrayBufferOf, cached, checkBounds, comparePlayback, haveCli, load, meshesOf, positionsAt, clipTimes } from './fixtures-three/support.js';

const skip = haveCli ? false : 'needs the native morphpack CLI (build/gltf-tools/morphpack)';

function sample( name, args ) {

	return cached( name, [ 'sample', ...args ] );

}

function files() {

	const src = sample( 'blob.glb', [ '--frames', '24', '--resolution', '10' ] );
	const required = cached( 'blob-required.glb', [ 'pack', src, '--required', '--levels', '2' ] );
	const fallback = cached( 'blob-fallback.glb', [ 'pack', src, '--fallback', '--levels', '2' ] );
	// The earlier form (extension version 1: no decodedForm, integer targets, zero rest weights).
	const legacy = cached( 'blob-legacy.glb', [ 'pack', src, '--required', '--legacy-form', '--levels', '2' ] );
	return {
		src, required, fallback, legacy,
		requiredUnpacked: cached( 'blob-required-unpacked.glb', [ 'unpack', required ] ),
		legacyUnpacked: cached( 'blob-legacy-unpacked.glb', [ 'unpack', legacy ] ),
		fallbackUnpacked: cached( 'blob-fallback-unpacked.glb', [ 'unpack', fallback ] ),
	};

}

test( 'a packed file plays like its unpacked form, on both paths', { skip }, async ( t ) => {

	const f = files();
	const { gltf: reference } = await load( arrayBufferOf( f.requiredUnpacked ), { decoder: false } );
	for ( const path of [ 'morph', 'cpu' ] ) {

		const { gltf, plugin } = await load( arrayBufferOf( f.required ), { options: { path, normals: 'static' } } );
		t.assert.strictEqual( plugin.active, true );
		const mesh = meshesOf( gltf.scene )[ 0 ];
		t.assert.strictEqual( GLTFMorphPCACompression.getInfo( mesh ).path, path );
		t.assert.strictEqual( Boolean( mesh.geometry.morphAttributes.position ), path === 'morph' );
		comparePlayback( t, gltf, reference, { frames: 24 } );
		// Between keyframes too (LINEAR weights: the decoded positions interpolate linearly).
		const times = clipTimes( gltf.animations[ 0 ] );
		const mid = [ 0.5 * ( times[ 3 ] + times[ 4 ] ), 0.3 * times[ 10 ] + 0.7 * times[ 11 ] ];
		const a = positionsAt( gltf, 0, mid ), b = positionsAt( reference, 0, mid );
		for ( let i = 0; i < mid.length; i ++ ) {

			let d = 0;
			a[ i ].meshes[ 0 ].forEach( ( v, j ) => d = Math.max( d, Math.abs( v - b[ i ].meshes[ 0 ][ j ] ) ) );
			t.assert.ok( d < 1e-4, `${path}: t=${mid[ i ]} differs by ${d}` );

		}

	}

} );

test( 'bounds come from every decoded frame, not from the target min/max', { skip }, async ( t ) => {

	const f = files();
	for ( const path of [ 'morph', 'cpu' ] ) {

		const { gltf } = await load( arrayBufferOf( f.required ), { options: { path } } );
		checkBounds( t, gltf );

	}

	// What three.js makes of the unpacked form alone: with the version 2 scaling (spec 2.1) the
	// box it derives from min/max is the animated box up to a pad (it was far too large with the
	// earlier form's integer targets). The plugin's is the animated box in both forms.
	const { gltf } = await load( arrayBufferOf( f.required ) );
	const r1 = meshesOf( gltf.scene )[ 0 ].geometry.boundingSphere.radius;
	const { gltf: plain } = await load( arrayBufferOf( f.requiredUnpacked ), { decoder: false } );
	const r0 = meshesOf( plain.scene )[ 0 ].geometry.boundingSphere.radius;
	t.assert.ok( r0 >= r1 * ( 1 - 1e-3 ) && r0 < 1.01 * r1, `version 2: three.js's own sphere ${r0}, ours ${r1}` );
	const { gltf: legacy } = await load( arrayBufferOf( f.legacy ) );
	checkBounds( t, legacy );

} );

// A GLB with its JSON chunk replaced by edit(json) (the BIN chunk kept as it is).
function editGlb( buffer, edit ) {

	const u8 = new Uint8Array( buffer );
	const dv = new DataView( buffer );
	const jsonLength = dv.getUint32( 12, true );
	const json = JSON.parse( new TextDecoder().decode( u8.subarray( 20, 20 + jsonLength ) ) );
	edit( json );
	let text = JSON.stringify( json );
	while ( text.length % 4 ) text += ' ';
	const jsonBytes = new TextEncoder().encode( text );
	const rest = u8.subarray( 20 + jsonLength );
	const out = new Uint8Array( 20 + jsonBytes.length + rest.length );
	const ov = new DataView( out.buffer );
	out.set( u8.subarray( 0, 12 ) );
	ov.setUint32( 8, out.length, true );
	ov.setUint32( 12, jsonBytes.length, true );
	ov.setUint32( 16, 0x4e4f534a, true );
	out.set( jsonBytes, 20 );
	out.set( rest, 20 + jsonBytes.length );
	return out.buffer;

}

test( 'the whole stream\'s box is the file\'s animatedMin / animatedMax; without them, the same box from the frames', { skip }, async ( t ) => {

	const f = files();
	const bytes = arrayBufferOf( f.required );
	const boxOf = async ( buffer ) => meshesOf( ( await load( buffer ) ).gltf.scene )[ 0 ].geometry.boundingBox;
	let own;
	// The file's box, and the same file with it widened by a quarter of its size on each side
	// (R29 holds still: it contains the positions, only validate checks how tightly) or removed.
	const variant = ( edit ) => editGlb( bytes.slice( 0 ), ( json ) => {

		const e = json.meshes[ 0 ].extensions.EXT_morph_pca_compression;
		own = { min: e.primitives[ 0 ].animatedMin.slice(), max: e.primitives[ 0 ].animatedMax.slice() };
		for ( const p of e.primitives ) edit( p );

	} );
	const wide = variant( ( p ) => {

		const lo = p.animatedMin, hi = p.animatedMax;
		p.animatedMin = lo.map( ( v, i ) => v - 0.25 * ( hi[ i ] - lo[ i ] ) );
		p.animatedMax = hi.map( ( v, i ) => v + 0.25 * ( hi[ i ] - lo[ i ] ) );

	} );
	const none = variant( ( p ) => {

		delete p.animatedMin;
		delete p.animatedMax;

	} );
	const fromFile = await boxOf( bytes ), fromWide = await boxOf( wide ), fromFrames = await boxOf( none );
	// Section 10's tolerance, twice: once for the float32 box, once for the plugin's widening.
	const M = Math.max( ...fromWide.min.toArray().map( Math.abs ), ...fromWide.max.toArray().map( Math.abs ) );
	const tol = 2 * 2 ** - 16 * ( 1 + M );
	for ( let i = 0; i < 3; i ++ ) {

		const lo = Math.fround( own.min[ i ] ), hi = Math.fround( own.max[ i ] ), q = 0.25 * ( hi - lo );
		// The plugin takes the file's box (widened by section 10's tolerance only) ...
		t.assert.ok( Math.abs( fromWide.min.getComponent( i ) - ( lo - q ) ) <= tol, `axis ${i}: min ${fromWide.min.getComponent( i )}, the file's ${lo - q}` );
		t.assert.ok( Math.abs( fromWide.max.getComponent( i ) - ( hi + q ) ) <= tol, `axis ${i}: max ${fromWide.max.getComponent( i )}, the file's ${hi + q}` );
		// ... which, as packed, is the box computed from the frames.
		t.assert.ok( Math.abs( fromFile.min.getComponent( i ) - fromFrames.min.getComponent( i ) ) <= tol, `axis ${i}: min ${fromFile.min.getComponent( i )} vs ${fromFrames.min.getComponent( i )} from the frames` );
		t.assert.ok( Math.abs( fromFile.max.getComponent( i ) - fromFrames.max.getComponent( i ) ) <= tol, `axis ${i}: max ${fromFile.max.getComponent( i )} vs ${fromFrames.max.getComponent( i )} from the frames` );

	}

	checkBounds( t, ( await load( bytes ) ).gltf );
	checkBounds( t, ( await load( none ) ).gltf );

} );

test( 'a file of the earlier form (no decodedForm) plays like its unpacked form, on every path', { skip }, async ( t ) => {

	const f = files();
	const { gltf: reference } = await load( arrayBufferOf( f.legacyUnpacked ), { decoder: false } );
	for ( const path of [ 'morph', 'cpu' ] ) {

		const { gltf, plugin } = await load( arrayBufferOf( f.legacy ), { options: { path, normals: 'static', validate: true } } );
		t.assert.strictEqual( plugin.active, true );
		const mesh = meshesOf( gltf.scene )[ 0 ];
		if ( path === 'morph' ) {

			// The earlier form's decoded form: integer basis targets, unit mean targets.
			const targets = mesh.geometry.morphAttributes.position;
			const K = GLTFMorphPCACompression.getInfo( mesh ).basisCount;
			t.assert.ok( targets[ 0 ].array.every( ( v ) => Number.isInteger( v ) ) );
			t.assert.strictEqual( targets[ 3 * K ].array[ 0 ], 1 );
			t.assert.ok( mesh.morphTargetInfluences.every( ( w ) => w === 0 ), 'rest weights all zero' );

		}

		comparePlayback( t, gltf, reference, { frames: 24 } );

	}

} );

test( 'version 2: targets q 2^e and D, rest weights -c/D, the same positions as the unpacked file', { skip }, async ( t ) => {

	const f = files();
	const { gltf: plain } = await load( arrayBufferOf( f.requiredUnpacked ), { decoder: false } );
	const { gltf } = await load( arrayBufferOf( f.required ), { options: { path: 'morph' } } );
	const a = meshesOf( gltf.scene )[ 0 ], b = meshesOf( plain.scene )[ 0 ];
	// `morphpack unpack` writes the decoded form of section 2: the plugin holds the same data.
	const close = ( x, y, what ) => {

		let d = 0, m = 0;
		for ( let i = 0; i < x.length; i ++ ) {

			d = Math.max( d, Math.abs( x[ i ] - y[ i ] ) );
			m = Math.max( m, Math.abs( y[ i ] ) );

		}

		t.assert.ok( d <= Math.pow( 2, - 16 ) * ( 1 + m ), `${what}: differs by ${d}` );

	};

	close( a.geometry.attributes.position.array, b.geometry.attributes.position.array, 'base POSITION' );
	const ta = a.geometry.morphAttributes.position, tb = b.geometry.morphAttributes.position;
	t.assert.strictEqual( ta.length, tb.length );
	for ( let i = 0; i < ta.length; i ++ ) t.assert.deepStrictEqual( Array.from( ta[ i ].array ), Array.from( tb[ i ].array ), `target ${i} exact` );
	close( a.morphTargetInfluences, b.morphTargetInfluences, 'rest weights' );
	t.assert.ok( a.morphTargetInfluences.slice( -3 ).some( ( w ) => w !== 0 ), 'the rest weights bring the centred base back to frame 0' );
	close( gltf.animations[ 0 ].tracks[ 0 ].values, plain.animations[ 0 ].tracks[ 0 ].values, 'clip weights' );

} );

test( 'streamFeatures: a feature the decoder lacks is refused from the JSON alone', { skip }, async ( t ) => {

	const f = files();
	const calls = [];
	// A decoder that implements no bitstream feature, and records what it is asked to decode.
	const decoder = {
		supported: true, ready: MorphpackDecoder.ready, features: [],
		readHeader: ( h ) => ( calls.push( 'readHeader' ), MorphpackDecoder.readHeader( h ) ),
		createStream: ( h, tri ) => ( calls.push( 'createStream' ), MorphpackDecoder.createStream( h, tri ) ),
	};
	const json = ( file ) => {

		const bytes = new Uint8Array( readFileSync( file ) );
		const n = new DataView( bytes.buffer ).getUint32( 12, true );
		return JSON.parse( new TextDecoder().decode( bytes.subarray( 20, 20 + n ) ) );

	};

	const features = json( f.required ).meshes[ 0 ].extensions.EXT_morph_pca_compression.streamFeatures;
	t.assert.ok( features.length > 0, `the required file uses features (${features})` );
	await t.assert.rejects( load( arrayBufferOf( f.required ), { decoder } ), ( e ) => e.code === RULE_CODES.STREAM_FEATURES_MISMATCH && /lacks/.test( e.message ) );
	t.assert.deepStrictEqual( calls, [], 'no section was decoded' );
	// Not required: the plugin stands aside and the fallback plays (static-table coding, A.16).
	const fast = cached( 'blob-fallback-fast.glb', [ 'pack', f.src, '--fallback', '--fast-decode', '--levels', '2' ] );
	t.assert.deepStrictEqual( json( fast ).meshes[ 0 ].extensions.EXT_morph_pca_compression.streamFeatures, [ 'staticTables' ] );
	const { gltf, plugin: standing } = await load( arrayBufferOf( fast ), { decoder } );
	t.assert.strictEqual( standing.active, false );
	t.assert.deepStrictEqual( calls, [], 'no section was decoded' );
	const { gltf: reference } = await load( arrayBufferOf( cached( 'blob-fallback-fast-unpacked.glb', [ 'unpack', fast ] ) ), { decoder: false } );
	comparePlayback( t, gltf, reference, { frames: 6 } );
	t.assert.strictEqual( ( await load( arrayBufferOf( fast ), { decoder: { ...decoder, features: [ 'staticTables' ] } } ) ).plugin.active, true );

	// With every feature it decodes.
	const { plugin } = await load( arrayBufferOf( f.required ), { decoder: { ...decoder, features: [ 'connectivity', 'staticTables' ] } } );
	t.assert.strictEqual( plugin.active, true );

} );

test( 'the path follows the morph target limit (maxMorphTargets)', { skip }, async ( t ) => {

	const f = files();
	const K = JSON.parse( readFileSync( f.required ).subarray( 20, 20 + readFileSync( f.required ).readUInt32LE( 12 ) ).toString() ).meshes[ 0 ].extensions.EXT_morph_pca_compression.basisCount;
	const T = 3 * K + 3;
	const { gltf: reference } = await load( arrayBufferOf( f.requiredUnpacked ), { decoder: false } );
	for ( const [ limit, path ] of [ [ T, 'morph' ], [ T - 1, 'cpu' ] ] ) {

		const { gltf } = await load( arrayBufferOf( f.required ), { options: { maxMorphTargets: limit, normals: 'static' } } );
		const mesh = meshesOf( gltf.scene )[ 0 ];
		t.assert.strictEqual( GLTFMorphPCACompression.getInfo( mesh ).path, path, `limit ${limit}, ${T} targets` );
		if ( path === 'cpu' ) t.assert.strictEqual( mesh.geometry.morphAttributes.position, undefined, 'no morph texture beyond the limit' );
		t.assert.strictEqual( mesh.morphTargetInfluences.length, T, 'the mixer still drives 3K + 3 influences' );
		comparePlayback( t, gltf, reference, { frames: 6 } );

	}

	// A renderer's limits: the smaller of array-texture layers and vertex uniforms - 64.
	const renderer = { capabilities: { maxVertexUniforms: T + 64 - 1 }, getContext: () => ( { MAX_ARRAY_TEXTURE_LAYERS: 0x88FF, getParameter: ( p ) => p === 0x88FF ? 2048 : 1024 } ) };
	const { gltf } = await load( arrayBufferOf( f.required ), { options: { renderer, normals: 'static' } } );
	t.assert.strictEqual( GLTFMorphPCACompression.getInfo( meshesOf( gltf.scene )[ 0 ] ).path, 'cpu' );

} );

test( 'normals: rest normals turned with the smooth normals of the primitive\'s triangles, per frame', { skip }, async ( t ) => {

	const f = files();
	const { gltf } = await load( arrayBufferOf( f.required ) ); // normals 'auto'
	const mesh = meshesOf( gltf.scene )[ 0 ];
	t.assert.strictEqual( GLTFMorphPCACompression.getInfo( mesh ).normals, 'transport' );
	t.assert.strictEqual( GLTFMorphPCACompression.getInfo( mesh ).path, 'cpu' );
	const rest = Float32Array.from( mesh.geometry.attributes.normal.array );
	const times = clipTimes( gltf.animations[ 0 ] );
	positionsAt( gltf, 0, [ times[ 0 ] ] );
	const n0 = Float32Array.from( mesh.geometry.attributes.normal.array );
	let d0 = 0;
	n0.forEach( ( v, i ) => d0 = Math.max( d0, Math.abs( v - rest[ i ] ) ) );
	t.assert.ok( d0 < 1e-5, `at frame 0 the normals are the file's (${d0})` );
	// At a deformed frame: close to the smooth normals of that frame's positions (the sample's
	// normals are smooth), and far from the rest normals where the surface turned.
	positionsAt( gltf, 0, [ times[ 12 ] ] );
	const g = mesh.geometry;
	const n = g.attributes.normal.array;
	const smooth = g.clone();
	smooth.deleteAttribute( 'normal' );
	smooth.computeVertexNormals();
	const s = smooth.attributes.normal.array;
	let meanTransport = 0, meanRest = 0;
	const N = g.attributes.position.count;
	for ( let i = 0; i < N; i ++ ) {

		const a = new Vector3( n[ 3 * i ], n[ 3 * i + 1 ], n[ 3 * i + 2 ] );
		t.assert.ok( Math.abs( a.length() - 1 ) < 1e-4, 'unit normals' );
		const b = new Vector3( s[ 3 * i ], s[ 3 * i + 1 ], s[ 3 * i + 2 ] ).normalize();
		const r = new Vector3( rest[ 3 * i ], rest[ 3 * i + 1 ], rest[ 3 * i + 2 ] );
		meanTransport += a.angleTo( b ) / N;
		meanRest += r.angleTo( b ) / N;

	}

	const deg = 180 / Math.PI;
	t.assert.ok( meanTransport * deg < 0.5 * meanRest * deg, `transport ${meanTransport * deg} deg, rest ${meanRest * deg} deg from the frame's smooth normals` );
	// The rotation that takes a to b takes a itself exactly to b, and keeps unit length.
	const a0 = new Vector3( 0, 0, 1 ), b0 = a0.clone().applyAxisAngle( new Vector3( 1, 2, 3 ).normalize(), 0.7 );
	const out = new Float32Array( 3 );
	transportNormals( new Float32Array( a0.toArray() ), new Uint32Array( [ 0 ] ), new Float32Array( a0.toArray() ), new Float32Array( b0.toArray() ), out );
	t.assert.ok( new Vector3( ...out ).distanceTo( b0 ) < 1e-6 );
	transportNormals( new Float32Array( [ 0.6, 0.8, 0 ] ), new Uint32Array( [ 0 ] ), new Float32Array( a0.toArray() ), new Float32Array( b0.toArray() ), out );
	t.assert.ok( Math.abs( new Vector3( ...out ).length() - 1 ) < 1e-6 );

} );

test( 'a file without the extension loads as without the plugin', { skip }, async ( t ) => {

	const f = files();
	const { gltf: a, plugin } = await load( arrayBufferOf( f.src ) );
	const { gltf: b } = await load( arrayBufferOf( f.src ), { decoder: false } );
	t.assert.strictEqual( plugin.active, false );
	comparePlayback( t, a, b, { frames: 4 } );
	await plugin.complete;

} );

test( 'fallback form: without a decoder the fallback plays; with one the stream is decoded', { skip }, async ( t ) => {

	const f = files();
	const { gltf: reference } = await load( arrayBufferOf( f.fallbackUnpacked ), { decoder: false } );
	const none = await load( arrayBufferOf( f.fallback ), { decoder: null } );
	t.assert.strictEqual( none.plugin.active, false );
	t.assert.strictEqual( GLTFMorphPCACompression.getInfo( meshesOf( none.gltf.scene )[ 0 ] ), null );
	comparePlayback( t, none.gltf, reference, { frames: 6 } );
	const unsupported = await load( arrayBufferOf( f.fallback ), { decoder: { supported: false, ready: Promise.resolve() } } );
	t.assert.strictEqual( unsupported.plugin.active, false );
	const decoded = await load( arrayBufferOf( f.fallback ), { options: { validate: true } } );
	t.assert.strictEqual( decoded.plugin.active, true );
	comparePlayback( t, decoded.gltf, reference, { frames: 6 } );

} );

test( 'required form without a decoder: the load rejects (as EXT_meshopt_compression does)', { skip }, async ( t ) => {

	const f = files();
	for ( const decoder of [ null, { supported: false, ready: Promise.resolve() } ] ) {

		await t.assert.rejects( load( arrayBufferOf( f.required ), { decoder } ), ( e ) => e.code === RULE_CODES.DECODER_MISSING && /decoder/.test( e.message ) );

	}

} );

test( 'a mesh used by two nodes: both instances play', { skip }, async ( t ) => {

	const f = files();
	const bytes = new Uint8Array( readFileSync( f.required ) );
	// Add a second node with the same mesh, and a channel driving it, to the JSON chunk.
	const jsonLength = new DataView( bytes.buffer ).getUint32( 12, true );
	const json = JSON.parse( new TextDecoder().decode( bytes.subarray( 20, 20 + jsonLength ) ) );
	const meshNode = json.nodes.findIndex( ( n ) => n.mesh === 0 );
	json.nodes.push( { mesh: 0, name: 'second', translation: [ 5, 0, 0 ] } );
	json.scenes[ json.scene || 0 ].nodes.push( json.nodes.length - 1 );
	const anim = json.animations[ 0 ];
	const ch = anim.channels.find( ( c ) => c.target.node === meshNode );
	anim.channels.push( { sampler: ch.sampler, target: { node: json.nodes.length - 1, path: 'weights' } } );
	const text = new TextEncoder().encode( JSON.stringify( json ) );
	const padded = ( text.length + 3 ) & ~ 3;
	const bin = bytes.subarray( 20 + jsonLength );
	const out = new Uint8Array( 20 + padded + bin.length );
	const dv = new DataView( out.buffer );
	out.set( bytes.subarray( 0, 12 ) );
	dv.setUint32( 8, out.length, true );
	dv.setUint32( 12, padded, true );
	dv.setUint32( 16, 0x4E4F534A, true );
	out.fill( 0x20, 20, 20 + padded );
	out.set( text, 20 );
	out.set( bin, 20 + padded );
	const { gltf } = await load( out.buffer, { options: { path: 'cpu', normals: 'static' } } );
	const meshes = meshesOf( gltf.scene );
	t.assert.strictEqual( meshes.length, 2 );
	t.assert.strictEqual( meshes[ 0 ].geometry, meshes[ 1 ].geometry );
	const times = clipTimes( gltf.animations[ 0 ] );
	const p = positionsAt( gltf, 0, [ times[ 7 ] ] )[ 0 ].meshes;
	t.assert.deepStrictEqual( Array.from( p[ 0 ] ), Array.from( p[ 1 ] ) );
	t.assert.ok( meshes[ 1 ].updateMatrixWorld.__morphpack, 'the clone is driven too' );
	// As the renderer does before it uploads attributes: the matrices update evaluates the frame.
	const mixer = new AnimationMixer( gltf.scene );
	mixer.clipAction( gltf.animations[ 0 ] ).play();
	mixer.setTime( times[ 9 ] );
	gltf.scene.updateMatrixWorld();
	const q = meshes[ 0 ].geometry.attributes.position.array.slice();
	const expected = positionsAt( gltf, 0, [ times[ 9 ] ] )[ 0 ].meshes[ 0 ];
	t.assert.ok( q.every( ( v, i ) => Math.abs( v - expected[ i ] ) < 1e-6 ), 'scene.updateMatrixWorld() evaluates the current frame' );

} );

test( 'Node without WebGL: decoder and plugin import, parse gives geometry and animation', { skip }, async ( t ) => {

	await MorphpackDecoder.ready;
	const f = files();
	const { gltf } = await load( arrayBufferOf( f.required ) );
	t.assert.ok( gltf.animations.length >= 1 );
	t.assert.ok( meshesOf( gltf.scene )[ 0 ].geometry.index.count > 0 );

} );

test( 'frameBox equals the box of every vertex at every frame (random decoded forms)', ( t ) => {

	// A small deterministic generator (no dependence on Math.random).
	let seed = 12345;
	const rand = () => ( seed = ( seed * 1103515245 + 12345 ) >>> 0 ) / 2 ** 32;
	for ( const [ V, K, F ] of [ [ 1, 1, 1 ], [ 7, 1, 5 ], [ 40, 3, 9 ], [ 60, 5, 17 ], [ 200, 20, 33 ], [ 300, 40, 70 ] ] ) {

		const mean = Float32Array.from( { length: 3 * F }, ( _, i ) => 10 * Math.sin( i ) );
		// Energy falling with k, as in a PCA basis; q integers of falling size.
		const basis = Float32Array.from( { length: K * 3 * F }, ( _, i ) => ( rand() - 0.5 ) / ( 1 + Math.floor( i / ( 3 * F ) ) ) );
		const q = Float32Array.from( { length: V * K }, ( _, i ) => Math.round( ( rand() - 0.5 ) * 4000 / ( 1 + ( i % K ) ) ) );
		const s = 0.003;
		// Every vertex, and every other vertex.
		for ( const verts of [ Uint32Array.from( { length: V }, ( _, i ) => i ), Uint32Array.from( { length: Math.ceil( V / 2 ) }, ( _, i ) => 2 * i ) ] ) {

			const lo = [ Infinity, Infinity, Infinity ], hi = [ - Infinity, - Infinity, - Infinity ];
			for ( const v of verts ) for ( let g = 0; g < F; g ++ ) for ( let a = 0; a < 3; a ++ ) {

				let p = mean[ a * F + g ];
				for ( let k = 0; k < K; k ++ ) p += q[ v * K + k ] * s * basis[ k * 3 * F + a * F + g ];
				lo[ a ] = Math.min( lo[ a ], p ); hi[ a ] = Math.max( hi[ a ], p );

			}

			const box = frameBox( mean, basis, q, K, F, s, verts );
			for ( let a = 0; a < 3; a ++ ) {

				const eps = 1e-9 * ( 1 + Math.abs( lo[ a ] ) + Math.abs( hi[ a ] ) );
				t.assert.ok( Math.abs( box.min[ a ] - lo[ a ] ) <= eps, `V ${V} K ${K} F ${F} (${verts.length} vertices): min[${a}] ${box.min[ a ]}, every frame ${lo[ a ]}` );
				t.assert.ok( Math.abs( box.max[ a ] - hi[ a ] ) <= eps, `V ${V} K ${K} F ${F} (${verts.length} vertices): max[${a}] ${box.max[ a ]}, every frame ${hi[ a ]}` );

			}

		}

	}

} );
