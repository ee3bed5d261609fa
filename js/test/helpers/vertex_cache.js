// OBJ frame sequences as glTF vertex caches, for the glTF-Transform tests and the encode-time
// benchmark: the frames of a folder (natural order of the file names, as lib/src/io's reader),
// and a glTF-Transform Document shaped as `morphpack pack DIR` builds one in memory
// (gltf-tools/sample.cpp BuildVertexCacheModel: base = frame 0, one POSITION target per frame
// holding frame - frame 0, a LINEAR weight animation giving target f weight 1 at f / fps).
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { Document } from '@gltf-transform/core';

function naturalCompare( a, b ) {

	const re = /(\d+)|(\D+)/g;
	const x = a.match( re ) || [], y = b.match( re ) || [];
	for ( let i = 0; i < Math.min( x.length, y.length ); i ++ ) {

		const p = x[ i ], q = y[ i ];
		if ( /^\d/.test( p ) && /^\d/.test( q ) ) {

			const d = Number( p ) - Number( q );
			if ( d ) return d;

		} else if ( p !== q ) return p < q ? - 1 : 1;

	}

	return x.length - y.length;

}

function readObj( path ) {

	const v = [], f = [];
	for ( const line of readFileSync( path, 'latin1' ).split( '\n' ) ) {

		if ( line.startsWith( 'v ' ) ) {

			const p = line.trim().split( /\s+/ );
			v.push( Number( p[ 1 ] ), Number( p[ 2 ] ), Number( p[ 3 ] ) );

		} else if ( line.startsWith( 'f ' ) ) {

			const n = v.length / 3;
			const idx = line.trim().split( /\s+/ ).slice( 1 ).map( ( t ) => {

				const i = parseInt( t, 10 );
				return i < 0 ? n + i : i - 1;

			} );
			for ( let k = 1; k + 1 < idx.length; k ++ ) f.push( idx[ 0 ], idx[ k ], idx[ k + 1 ] );

		}

	}

	return { v, f };

}

/** Frames begin .. end - 1 of an OBJ folder: { vertexCount, frameCount, triangles, positions }. */
export function readObjFrames( dir, begin = 0, end = Infinity ) {

	const files = readdirSync( dir ).filter( ( n ) => n.toLowerCase().endsWith( '.obj' ) ).sort( naturalCompare ).slice( begin, end );
	if ( files.length === 0 ) throw new Error( `${dir}: no OBJ frames in ${begin}:${end}` );
	const first = readObj( join( dir, files[ 0 ] ) );
	const V = first.v.length / 3, F = files.length;
	const positions = new Float32Array( V * F * 3 );
	positions.set( first.v );
	for ( let i = 1; i < F; i ++ ) {

		const { v } = readObj( join( dir, files[ i ] ) );
		if ( v.length !== V * 3 ) throw new Error( `${files[ i ]}: ${v.length / 3} vertices, the first frame has ${V}` );
		positions.set( v, i * V * 3 );

	}

	return { vertexCount: V, frameCount: F, triangles: Uint32Array.from( first.f ), positions };

}

/** The vertex-cache glTF of the frames (a Document; write it as .gltf: it has two buffers). */
export function vertexCacheDocument( frames, { name = 'mesh', fps = 30 } = {} ) {

	const { vertexCount: V, frameCount: F, triangles, positions } = frames;
	const doc = new Document();
	const buffer = doc.createBuffer( 'data' ).setURI( `${name}.bin` );
	// The animation times in a buffer of their own: written as .gltf, they get a buffer view of
	// their own, which `morphpack pack` keeps as it is (in one view with the weights, pack would
	// keep the weights' bytes too).
	const timeBuffer = doc.createBuffer( 'times' ).setURI( `${name}-times.bin` );
	const base = positions.slice( 0, V * 3 );
	const prim = doc.createPrimitive()
		.setAttribute( 'POSITION', doc.createAccessor().setType( 'VEC3' ).setArray( base ).setBuffer( buffer ) )
		.setIndices( doc.createAccessor().setType( 'SCALAR' ).setArray( V < 65535 ? Uint16Array.from( triangles ) : Uint32Array.from( triangles ) ).setBuffer( buffer ) );
	for ( let f = 0; f < F; f ++ ) {

		const d = new Float32Array( V * 3 );
		for ( let i = 0; i < d.length; i ++ ) d[ i ] = positions[ f * V * 3 + i ] - base[ i ];
		prim.addTarget( doc.createPrimitiveTarget().setAttribute( 'POSITION', doc.createAccessor().setType( 'VEC3' ).setArray( d ).setBuffer( buffer ) ) );

	}

	const mesh = doc.createMesh( name ).addPrimitive( prim ).setWeights( new Array( F ).fill( 0 ) );
	const node = doc.createNode( name ).setMesh( mesh );
	doc.createScene().addChild( node );
	const times = new Float32Array( F ), weights = new Float32Array( F * F );
	for ( let f = 0; f < F; f ++ ) {

		times[ f ] = f / fps;
		weights[ f * F + f ] = 1;

	}

	const sampler = doc.createAnimationSampler().setInterpolation( 'LINEAR' )
		.setInput( doc.createAccessor().setType( 'SCALAR' ).setArray( times ).setBuffer( timeBuffer ) )
		.setOutput( doc.createAccessor().setType( 'SCALAR' ).setArray( weights ).setBuffer( buffer ) );
	doc.createAnimation( name ).addSampler( sampler ).addChannel( doc.createAnimationChannel().setSampler( sampler ).setTargetNode( node ).setTargetPath( 'weights' ) );
	return doc;

}
