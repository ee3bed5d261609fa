// The conformance corpus (conformance/corpus.json) through GLTFLoader.parse with the plugin:
// every valid file loads; every damaged file rejects with an Error whose `code` is the rule's
// (spec section 6), within a time limit, without an unhandled rejection. R1, R2, R22, R23, R29, R31 and
// the core-glTF cases are the loader's to check only with { validate: true } (spec section 11);
// where three.js itself rejects a broken file first (FILE_INVALID, GLTF_DATA_INVALID), the test
// asserts that the load rejects.
import { test, before, after } from 'node:test';
import { createServer } from 'node:http';
import { readFileSync, existsSync } from 'node:fs';
import { join, normalize } from 'node:path';
import { CONFORMANCE, load } from './fixtures-three/support.js';

const corpusPath = join( CONFORMANCE, 'corpus.json' );
const cases = existsSync( corpusPath ) ? JSON.parse( readFileSync( corpusPath, 'utf8' ) ).cases : [];
// Rules a loader need not check (spec section 11): the plugin checks them with validate only.
// R28 (the fallback marker, JSON only) is checked always: the plugin reads the marker.
const VALIDATE_ONLY = new Set( [ 'EXT_NOT_DECLARED', 'EXT_REQUIRED_WITHOUT_FALLBACK', 'MIN_MAX_MISMATCH', 'FALLBACK_MISMATCH', 'DERIVED_BOUNDS_INVALID', 'EXT_UNUSED' ] );
const CORE = new Set( [ 'FILE_INVALID', 'GLTF_DATA_INVALID' ] );
const LIMIT_MS = 30000;

let server, base;
const unhandled = [];
const onUnhandled = ( e ) => unhandled.push( e );

before( async () => {

	process.on( 'unhandledRejection', onUnhandled );
	// .gltf cases with external buffers are fetched over HTTP, as a page would.
	server = createServer( ( req, res ) => {

		const path = normalize( join( CONFORMANCE, decodeURIComponent( new URL( req.url, 'http://x' ).pathname ) ) );
		if ( ! path.startsWith( CONFORMANCE ) || ! existsSync( path ) ) {

			res.writeHead( 404 ).end();
			return;

		}

		res.writeHead( 200, { 'Content-Type': 'application/octet-stream' } ).end( readFileSync( path ) );

	} );
	await new Promise( ( r ) => server.listen( 0, '127.0.0.1', r ) );
	base = `http://127.0.0.1:${server.address().port}/`;

} );

after( () => {

	server.close();
	process.off( 'unhandledRejection', onUnhandled );

} );

/** Whether a corpus case declares KHR_draco_mesh_compression (read from its JSON chunk). */
function usesDraco( c ) {

	const bytes = readFileSync( join( CONFORMANCE, c.file ) );
	let text = bytes.toString( 'utf8' );
	if ( c.file.endsWith( '.glb' ) ) text = bytes.subarray( 20, 20 + bytes.readUInt32LE( 12 ) ).toString( 'utf8' );
	try {

		return ( JSON.parse( text ).extensionsUsed || [] ).includes( 'KHR_draco_mesh_compression' );

	} catch {

		return false;

	}

}

async function parseCase( c, validate ) {

	const bytes = readFileSync( join( CONFORMANCE, c.file ) );
	const data = c.file.endsWith( '.gltf' ) ? bytes.toString( 'utf8' ) : bytes.buffer.slice( bytes.byteOffset, bytes.byteOffset + bytes.byteLength );
	const path = base + c.file.replace( /[^/]*$/, '' );
	let timer;
	const limit = new Promise( ( _, reject ) => timer = setTimeout( () => reject( new Error( `no answer within ${LIMIT_MS} ms (a hang)` ) ), LIMIT_MS ) );
	try {

		await Promise.race( [ load( data, { path, options: { validate } } ), limit ] );
		return null;

	} catch ( e ) {

		if ( /a hang/.test( e.message ) ) throw e;
		return e;

	} finally {

		clearTimeout( timer );

	}

}

