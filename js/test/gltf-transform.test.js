// morphpack/gltf-transform on the shared data (../shared/data, skipped when absent) with the
// native CLI (build/gltf-tools/morphpack, build/conformance/morphpack-validate):
//   - reading every shared packed file and writing it back without the extension gives the
//     decoded form `morphpack unpack` writes (targets exactly; base positions, weights and the
//     positions at sampled frames within spec section 10's tolerance);
//   - a read-write cycle with the extension keeps the section bytes;
//   - compressing every shared model and sequence through the extension gives files that
//     morphpack-validate (with the Khronos validator) passes, within 2 % of `morphpack pack`'s
//     size on the same source at the same options, and KG within the target (morphpack eval);
//   - the gltf-transform CLI with js/gltf-transform/config.mjs does both.
// Frame ranges keep the encoding time modest (every sequence is encoded twice, natively and in
// wasm): chickenCrossing 0:40, horse-gallop 0:24, pdance 0:30, pcow 0:30, samba 0:15,
// vellum_drape whole.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readdirSync, readFileSync, statSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { NodeIO } from '@gltf-transform/core';
import { unpartition } from '@gltf-transform/functions';
import { MorphpackDecoder } from 'morphpack';
import { EXTMorphPCACompression, MorphpackEncoder, morphpack, unmorphpack } from 'morphpack/gltf-transform';
import { cached, sharedSequence, haveCli, haveShared, MORPHPACK, REPO, SHARED } from './fixtures-three/support.js';
import { parseGltf, morphStreams } from './helpers/gltf.js';
import { readObjFrames, vertexCacheDocument } from './helpers/vertex_cache.js';

const VALIDATE = join( REPO, 'build/conformance/morphpack-validate' );
const CLI = join( REPO, 'js/node_modules/@gltf-transform/cli/bin/cli.js' );
const CONFIG = join( REPO, 'js/gltf-transform/config.mjs' );
const skip = ! haveShared ? 'needs ../shared/data (the shared test data), absent'
	: ! haveCli ? 'needs the native morphpack CLI (build/gltf-tools/morphpack)' : false;

await Promise.all( [ MorphpackDecoder.ready, MorphpackEncoder.ready ] );
const io = () => new NodeIO().registerExtensions( [ EXTMorphPCACompression ] ).registerDependencies( {
	'morphpack.decoder': MorphpackDecoder, 'morphpack.encoder': MorphpackEncoder,
} );
const tmp = mkdtempSync( join( tmpdir(), 'morphpack-gltf-transform-' ) );
process.on( 'exit', () => rmSync( tmp, { recursive: true, force: true } ) );

// The same packed files as three-data.test.js (shared cache entries).
const SEQUENCES = [
	[ 'chickenCrossing', [ '--frames', '0:350' ] ], [ 'vellum_drape', [] ], [ 'horse-gallop', [] ],
	[ 'pdance', [] ], [ 'pcow', [] ], [ 'samba', [] ],
];
const SAMPLES = [ 'AnimatedMorphCube', 'AnimatedMorphSphere', 'MorphStressTest', 'SimpleMorph' ];

// A vertex-cache source of frames begin .. end - 1 of a shared sequence, written as .gltf.
async function writeSource( path, name, begin, end ) {

	mkdirSync( dirname( path ), { recursive: true } );
	await new NodeIO().write( path, vertexCacheDocument( readObjFrames( sharedSequence( name ), begin, end ), { name } ) );
	return path;

}

function sampleSource( name ) {

	const dir = join( SHARED, 'gltf', name, 'glTF' );
	return join( dir, readdirSync( dir ).find( ( f ) => f.endsWith( '.gltf' ) ) );

}

