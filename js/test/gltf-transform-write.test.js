// The glTF-Transform writer of EXT_morph_pca_compression without the shared data (the spec's
// example files): an untouched mesh keeps its stream, a changed one is encoded again and reads
// back as what was written (within the codec's error), a document without a morph animation
// writes no extension, and the encoder refuses bad input with MorphpackEncodeError.
// Needs both wasm modules built (scripts/build-wasm.sh, scripts/build-wasm-encoder.sh).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { Document, NodeIO } from '@gltf-transform/core';
import { MorphpackDecoder } from 'morphpack';
import { EXTMorphPCACompression, MorphpackEncoder, MorphpackEncodeError, morphpack } from 'morphpack/gltf-transform';
import { REPO } from './fixtures-three/support.js';
import { parseGltf, morphStreams } from './helpers/gltf.js';

await Promise.all( [ MorphpackDecoder.ready, MorphpackEncoder.ready ] );
const io = new NodeIO().registerExtensions( [ EXTMorphPCACompression ] ).registerDependencies( {
	'morphpack.decoder': MorphpackDecoder, 'morphpack.encoder': MorphpackEncoder,
} );
const EXAMPLE = join( REPO, 'spec/examples/sample-required.gltf' );

const streams = ( bytes ) => morphStreams( parseGltf( bytes ) ).map( ( s ) => [ s.header, ...s.sections ].map( ( b ) => Buffer.from( b ) ) );

// Positions of primitive 0 at keyframe k: base + sum of w_t target_t (f64).
function frame( doc, k ) {

	const mesh = doc.getRoot().listMeshes()[ 0 ], p = mesh.listPrimitives()[ 0 ];
	const sampler = doc.getRoot().listAnimations()[ 0 ].listSamplers()[ 0 ];
	const w = sampler.getOutput().getArray(), T = p.listTargets().length;
	const out = Float64Array.from( p.getAttribute( 'POSITION' ).getArray() );
	p.listTargets().forEach( ( t, i ) => {

		const a = t.getAttribute( 'POSITION' ).getArray();
		for ( let j = 0; j < out.length; j ++ ) out[ j ] += w[ k * T + i ] * a[ j ];

	} );
	return out;

}

test( 'an untouched mesh keeps its sections; a changed one is encoded again and reads back as changed', async () => {

	const original = await io.read( EXAMPLE );
	const kept = await io.writeBinary( original );
	const source = morphStreams( parseGltf( readFileSync( EXAMPLE ), { loadUri: ( u ) => new Uint8Array( readFileSync( join( dirname( EXAMPLE ), u ) ) ) } ) ).map( ( s ) => [ s.header, ...s.sections ].map( ( b ) => Buffer.from( b ) ) );
	assert.deepEqual( streams( kept ), source );

	// Move the whole animation by 0.5 on x: base POSITION changes, so the mesh is re-encoded.
	const doc = await io.read( EXAMPLE );
	const pos = doc.getRoot().listMeshes()[ 0 ].listPrimitives()[ 0 ].getAttribute( 'POSITION' );
	const before = frame( doc, 3 );
	const a = pos.getArray().slice();
	for ( let i = 0; i < a.length; i += 3 ) a[ i ] += 0.5;
	pos.setArray( a );
	const moved = await io.writeBinary( doc );
	assert.notDeepEqual( streams( moved ), source, 'a changed mesh gets a new stream' );
	const back = await io.readBinary( moved );
	const after = frame( back, 3 );
	let diag = 0;
	for ( let i = 0; i < before.length; i ++ ) diag = Math.max( diag, Math.abs( before[ i ] ) );
	// The re-encoded vertex order may differ (CONNECTIVITY): compare the sorted x coordinates.
	const xs = ( f, d ) => Array.from( f ).filter( ( _, i ) => i % 3 === 0 ).map( ( x ) => x + d ).sort( ( p, q ) => p - q );
	const x0 = xs( before, 0.5 ), x1 = xs( after, 0 );
	for ( let i = 0; i < x0.length; i ++ ) assert.ok( Math.abs( x0[ i ] - x1[ i ] ) < 0.05 * ( 1 + diag ), `x ${i}: ${x0[ i ]} vs ${x1[ i ]}` );
	const e = parseGltf( moved ).json;
	assert.ok( e.extensionsRequired.includes( 'EXT_morph_pca_compression' ) );

} );

