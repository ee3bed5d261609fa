// The glTF-Transform reader of EXT_morph_pca_compression on damaged files, the cases of
// decoder-robustness.test.js in glTF form, on spec/examples/sample-required (CONNECTIVITY,
// 2 levels) and sample-fallback (plain indices): every truncation prefix of every section,
// corrupted bytes (with and without the CRC fixed), sections out of order, trailing bytes, a
// future version, a header declaring a huge stream, and damaged JSON (counts, views, clips,
// features, decoded form, vertex map). Every time a MorphpackFileError naming the field, never
// a trap or another exception, and the reader still reads the intact file afterwards.
// Needs the wasm decoder built (scripts/build-wasm.sh); nothing outside the repository.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { NodeIO } from '@gltf-transform/core';
import { MorphpackDecoder } from 'morphpack';
import { EXTMorphPCACompression, MorphpackEncoder, MorphpackFileError } from 'morphpack/gltf-transform';
import { REPO } from './fixtures-three/support.js';

await Promise.all( [ MorphpackDecoder.ready, MorphpackEncoder.ready ] );
const io = new NodeIO().registerExtensions( [ EXTMorphPCACompression ] ).registerDependencies( {
	'morphpack.decoder': MorphpackDecoder, 'morphpack.encoder': MorphpackEncoder,
} );
const EXT = 'EXT_morph_pca_compression';

function load( name ) {

	const dir = join( REPO, 'spec/examples' );
	const json = JSON.parse( readFileSync( join( dir, `${name}.gltf` ), 'utf8' ) );
	const bin = new Uint8Array( readFileSync( join( dir, json.buffers[ 0 ].uri ) ) );
	delete json.buffers[ 0 ].uri;
	return { json, bin };

}

function glb( { json, bin } ) {

	const j = new TextEncoder().encode( JSON.stringify( json ) );
	const jl = ( j.length + 3 ) & ~ 3, bl = ( bin.length + 3 ) & ~ 3;
	const out = new Uint8Array( 12 + 8 + jl + 8 + bl );
	const dv = new DataView( out.buffer );
	dv.setUint32( 0, 0x46546c67, true ); dv.setUint32( 4, 2, true ); dv.setUint32( 8, out.length, true );
	dv.setUint32( 12, jl, true ); dv.setUint32( 16, 0x4e4f534a, true );
	out.fill( 0x20, 20, 20 + jl ); out.set( j, 20 );
	dv.setUint32( 20 + jl, bl, true ); dv.setUint32( 24 + jl, 0x004e4942, true );
	out.set( bin, 28 + jl );
	return out;

}

const clone = ( f ) => ( { json: structuredClone( f.json ), bin: f.bin.slice() } );
const ext = ( f ) => f.json.meshes[ 0 ].extensions[ EXT ];
function sectionViews( f ) {

	const s = ext( f ).sections;
	return [ [ 'header', s.header ], ...( s.connectivity !== undefined ? [ [ 'connectivity', s.connectivity ] ] : [] ), [ 'basis', s.basis ], [ 'grouping', s.grouping ], [ 'coarse', s.coarse ], ...s.levels.map( ( v, i ) => [ `levels[${i}]`, v ] ) ];

}

// CRC-32 (IEEE, reflected) over a section but its last 4 bytes, written there.
const CRC_TABLE = new Uint32Array( 256 ).map( ( _, n ) => {

	let c = n;
	for ( let k = 0; k < 8; k ++ ) c = c & 1 ? 0xedb88320 ^ ( c >>> 1 ) : c >>> 1;
	return c;

} );
function fixCrc( bytes ) {

	let c = 0xffffffff;
	for ( let i = 0; i < bytes.length - 4; i ++ ) c = CRC_TABLE[ ( c ^ bytes[ i ] ) & 0xff ] ^ ( c >>> 8 );
	new DataView( bytes.buffer, bytes.byteOffset, bytes.byteLength ).setUint32( bytes.length - 4, ( c ^ 0xffffffff ) >>> 0, true );

}

function viewBytes( f, v ) {

	const bv = f.json.bufferViews[ v ];
	return f.bin.subarray( bv.byteOffset || 0, ( bv.byteOffset || 0 ) + bv.byteLength );

}