function packedFiles() {

	const out = SEQUENCES.map( ( [ name, extra ] ) => [ name, cached( `${name}-0.1428.glb`, [ 'pack', sharedSequence( name ), ...extra, '--required', '--target-kg', '0.1428' ] ) ] );
	for ( const name of SAMPLES ) {

		const source = cached( `${name}-source.glb`, [ 'unpack', sampleSource( name ) ] );
		out.push( [ `${name} (keep order)`, cached( `${name}-keep.glb`, [ 'pack', source, '--required', '--keep-vertex-order' ] ) ] );
		out.push( [ name, cached( `${name}-default.glb`, [ 'pack', sampleSource( name ) ] ) ] );

	}

	out.push( [ 'MorphStressTest-blender-reexport', cached( 'MorphStressTest-blender-default.glb', [ 'pack', join( SHARED, 'gltf/MorphStressTest-blender-reexport/MorphStressTest.gltf' ) ] ) ] );
	// No animation: pack passes it through uncompressed; so does the extension.
	out.push( [ 'MorphPrimitivesTest', cached( 'MorphPrimitivesTest-default.glb', [ 'pack', sampleSource( 'MorphPrimitivesTest' ) ] ) ] );
	out.push( [ 'dance_mesh --fast-decode --levels 2', cached( 'dance_mesh-fast.glb', [ 'pack', join( SHARED, 'small-off/dance_mesh' ), '--fast-decode', '--levels', '2' ] ) ] );
	out.push( [ 'dog_mesh --fallback', cached( 'dog_mesh-fallback.glb', [ 'pack', join( SHARED, 'small-off/dog_mesh' ), '--fallback' ] ) ] );
	return out;

}

function sections( bytes ) {

	return morphStreams( parseGltf( bytes ) ).map( ( s ) => [ s.header, ...s.sections ].map( ( b ) => Buffer.from( b ) ) );

}

function assertSameSections( a, b, what ) {

	const x = sections( a ), y = sections( b );
	assert.equal( y.length, x.length, `${what}: compressed meshes` );
	x.forEach( ( m, i ) => {

		assert.equal( y[ i ].length, m.length, `${what}: mesh ${i} sections` );
		m.forEach( ( s, j ) => assert.ok( s.equals( y[ i ][ j ] ), `${what}: mesh ${i} section ${j} differs` ) );

	} );

}

// Section 10: |a - b| within 2 * 2^-16 (1 + M) (both sides within 2^-16 (1 + M) of the f64 value).
function assertClose( a, b, what ) {

	assert.equal( a.length, b.length, `${what}: lengths` );
	let M = 0;
	for ( const x of b ) M = Math.max( M, Math.abs( x ) );
	const tol = 2 * Math.pow( 2, - 16 ) * ( 1 + M );
	for ( let i = 0; i < a.length; i ++ ) if ( ! ( Math.abs( a[ i ] - b[ i ] ) <= tol ) ) assert.fail( `${what}[${i}]: ${a[ i ]} vs ${b[ i ]} (tolerance ${tol})` );

}