for ( const validate of [ true, false ] ) {

	test( `conformance corpus, validate: ${validate}`, { skip: cases.length ? false : 'conformance/corpus.json not found' }, async ( t ) => {

		for ( const c of cases ) {

			const error = await parseCase( c, validate );
			const label = `${c.file} (${c.valid ? 'valid' : c.code})`;
			if ( c.valid ) {

				t.assert.strictEqual( error, null, `${label}: ${error && error.message}` );
				continue;

			}

			if ( ! validate && VALIDATE_ONLY.has( c.code ) ) {

				// A loader need not read min/max or fallback data: it loads (from the stream).
				t.assert.strictEqual( error, null, `${label} without validate: ${error && error.message}` );
				continue;

			}

			t.assert.ok( error instanceof Error, `${label}: the load did not reject` );
			if ( CORE.has( c.code ) && ! error.code ) continue; // three.js rejected it first
			if ( usesDraco( c ) && ! error.code ) {

				// GLTFLoader refuses a file that declares Draco when it has no DRACOLoader, before
				// any plugin runs: still a rejection, and the right one for this loader.
				t.assert.match( error.message, /DRACOLoader/, `${label}: ${error.message}` );
				continue;

			}

			if ( CORE.has( c.code ) && ! validate ) {

				t.assert.ok( typeof error.code === 'string', `${label}: ${error.message}` );
				continue;

			}

			t.assert.strictEqual( error.code, c.code, `${label}: rejected with ${error.code}: ${error.message}` );
			t.assert.ok( error.message.includes( c.code ), 'the message names the rule' );

		}

		t.assert.deepStrictEqual( unhandled.map( ( e ) => e && e.message ), [], 'no unhandled rejection' );

	} );

}

// GLTFLoader refuses the Draco case before the plugin runs (above), so the plugin's own R14 and
// R19 checks are called here on the corpus files' JSON, as the plugin calls them.
test( 'R14 (Draco on a compressed primitive) and R19 (an animation pointer at its weights), by the plugin\'s rules', { skip: cases.length ? false : 'conformance/corpus.json not found' }, async ( t ) => {

	const R = await import( '../three/rules.js' );
	const jsonOf = ( file ) => {

		const b = readFileSync( join( CONFORMANCE, file ) );
		return JSON.parse( b.subarray( 20, 20 + b.readUInt32LE( 12 ) ).toString( 'utf8' ) );

	};

	const codeOf = ( fn ) => {

		try {

			fn();
			return null;

		} catch ( e ) {

			return e.code;

		}

	};

	for ( const [ file, code, check ] of [
		[ 'primitives/draco-on-a-compressed-primitive.glb', 'TARGET_LAYOUT_INVALID', ( j, x ) => R.checkPrimitives( j, x ) ],
		[ 'clips/animation-pointer-at-mesh-weights.glb', 'WEIGHTS_CHANNEL_UNLISTED', ( j, x ) => {

			R.checkPrimitives( j, x );
			R.checkClips( j, x );
			R.checkChannelsAndWeights( j, x );

		} ],
	] ) {

		const c = cases.find( ( k ) => k.file === file );
		t.assert.ok( c, `${file} is in the corpus` );
		const json = jsonOf( file );
		t.assert.strictEqual( codeOf( () => check( json, R.parseExtension( json, 0 ) ) ), code, file );
		// The same file without the breaking edit passes the same checks.
		const fixed = structuredClone( json );
		if ( code === 'TARGET_LAYOUT_INVALID' ) delete fixed.meshes[ 0 ].primitives[ 0 ].extensions;
		else fixed.animations[ 0 ].channels.pop();
		t.assert.strictEqual( codeOf( () => check( fixed, R.parseExtension( fixed, 0 ) ) ), null, `${file} without its edit` );

	}

} );