async function expectFileError( f, what, field = /meshes\[0\]|animations\[/ ) {

	let error = null;
	try {

		await io.readBinary( glb( f ) );

	} catch ( e ) {

		error = e;

	}

	assert.ok( error, `${what}: read without an error` );
	assert.ok( error instanceof MorphpackFileError, `${what}: ${error && error.stack}` );
	assert.match( error.message, field, `${what}: the message names the field: ${error.message}` );
	return error;

}

async function readsOrFails( f, what ) {

	try {

		await io.readBinary( glb( f ) );

	} catch ( e ) {

		assert.ok( e instanceof MorphpackFileError, `${what}: ${e && e.stack}` );

	}

}

for ( const name of [ 'sample-required', 'sample-fallback' ] ) {

	const intact = load( name );

	test( `${name}: the intact file reads`, async () => {

		const doc = await io.readBinary( glb( intact ) );
		assert.equal( doc.getRoot().listMeshes()[ 0 ].listPrimitives()[ 0 ].listTargets().length, 3 * ext( intact ).basisCount + 3 );

	} );

	test( `${name}: every truncation prefix of every section is refused, naming the section`, async () => {

		for ( const [ field, v ] of sectionViews( intact ) ) {

			const length = intact.json.bufferViews[ v ].byteLength;
			for ( let n = 0; n < length; n ++ ) {

				const f = clone( intact );
				f.json.bufferViews[ v ].byteLength = n;
				await expectFileError( f, `${field} cut to ${n} bytes`, new RegExp( `sections(\\.${field.replace( /[[\]]/g, '\\$&' )}| \\()|sections:` ) );

			}

		}

		await io.readBinary( glb( intact ) );

	} );

	test( `${name}: corrupted bytes: refused without the CRC fixed; with it an error or a valid read`, async () => {

		for ( const [ field, v ] of sectionViews( intact ) ) {

			const length = intact.json.bufferViews[ v ].byteLength;
			for ( const at of [ 2, 3, length >> 1, length - 5, length - 1 ] ) {

				const f = clone( intact );
				viewBytes( f, v )[ at ] ^= 0x5a;
				const e = await expectFileError( f, `${field} byte ${at}` );
				if ( at < length - 4 ) assert.match( e.message, /CHECKSUM/, `${field} byte ${at}: ${e.message}` );
				fixCrc( viewBytes( f, v ) );
				await readsOrFails( f, `${field} byte ${at}, CRC fixed` );

			}

		}

	} );

	test( `${name}: sections out of order or repeated are refused`, async () => {

		const views = sectionViews( intact );
		for ( let i = 1; i + 1 < views.length; i ++ ) {

			const f = clone( intact );
			const s = ext( f ).sections;
			const [ a, b ] = [ views[ i ], views[ i + 1 ] ];
			const set = ( field, value ) => {

				const m = /^levels\[(\d+)\]$/.exec( field );
				if ( m ) s.levels[ Number( m[ 1 ] ) ] = value; else s[ field ] = value;

			};

			set( a[ 0 ], b[ 1 ] );
			set( b[ 0 ], a[ 1 ] );
			await expectFileError( f, `${a[ 0 ]} and ${b[ 0 ]} swapped` );
			const g = clone( intact );
			const t = ext( g ).sections;
			if ( /^levels/.test( b[ 0 ] ) ) t.levels[ Number( /\d+/.exec( b[ 0 ] )[ 0 ] ) ] = a[ 1 ]; else t[ b[ 0 ] ] = a[ 1 ];
			await expectFileError( g, `${a[ 0 ]} named twice`, /SECTION_VIEW_SHARED|sections/ );

		}

	} );

	test( `${name}: trailing bytes after a section are refused`, async () => {

		for ( const [ field, v ] of sectionViews( intact ) ) {

			const f = clone( intact );
			const bv = f.json.bufferViews[ v ];
			if ( ( bv.byteOffset || 0 ) + bv.byteLength + 4 > f.bin.length ) continue;
			bv.byteLength += 4;
			await expectFileError( f, `${field} + 4 bytes` );

		}

	} );

	test( `${name}: a future major version and a header declaring a huge stream are refused`, async () => {

		const v = ext( intact ).sections.header;
		const f = clone( intact );
		viewBytes( f, v )[ 2 + 4 ] = 2;
		fixCrc( viewBytes( f, v ) );
		assert.match( ( await expectFileError( f, 'version 2' ) ).message, /VERSION/ );
		const g = clone( intact );
		const h = viewBytes( g, v );
		const dv = new DataView( h.buffer, h.byteOffset, h.byteLength );
		dv.setUint32( 2 + 8, 1 << 24, true ); // V
		dv.setUint32( 2 + 16, 1 << 16, true ); // F
		fixCrc( h );
		Object.assign( ext( g ), { vertexCount: 1 << 24, frameCount: 1 << 16 } );
		await expectFileError( g, 'huge header', /sections\.header|VERTEX_MAP|CONNECTIVITY_LAYOUT|TRIANGLE_COUNT|LIMIT/ );
		await expectFileError( ( () => {

			const k = clone( g );
			Object.assign( ext( k ), { vertexCount: ext( intact ).vertexCount } );
			return k;

		} )(), 'huge header, JSON counts as before', /HEADER_MISMATCH/ );

	} );

	test( `${name}: damaged JSON names the field`, async () => {

		const cases = [
			[ 'no sections.basis', ( e ) => delete e.sections.basis, /sections\.basis/ ],
			[ 'sections.coarse out of range', ( e ) => e.sections.coarse = 999, /sections\.coarse/ ],
			[ 'levels shorter than levelCount', ( e ) => e.sections.levels.pop(), /SECTION_COUNT_MISMATCH/ ],
			[ 'basisCount off by one', ( e ) => e.basisCount ++, /HEADER_MISMATCH|TARGET_LAYOUT/ ],
			[ 'vertexCount off by one', ( e ) => e.vertexCount ++, /HEADER_MISMATCH/ ],
			[ 'frameCount 0', ( e ) => e.frameCount = 0, /frameCount/ ],
			[ 'quantizationStep twice', ( e ) => e.quantizationStep *= 2, /STEP_MISMATCH/ ],
			[ 'an unknown stream feature', ( e ) => e.streamFeatures.push( 'normals' ), /streamFeatures/ ],
			[ 'a stream feature missing or one too many', ( e ) => e.streamFeatures = e.streamFeatures.length ? e.streamFeatures.slice( 1 ) : [ 'staticTables' ], /STREAM_FEATURES_MISMATCH|CONNECTIVITY/ ],
			[ 'decodedForm without meanScale', ( e ) => delete e.decodedForm.meanScale, /decodedForm\.meanScale/ ],
			[ 'basisExponent out of range', ( e ) => e.decodedForm.basisExponent[ 0 ] = 200, /basisExponent/ ],
			[ 'no clips', ( e ) => e.clips = [], /clips/ ],
			[ 'a clip beyond the frames', ( e ) => e.clips[ 0 ].frameCount += 1, /CLIP_RANGE_INVALID|clips\[0\]/ ],
			[ 'a clip naming no animation', ( e ) => e.clips[ 0 ].animation = 7, /CLIP_SAMPLER_INVALID/ ],
			[ 'a clip listed twice', ( e ) => e.clips.push( { ...e.clips[ 0 ] } ), /CLIP_DUPLICATE|CLIP_RANGE/ ],
			[ 'primitives missing', ( e ) => e.primitives = [], /PRIMITIVE_COUNT_MISMATCH/ ],
			[ 'a vertexMap out of range', ( e ) => e.primitives[ 0 ].vertexMap = 999, /vertexMap/ ],
			[ 'the extension object a string', ( e, f ) => f.json.meshes[ 0 ].extensions[ EXT ] = 'x', /not an object/ ],
			[ 'a target missing', ( e, f ) => f.json.meshes[ 0 ].primitives[ 0 ].targets.pop(), /TARGET_LAYOUT_INVALID/ ],
			[ 'the weight output one short', ( e, f ) => f.json.accessors[ f.json.animations[ e.clips[ 0 ].animation ].samplers[ e.clips[ 0 ].sampler ].output ].count --, /CLIP_OUTPUT_INVALID/ ],
			[ 'a section view with byteStride', ( e, f ) => f.json.bufferViews[ e.sections.basis ].byteStride = 4, /SECTION_VIEW_INVALID/ ],
			[ 'a section view past its buffer', ( e, f ) => f.json.bufferViews[ e.sections.coarse ].byteLength = 1 << 30, /runs past/ ],
		];
		for ( const [ what, damage, field ] of cases ) {

			const f = clone( intact );
			damage( ext( f ), f );
			await expectFileError( f, what, field );

		}

		await io.readBinary( glb( intact ) );

	} );

}

test( 'reading without the decoder installed names the missing dependency', async () => {

	const bare = new NodeIO().registerExtensions( [ EXTMorphPCACompression ] );
	await assert.rejects( bare.readBinary( glb( load( 'sample-required' ) ) ), /morphpack\.decoder/ );

} );

test( 'the gltf-transform CLI with config.mjs: a damaged file exits non-zero naming file and field, and writes nothing', async () => {

	const { mkdtempSync, writeFileSync, existsSync, rmSync } = await import( 'node:fs' );
	const { spawnSync } = await import( 'node:child_process' );
	const { tmpdir } = await import( 'node:os' );
	const dir = mkdtempSync( join( tmpdir(), 'morphpack-gt-cli-' ) );
	try {

		const f = clone( load( 'sample-required' ) );
		viewBytes( f, ext( f ).sections.coarse )[ 10 ] ^= 0xff;
		const input = join( dir, 'damaged.glb' ), output = join( dir, 'out.glb' );
		writeFileSync( input, glb( f ) );
		const r = spawnSync( process.execPath, [ join( REPO, 'js/node_modules/@gltf-transform/cli/bin/cli.js' ), 'unmorphpack', input, output, '--config', join( REPO, 'js/gltf-transform/config.mjs' ) ], { encoding: 'utf8' } );
		assert.notEqual( r.status, 0, r.stdout + r.stderr );
		assert.match( r.stdout + r.stderr, /damaged\.glb: .*sections\.coarse: STREAM_INVALID/ );
		assert.ok( ! existsSync( output ), 'no output written' );

	} finally {

		rmSync( dir, { recursive: true, force: true } );

	}

} );
