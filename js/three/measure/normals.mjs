// Measurement (not a test): normals of a packed file as the three.js plugin lights it, against the
// source's normals per frame, and what each way of getting them costs per frame.
//
//   node three/measure/normals.mjs SOURCE.glb PACKED.glb        (glTF source, same vertex order:
//                                                                 pack --required --keep-vertex-order)
//   node three/measure/normals.mjs FRAMES_DIR PACKED.glb         (OBJ frames, natural order)
//
// Source normals: base NORMAL + weighted NORMAL targets when the source has normal targets, else
// smooth normals recomputed on the source's own frame positions (area-weighted, vertices welded
// by position). Ways compared: 'static' (the stored rest NORMAL, or for a file without NORMAL the
// normals of frame 0 as computeVertexNormals gives them), 'smooth' (recomputed per frame from the
// decoded positions, welded by position), 'transport' (the plugin's rule: rest NORMAL turned with
// the welded smooth normals).
import { readFileSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { AnimationMixer, LoopOnce, Vector3 } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { MorphpackDecoder } from 'morphpack';
import { GLTFMorphPCACompression } from '../GLTFMorphPCACompression.js';

const [ sourcePath, packedPath ] = process.argv.slice( 2 );
const ab = ( p ) => {

	const b = readFileSync( p );
	return b.buffer.slice( b.byteOffset, b.byteOffset + b.byteLength );

};

async function parse( path, options ) {

	const loader = new GLTFLoader();
	if ( options ) loader.register( ( p ) => new GLTFMorphPCACompression( p, MorphpackDecoder, options ) );
	return loader.parseAsync( ab( path ), '' );

}

function meshes( root ) {

	const out = [];
	root.traverse( ( o ) => o.isMesh && out.push( o ) );
	return out;

}

// Smooth normals of positions p (3 per vertex) over triangles idx, vertices welded by position.
function smoothNormals( p, idx ) {

	const n = p.length / 3;
	const key = new Map(), wid = new Int32Array( n );
	for ( let i = 0; i < n; i ++ ) {

		const k = `${p[ 3 * i ].toFixed( 6 )},${p[ 3 * i + 1 ].toFixed( 6 )},${p[ 3 * i + 2 ].toFixed( 6 )}`;
		if ( ! key.has( k ) ) key.set( k, key.size );
		wid[ i ] = key.get( k );

	}

	const acc = new Float64Array( 3 * key.size );
	for ( let t = 0; t < idx.length; t += 3 ) {

		const a = 3 * idx[ t ], b = 3 * idx[ t + 1 ], c = 3 * idx[ t + 2 ];
		const u = [ p[ b ] - p[ a ], p[ b + 1 ] - p[ a + 1 ], p[ b + 2 ] - p[ a + 2 ] ];
		const v = [ p[ c ] - p[ a ], p[ c + 1 ] - p[ a + 1 ], p[ c + 2 ] - p[ a + 2 ] ];
		const f = [ u[ 1 ] * v[ 2 ] - u[ 2 ] * v[ 1 ], u[ 2 ] * v[ 0 ] - u[ 0 ] * v[ 2 ], u[ 0 ] * v[ 1 ] - u[ 1 ] * v[ 0 ] ];
		for ( const w of [ idx[ t ], idx[ t + 1 ], idx[ t + 2 ] ] ) for ( let j = 0; j < 3; j ++ ) acc[ 3 * wid[ w ] + j ] += f[ j ];

	}

	const out = new Float64Array( 3 * n );
	for ( let i = 0; i < n; i ++ ) {

		const o = 3 * wid[ i ];
		const l = Math.hypot( acc[ o ], acc[ o + 1 ], acc[ o + 2 ] ) || 1;
		for ( let j = 0; j < 3; j ++ ) out[ 3 * i + j ] = acc[ o + j ] / l;

	}

	return out;

}

function angles( a, b, into ) {

	for ( let i = 0; i < a.length; i += 3 ) {

		const la = Math.hypot( a[ i ], a[ i + 1 ], a[ i + 2 ] ) || 1, lb = Math.hypot( b[ i ], b[ i + 1 ], b[ i + 2 ] ) || 1;
		const d = ( a[ i ] * b[ i ] + a[ i + 1 ] * b[ i + 1 ] + a[ i + 2 ] * b[ i + 2 ] ) / ( la * lb );
		into.push( Math.acos( Math.max( - 1, Math.min( 1, d ) ) ) * 180 / Math.PI );

	}

}

function stats( v ) {

	const s = Float64Array.from( v ).sort();
	const mean = s.reduce( ( a, b ) => a + b, 0 ) / s.length;
	return `mean ${mean.toFixed( 2 )} / 95th ${s[ Math.floor( 0.95 * ( s.length - 1 ) ) ].toFixed( 1 )} / max ${s[ s.length - 1 ].toFixed( 1 )} deg`;

}

function indexOf( g ) {

	if ( g.index ) return g.index.array;
	return Uint32Array.from( { length: g.attributes.position.count }, ( _, i ) => i );

}

function positionsOf( mesh ) {

	const n = mesh.geometry.attributes.position.count, v = new Vector3(), p = new Float64Array( 3 * n );
	for ( let i = 0; i < n; i ++ ) {

		mesh.getVertexPosition( i, v );
		p[ 3 * i ] = v.x; p[ 3 * i + 1 ] = v.y; p[ 3 * i + 2 ] = v.z;

	}

	return p;

}

// The source's normals of a mesh at its current influences.
function sourceNormals( mesh ) {

	const g = mesh.geometry;
	const mn = g.morphAttributes.normal;
	if ( ! g.attributes.normal || ! mn ) return smoothNormals( positionsOf( mesh ), indexOf( g ) );
	const n = Float64Array.from( g.attributes.normal.array );
	mesh.morphTargetInfluences.forEach( ( w, t ) => {

		if ( w === 0 || ! mn[ t ] ) return;
		const a = mn[ t ].array;
		for ( let i = 0; i < n.length; i ++ ) n[ i ] += w * a[ i ];

	} );
	return n;

}

function readObj( path ) {

	const v = [], f = [];
	for ( const line of readFileSync( path, 'utf8' ).split( '\n' ) ) {

		const s = line.trim().split( /\s+/ );
		if ( s[ 0 ] === 'v' ) v.push( + s[ 1 ], + s[ 2 ], + s[ 3 ] );
		else if ( s[ 0 ] === 'f' ) for ( let i = 2; i + 1 < s.length; i ++ ) f.push( parseInt( s[ 1 ] ) - 1, parseInt( s[ i ] ) - 1, parseInt( s[ i + 1 ] ) - 1 );

	}

	return { v: Float64Array.from( v ), f: Uint32Array.from( f ) };

}

await MorphpackDecoder.ready;
const variants = { static: { normals: 'static', path: 'cpu' }, transport: { normals: 'recompute', path: 'cpu', normalTopology: 'welded' }, split: { normals: 'recompute', path: 'cpu' }, auto: { normals: 'auto', path: 'cpu' }, smooth: { normals: 'static', path: 'cpu' } };
const loaded = {};
for ( const [ k, o ] of Object.entries( variants ) ) loaded[ k ] = await parse( packedPath, o );
const objFrames = sourcePath.endsWith( '.glb' ) ? null : readdirSync( sourcePath ).filter( ( n ) => /\.obj$/i.test( n ) ).sort( ( a, b ) => a.localeCompare( b, undefined, { numeric: true } ) );
const source = objFrames ? null : await parse( sourcePath, null );
const clip = loaded.static.animations[ 0 ];
const times = Array.from( clip.tracks[ 0 ].times );
const step = Math.max( 1, Math.floor( times.length / 60 ) );
const mixers = {};
for ( const k of Object.keys( loaded ) ) {

	mixers[ k ] = new AnimationMixer( loaded[ k ].scene );
	const a = mixers[ k ].clipAction( loaded[ k ].animations[ 0 ] );
	a.setLoop( LoopOnce, 1 ); a.clampWhenFinished = true; a.play();

}

let srcMixer;
if ( source ) {

	srcMixer = new AnimationMixer( source.scene );
	const a = srcMixer.clipAction( source.animations.find( ( c ) => c.name === clip.name ) || source.animations[ 0 ] );
	a.setLoop( LoopOnce, 1 ); a.clampWhenFinished = true; a.play();

}

const err = { static: [], transport: [], split: [], auto: [], smooth: [] };
const hasNormal = meshes( loaded.static.scene )[ 0 ].geometry.attributes.normal !== undefined;
let rest0 = null;
for ( let j = 0; j < times.length; j += step ) {

	const t = times[ j ];
	for ( const k of Object.keys( loaded ) ) {

		mixers[ k ].setTime( t );
		GLTFMorphPCACompression.update( loaded[ k ].scene );

	}

	let truths;
	if ( source ) {

		srcMixer.setTime( t );
		truths = meshes( source.scene ).map( sourceNormals );

	} else {

		const o = readObj( join( sourcePath, objFrames[ j ] ) );
		truths = [ smoothNormals( o.v, o.f ) ];

	}

	meshes( loaded.static.scene ).forEach( ( m, i ) => {

		let rest = m.geometry.attributes.normal ? m.geometry.attributes.normal.array : null;
		if ( ! rest ) {

			// What a user gets by computeVertexNormals() once: the normals of frame 0.
			rest0 = rest0 || smoothNormals( positionsOf( m ), indexOf( m.geometry ) );
			rest = rest0;

		}

		angles( rest, truths[ i ], err.static );

	} );
	meshes( loaded.smooth.scene ).forEach( ( m, i ) => angles( smoothNormals( positionsOf( m ), indexOf( m.geometry ) ), truths[ i ], err.smooth ) );
	if ( hasNormal ) meshes( loaded.transport.scene ).forEach( ( m, i ) => angles( m.geometry.attributes.normal.array, truths[ i ], err.transport ) );
	if ( hasNormal ) meshes( loaded.split.scene ).forEach( ( m, i ) => angles( m.geometry.attributes.normal.array, truths[ i ], err.split ) );
	if ( hasNormal ) meshes( loaded.auto.scene ).forEach( ( m, i ) => angles( m.geometry.attributes.normal.array, truths[ i ], err.auto ) );

}

console.log( `${packedPath.split( '/' ).pop()} against ${sourcePath.split( '/' ).pop()} (${Math.ceil( times.length / step )} frames):` );
console.log( `  static:    ${stats( err.static )}` );
console.log( `  smooth:    ${stats( err.smooth )}` );
if ( hasNormal ) console.log( `  transport over welded vertices: ${stats( err.transport )}` );
if ( hasNormal ) console.log( `  transport over the primitive's triangles (splits kept): ${stats( err.split )}` );
if ( hasNormal ) console.log( `  the plugin's default (normals 'auto': ${GLTFMorphPCACompression.getInfo( meshes( loaded.auto.scene )[ 0 ] ).normals}): ${stats( err.auto )}` );

// Cost per frame of the CPU path, positions only and with transported normals.
for ( const [ label, k ] of [ [ 'positions only', 'static' ], [ 'positions + normals transported over welded vertices', 'transport' ], [ 'positions + normals transported over the primitive\'s triangles', 'split' ] ] ) {

	if ( k !== 'static' && ! hasNormal ) continue;
	const n = 200;
	const m = meshes( loaded[ k ].scene );
	const t0 = performance.now();
	for ( let i = 0; i < n; i ++ ) {

		m.forEach( ( o ) => o.morphTargetInfluences[ 0 ] = i * 1e-6 ); // a new frame each time
		GLTFMorphPCACompression.update( loaded[ k ].scene );

	}

	console.log( `  CPU path, ${label}: ${( ( performance.now() - t0 ) / n ).toFixed( 3 )} ms per frame` );

}