// The decoded form of two plain documents of the same packed file, accessor by accessor, and
// the positions at the first, middle and last keyframe of every weight sampler.
function compareDecoded( mine, ref, what ) {

	const ma = mine.getRoot().listMeshes(), ra = ref.getRoot().listMeshes();
	assert.equal( ma.length, ra.length, `${what}: meshes` );
	ma.forEach( ( m, mi ) => {

		const r = ra[ mi ];
		assertClose( m.getWeights(), r.getWeights(), `${what} meshes[${mi}].weights` );
		m.listPrimitives().forEach( ( p, pi ) => {

			const q = r.listPrimitives()[ pi ];
			const at = `${what} meshes[${mi}].primitives[${pi}]`;
			assertClose( p.getAttribute( 'POSITION' ).getArray(), q.getAttribute( 'POSITION' ).getArray(), `${at}.POSITION` );
			assert.deepEqual( Array.from( p.getIndices()?.getArray() || [] ), Array.from( q.getIndices()?.getArray() || [] ), `${at}.indices` );
			assert.equal( p.listTargets().length, q.listTargets().length, `${at}.targets` );
			p.listTargets().forEach( ( t, ti ) => assert.deepEqual( t.getAttribute( 'POSITION' ).getArray(), q.listTargets()[ ti ].getAttribute( 'POSITION' ).getArray(), `${at}.targets[${ti}] (exact)` ) );

		} );

	} );
	const ms = mine.getRoot().listAnimations(), rs = ref.getRoot().listAnimations();
	ms.forEach( ( an, ai ) => an.listSamplers().forEach( ( s, si ) => {

		const rsm = rs[ ai ].listSamplers()[ si ];
		assertClose( s.getOutput().getArray(), rsm.getOutput().getArray(), `${what} animations[${ai}].samplers[${si}].output` );

	} ) );
	// Positions: base + sum w_t target_t in f64 at sampled keyframes of each weights channel.
	for ( const [ ai, an ] of ms.entries() ) {

		for ( const [ ci, ch ] of an.listChannels().entries() ) {

			if ( ch.getTargetPath() !== 'weights' ) continue;
			const mesh = ch.getTargetNode().getMesh();
			const rmesh = rs[ ai ].listChannels()[ ci ].getTargetNode().getMesh();
			const w = ch.getSampler().getOutput().getArray(), rw = rs[ ai ].listChannels()[ ci ].getSampler().getOutput().getArray();
			const keys = ch.getSampler().getInput().getCount(), T = w.length / keys;
			for ( const k of [ 0, keys >> 1, keys - 1 ] ) {

				mesh.listPrimitives().forEach( ( p, pi ) => {

					const frame = ( prim, weights ) => {

						const out = Float64Array.from( prim.getAttribute( 'POSITION' ).getArray() );
						prim.listTargets().forEach( ( t, ti ) => {

							const x = weights[ k * T + ti ], a = t.getAttribute( 'POSITION' ).getArray();
							if ( x ) for ( let i = 0; i < out.length; i ++ ) out[ i ] += x * a[ i ];

						} );
						return out;

					};

					assertClose( frame( p, w ), frame( rmesh.listPrimitives()[ pi ], rw ), `${what} animations[${ai}] key ${k} primitives[${pi}] positions` );

				} );

			}

		}

	}

}

test( 'reading every shared packed file and writing it back without the extension gives unpack\'s decoded form; read-write keeps the sections', { skip, timeout: 30 * 60 * 1000 }, async ( t ) => {

	for ( const [ name, file ] of packedFiles() ) {

		await t.test( name, async () => {

			const bytes = readFileSync( file );
			const doc = await io().readBinary( bytes );
			assertSameSections( bytes, await io().writeBinary( doc ), `${name}: read-write` );
			await doc.transform( unmorphpack() );
			const plain = await new NodeIO().writeBinary( doc );
			assert.equal( sections( plain ).length, 0, 'no stream left' );
			const unpacked = cached( `${name.replace( /\W+/g, '_' )}-unpacked.glb`, [ 'unpack', file ] );
			compareDecoded( await new NodeIO().readBinary( plain ), await new NodeIO().read( unpacked ), name );

		} );

	}

} );

// Sources for compression: the Khronos samples as they are, and the sequences as the vertex-cache
// glTF that `pack DIR` builds (helpers/vertex_cache.js), written once as .gltf.
// MORPHPACK_WHOLE_SEQUENCES=1 compresses the whole sequences and the Blender re-export too (about
// half an hour here; run by hand, figures in docs/gltf-transform.md).
const WHOLE = process.env.MORPHPACK_WHOLE_SEQUENCES === '1';
const RANGES = WHOLE ? {} : { chickenCrossing: [ 0, 40 ], 'horse-gallop': [ 0, 24 ], pdance: [ 0, 30 ], pcow: [ 0, 30 ], samba: [ 0, 15 ] };
async function compressionSources() {

	// MorphStressTest-blender-reexport is left out: the same model as MorphStressTest (two
	// minutes of encoding twice on the CI machine).
	const out = SAMPLES.map( ( n ) => [ n, sampleSource( n ) ] );
	if ( WHOLE ) out.push( [ 'MorphStressTest-blender-reexport', join( SHARED, 'gltf', 'MorphStressTest-blender-reexport', 'MorphStressTest.gltf' ) ] );
	for ( const name of [ 'vellum_drape', 'horse-gallop', 'chickenCrossing', 'pdance', 'pcow', 'samba' ] ) {

		const [ b, e ] = RANGES[ name ] || [ 0, Infinity ];
		const path = join( tmp, `${name}-src`, `${name}.gltf` );
		await writeSource( path, name, b, e );
		out.push( [ `${name}${RANGES[ name ] ? ` ${b}:${e}` : ''}`, path ] );

	}

	// A decoded form (3K + 3 targets, scaled weights) as the source, as a pipeline that edits a
	// decoded file and compresses it again has.
	for ( const name of [ 'dance_mesh' ] ) {

		const glb = cached( `${name}-cache-source.glb`, [ 'pack', join( SHARED, 'small-off', name ), '--fallback', '--basis', '30', '--step', '0' ] );
		const plain = cached( `${name}-cache-source-unpacked.glb`, [ 'unpack', glb ] );
		out.push( [ `${name} (decoded form as source)`, plain ] );

	}

	return out.filter( ( [ , p ] ) => p );

}