test( 'with fallback, an untouched mesh keeps its sections and gets its decoded form in buffer views, after them', async () => {

	const file = join( REPO, 'spec/examples/sample-fallback.gltf' );
	const doc = await io.read( file );
	doc.getRoot().listExtensionsUsed().find( ( e ) => e.extensionName === 'EXT_morph_pca_compression' ).setRequired( false ).setEncoderOptions( { fallback: true } );
	const bytes = await io.writeBinary( doc );
	const json = parseGltf( bytes ).json;
	assert.equal( json.extensionsRequired, undefined, 'not required' );
	const marker = json.buffers[ 0 ].extensions.EXT_morph_pca_compression.fallbackByteOffset;
	const streamsOf = ( b ) => morphStreams( parseGltf( b ) ).map( ( s ) => [ s.header, ...s.sections ].map( ( x ) => Buffer.from( x ) ) );
	assert.deepEqual( streamsOf( bytes ), streamsOf( await io.writeBinary( await io.read( file ) ) ) );
	// A reader without the extension sees the decoded form that the extension decodes.
	const plain = await new NodeIO().readBinary( bytes );
	const decoded = await io.read( file );
	const a = plain.getRoot().listMeshes()[ 0 ].listPrimitives()[ 0 ], b = decoded.getRoot().listMeshes()[ 0 ].listPrimitives()[ 0 ];
	assert.deepEqual( a.getAttribute( 'POSITION' ).getArray(), b.getAttribute( 'POSITION' ).getArray() );
	a.listTargets().forEach( ( t, i ) => assert.deepEqual( t.getAttribute( 'POSITION' ).getArray(), b.listTargets()[ i ].getAttribute( 'POSITION' ).getArray() ) );
	// Every decoded-form view starts at or after the marker; the sections before it.
	const s = json.meshes[ 0 ].extensions.EXT_morph_pca_compression.sections;
	for ( const v of [ s.header, s.connectivity, s.basis, s.grouping, s.coarse, ...s.levels ].filter( ( x ) => x !== undefined ) ) assert.ok( json.bufferViews[ v ].byteOffset + json.bufferViews[ v ].byteLength <= marker );
	const prim = json.meshes[ 0 ].primitives[ 0 ];
	for ( const acc of [ prim.attributes.POSITION, ...prim.targets.map( ( t ) => t.POSITION ) ] ) assert.ok( json.bufferViews[ json.accessors[ acc ].bufferView ].byteOffset >= marker );

} );

test( 'with fallback, a stream with CONNECTIVITY is encoded again with plain indices (spec 4: no fallback form)', async () => {

	const doc = await io.read( join( REPO, 'spec/examples/sample-required.gltf' ) );
	doc.getRoot().listExtensionsUsed().find( ( e ) => e.extensionName === 'EXT_morph_pca_compression' ).setRequired( false ).setEncoderOptions( { fallback: true } );
	const json = parseGltf( await io.writeBinary( doc ) ).json;
	const e = json.meshes[ 0 ].extensions.EXT_morph_pca_compression;
	assert.equal( e.sections.connectivity, undefined );
	assert.deepEqual( e.streamFeatures, [] );
	assert.equal( json.extensionsRequired, undefined );
	assert.ok( json.accessors[ json.meshes[ 0 ].primitives[ 0 ].indices ].bufferView !== undefined, 'plain indices' );

} );

test( 'a document without a morph animation writes no extension', async () => {

	const doc = new Document();
	const buffer = doc.createBuffer();
	const prim = doc.createPrimitive().setAttribute( 'POSITION', doc.createAccessor().setType( 'VEC3' ).setArray( new Float32Array( [ 0, 0, 0, 1, 0, 0, 0, 1, 0 ] ) ).setBuffer( buffer ) );
	doc.createScene().addChild( doc.createNode().setMesh( doc.createMesh().addPrimitive( prim ) ) );
	await doc.transform( morphpack() );
	const json = parseGltf( await io.writeBinary( doc ) ).json;
	assert.equal( json.extensionsUsed, undefined );
	assert.equal( json.extensionsRequired, undefined );

} );

test( 'the encoder refuses bad input and options by name', () => {

	const ok = { positions: new Float32Array( 9 * 2 ), vertexCount: 3, frameCount: 2, triangles: new Uint32Array( [ 0, 1, 2 ] ) };
	const cases = [
		[ { ...ok, positions: new Float32Array( 5 ) }, {}, /positions/ ],
		[ { ...ok, vertexCount: 0 }, {}, /vertexCount/ ],
		[ ok, { targetKG: - 1 }, /targetKG/ ],
		[ ok, { targetKG: 0.1, maxError: 0.1 }, /exclude/ ],
		[ ok, { basis: 0 }, /basis/ ],
		[ ok, { levels: 1.5 }, /levels/ ],
		[ { ...ok, triangles: new Uint32Array( [ 0, 1, 7 ] ) }, {}, /encode:/ ],
		[ { ...ok, positions: new Float32Array( 18 ).fill( NaN ) }, {}, /encode:/ ],
	];
	for ( const [ mesh, options, re ] of cases ) {

		assert.throws( () => MorphpackEncoder.encode( mesh, options ), ( e ) => e instanceof MorphpackEncodeError && re.test( e.message ), JSON.stringify( options ) );

	}

	assert.throws( () => morphpack( { targetKg: 0.1 } ), /unknown option 'targetKg'/ );

} );