function validate( file ) {

	const r = spawnSync( VALIDATE, [ file, '--json' ], { encoding: 'utf8' } );
	assert.equal( r.status, 0, `morphpack-validate ${file}: exit ${r.status}\n${r.stdout.slice( 0, 2000 )}${r.stderr}` );
	const report = JSON.parse( r.stdout );
	const issues = ( Array.isArray( report ) ? report[ 0 ] : report ).issues;
	assert.equal( issues.numErrors, 0, `${file}: errors` );
	assert.equal( issues.numWarnings, 0, `${file}: warnings: ${JSON.stringify( issues.messages.filter( ( m ) => m.severity === 1 ) )}` );

}

function kgOf( source, file ) {

	const r = JSON.parse( execFileSync( MORPHPACK, [ 'eval', source, file, '--json' ], { encoding: 'utf8' } ) );
	return Math.max( ...r.meshes.map( ( m ) => m.kgError ) );

}

const sizes = [];
test( 'compressing every shared model and sequence through the extension: valid, within 2 % of pack, KG within the target', { skip, timeout: 40 * 60 * 1000 }, async ( t ) => {

	for ( const [ name, source ] of await compressionSources() ) {

		await t.test( name, async () => {

			const native = join( tmp, `${name.replace( /\W+/g, '_' )}-pack.glb` );
			execFileSync( MORPHPACK, [ 'pack', source, '-o', native, '--quiet' ], { stdio: [ 'ignore', 'ignore', 'pipe' ] } );
			const doc = await io().read( source );
			// glTF-Transform writes its own asset.generator (about 36 bytes), pack none: not the
			// extension's output, and 1.2 % of SimpleMorph's 2.9 kB.
			doc.getRoot().getAsset().generator = '';
			await doc.transform( unpartition(), morphpack( {} ) );
			const out = join( tmp, `${name.replace( /\W+/g, '_' )}-ext.glb` );
			await io().write( out, doc );
			validate( out );
			const a = statSync( out ).size, b = statSync( native ).size;
			sizes.push( `${name}: extension ${a} bytes, pack ${b} bytes (${( ( a / b - 1 ) * 100 ).toFixed( 2 )} %)` );
			assert.ok( Math.abs( a / b - 1 ) <= 0.02, `${name}: ${a} bytes through the extension, ${b} by pack` );
			const kg = kgOf( source, out );
			assert.ok( kg <= 0.1428, `${name}: KG ${kg} (morphpack eval) above the target 0.1428` );

		} );

	}

	t.diagnostic( sizes.join( '\n' ) );

} );

test( 'other options of pack: --max-error, --basis, --levels, --fast-decode, --keep-vertex-order, --fallback give what pack gives', { skip, timeout: 10 * 60 * 1000 }, async ( t ) => {

	const source = join( tmp, 'vellum-opts', 'vellum_drape.gltf' );
	await writeSource( source, 'vellum_drape', 0, 30 );
	const cases = [
		[ { maxError: 0.004 }, [ '--max-error', '0.004' ] ],
		[ { basis: 12, step: 0.01 }, [ '--basis', '12', '--step', '0.01' ] ],
		[ { levels: 2 }, [ '--levels', '2' ] ],
		[ { fastDecode: true }, [ '--fast-decode' ] ],
		[ { keepVertexOrder: true }, [ '--keep-vertex-order' ] ],
		[ { fallback: true }, [ '--fallback' ] ],
	];
	for ( const [ options, args ] of cases ) {

		await t.test( args.join( ' ' ), async () => {

			const native = join( tmp, `opt-${args.join( '' ).replace( /\W+/g, '_' )}-pack.glb` );
			execFileSync( MORPHPACK, [ 'pack', source, '-o', native, '--quiet', ...args ], { stdio: [ 'ignore', 'ignore', 'pipe' ] } );
			const doc = await io().read( source );
			await doc.transform( unpartition(), morphpack( options ) );
			const bytes = await io().writeBinary( doc );
			const mine = parseGltf( bytes ).json.meshes[ 0 ].extensions.EXT_morph_pca_compression;
			const theirs = parseGltf( readFileSync( native ) ).json.meshes[ 0 ].extensions.EXT_morph_pca_compression;
			for ( const k of [ 'basisCount', 'levelCount', 'streamFeatures' ] ) assert.deepEqual( mine[ k ], theirs[ k ], `${k}` );
			assert.equal( mine.sections.connectivity !== undefined, theirs.sections.connectivity !== undefined, 'connectivity in the stream' );
			const a = bytes.byteLength, b = statSync( native ).size;
			assert.ok( Math.abs( a / b - 1 ) <= 0.02, `${a} bytes, pack ${b}` );
			const json = parseGltf( bytes ).json;
			assert.equal( ( json.extensionsRequired || [] ).includes( 'EXT_morph_pca_compression' ), ! options.fallback, 'required exactly without the fallback' );
			if ( options.fallback ) {

				// The fallback marker (spec 8.3); morphpack-validate checks where it points (R28).
				assert.ok( Number.isInteger( json.buffers[ 0 ].extensions?.EXT_morph_pca_compression?.fallbackByteOffset ), 'fallback marker' );
				const out = join( tmp, 'opt-fallback-ext.glb' );
				writeFileSync( out, bytes );
				validate( out );

			}

		} );

	}

} );

test( 'the gltf-transform CLI with config.mjs reads, keeps, decodes and compresses the extension', { skip, timeout: 10 * 60 * 1000 }, async () => {

	const run = ( ...args ) => {

		const r = spawnSync( process.execPath, [ CLI, ...args, '--config', CONFIG ], { encoding: 'utf8', cwd: join( REPO, 'js' ) } );
		assert.equal( r.status, 0, `gltf-transform ${args.join( ' ' )}: exit ${r.status}\n${r.stdout}\n${r.stderr}` );
		return r;

	};

	const packed = cached( 'vellum_drape-0.1428.glb', [ 'pack', sharedSequence( 'vellum_drape' ), '--required', '--target-kg', '0.1428' ] );
	// copy: read and write with the extension; the stream passes through.
	const copied = join( tmp, 'cli-copy.glb' );
	run( 'copy', packed, copied );
	assertSameSections( readFileSync( packed ), readFileSync( copied ), 'gltf-transform copy' );
	validate( copied );
	// unmorphpack: the decoded form, as unpack writes it.
	const plain = join( tmp, 'cli-plain.glb' );
	run( 'unmorphpack', packed, plain );
	assert.equal( sections( readFileSync( plain ) ).length, 0 );
	compareDecoded( await new NodeIO().read( plain ), await new NodeIO().read( cached( 'vellum_drape-0.1428-unpacked.glb', [ 'unpack', packed ] ) ), 'gltf-transform unmorphpack' );
	// morphpack: compress a source as pack does.
	const source = join( tmp, 'cli-src', 'vellum_drape.gltf' );
	await writeSource( source, 'vellum_drape', 0, 30 );
	const out = join( tmp, 'cli-morphpack.glb' ), native = join( tmp, 'cli-native.glb' );
	run( 'morphpack', source, out, '--target-kg', '0.1' );
	execFileSync( MORPHPACK, [ 'pack', source, '-o', native, '--quiet', '--target-kg', '0.1' ] );
	validate( out );
	const a = statSync( out ).size, b = statSync( native ).size;
	assert.ok( Math.abs( a / b - 1 ) <= 0.02, `${a} bytes, pack ${b}` );
	assert.ok( kgOf( source, out ) <= 0.1, 'KG within --target-kg 0.1' );

} );
