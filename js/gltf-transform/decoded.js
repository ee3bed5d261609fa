// The writer's side of the decoded form (spec/README.md sections 2 and 2.1), computed from a
// decoded stream: per codec vertex the range of its positions over all codec frames (f64, from
// m, B_k, s and the exact integers q, section 10), the scaling c, D, e of section 2.1, the
// animated boxes of section 3.3, and the base / target bounds of the accessors (R22). The
// same arithmetic as gltf-tools/gltf_unpack.cpp (ComputeVertexRanges, ChooseDecodedForm,
// AnimatedBoxes), so that a file written here matches one written by `morphpack pack`.

/** Per codec vertex and axis: lo, hi and frame 0 (3 per vertex, f64), and the largest |p|. */
export function vertexRanges( decoded ) {

	const { vertexCount: V, frameCount: F, basisCount: K, coefficientStep: s } = decoded.info;
	const { mean, basis, quantized: q } = decoded;
	const lo = new Float64Array( V * 3 ), hi = new Float64Array( V * 3 ), frame0 = new Float64Array( V * 3 );
	const c = new Float64Array( K );
	const p = new Float64Array( F );
	let magnitude = 0;
	for ( let v = 0; v < V; v ++ ) {

		for ( let k = 0; k < K; k ++ ) c[ k ] = q[ v * K + k ] * s;
		for ( let a = 0; a < 3; a ++ ) {

			for ( let g = 0; g < F; g ++ ) p[ g ] = mean[ a * F + g ];
			for ( let k = 0; k < K; k ++ ) {

				const ck = c[ k ];
				if ( ck === 0 ) continue;
				const row = k * 3 * F + a * F;
				for ( let g = 0; g < F; g ++ ) p[ g ] += ck * basis[ row + g ];

			}

			let l = Infinity, h = - Infinity;
			for ( let g = 0; g < F; g ++ ) {

				if ( p[ g ] < l ) l = p[ g ];
				if ( p[ g ] > h ) h = p[ g ];

			}

			lo[ v * 3 + a ] = l;
			hi[ v * 3 + a ] = h;
			frame0[ v * 3 + a ] = p[ 0 ];
			magnitude = Math.max( magnitude, Math.abs( l ), Math.abs( h ) );

		}

	}

	return { lo, hi, frame0, magnitude };

}

const f32 = new Float32Array( 1 );
const u32 = new Uint32Array( f32.buffer );

/** The next float32 after float32 x toward +Infinity or -Infinity. */
function nextFloat( x, up ) {

	f32[ 0 ] = x;
	if ( x === 0 ) return up ? 1.401298464324817e-45 : - 1.401298464324817e-45;
	if ( ( x > 0 ) === up ) u32[ 0 ] ++; else u32[ 0 ] --;
	return f32[ 0 ];

}

/** The smallest float32 >= x. */
function roundUp( x ) {

	const f = Math.fround( x );
	return f < x ? nextFloat( f, true ) : f;

}

/** The shortest decimal that reads back as float32 x (as pack prints float32 values). */
export function shortFloat( x ) {

	const f = Math.fround( x );
	if ( f === 0 || ! Number.isFinite( f ) ) return f === 0 ? 0 : f;
	for ( let p = 1; p <= 9; p ++ ) {

		const d = Number( f.toPrecision( p ) );
		if ( Math.fround( d ) === f ) return d;

	}

	return f;

}

/**
 * The scaling of section 2.1 for the codec vertices the primitives use (vertexMaps: per
 * primitive, glTF vertex -> codec vertex): { offset c, scale D (float32), exponent e }.
 */
export function chooseDecodedForm( decoded, ranges, vertexMaps ) {

	const K = decoded.info.basisCount;
	const q = decoded.quantized;
	const lo = [ Infinity, Infinity, Infinity ], hi = [ - Infinity, - Infinity, - Infinity ];
	const f0lo = [ Infinity, Infinity, Infinity ], f0hi = [ - Infinity, - Infinity, - Infinity ];
	let qmax = 0;
	for ( const map of vertexMaps ) {

		for ( const v of map ) {

			for ( let a = 0; a < 3; a ++ ) {

				lo[ a ] = Math.min( lo[ a ], ranges.lo[ v * 3 + a ] );
				hi[ a ] = Math.max( hi[ a ], ranges.hi[ v * 3 + a ] );
				f0lo[ a ] = Math.min( f0lo[ a ], ranges.frame0[ v * 3 + a ] );
				f0hi[ a ] = Math.max( f0hi[ a ], ranges.frame0[ v * 3 + a ] );

			}

			for ( let k = 0; k < K; k ++ ) qmax = Math.max( qmax, Math.abs( q[ v * K + k ] ) );

		}

	}

	const offset = [ 0, 0, 0 ], scale = [ 1, 1, 1 ], exponent = [ 0, 0, 0 ];
	if ( ! ( lo[ 0 ] <= hi[ 0 ] ) ) return { offset, scale, exponent };
	// Section 10's position tolerance.
	const pad = Math.pow( 2, - 16 ) * ( 1 + ranges.magnitude );
	for ( let a = 0; a < 3; a ++ ) {

		offset[ a ] = Math.fround( 0.5 * ( lo[ a ] + hi[ a ] ) - 0.5 * ( f0lo[ a ] + f0hi[ a ] ) );
		let need = pad;
		for ( const map of vertexMaps ) {

			if ( map.length === 0 ) continue;
			let plo = Infinity, phi = - Infinity, blo = Infinity, bhi = - Infinity;
			for ( const v of map ) {

				plo = Math.min( plo, ranges.lo[ v * 3 + a ] );
				phi = Math.max( phi, ranges.hi[ v * 3 + a ] );
				const b = Math.fround( ranges.frame0[ v * 3 + a ] + offset[ a ] );
				blo = Math.min( blo, b );
				bhi = Math.max( bhi, b );

			}

			need = Math.max( need, blo - ( plo - pad ), ( phi + pad ) - bhi );

		}

		scale[ a ] = roundUp( need );
		let e = 0;
		if ( qmax > 0 ) {

			e = Math.floor( Math.log2( scale[ a ] / qmax ) );
			while ( e > - 126 && qmax * Math.pow( 2, e ) > scale[ a ] ) e --;
			while ( e < 103 && qmax * Math.pow( 2, e + 1 ) <= scale[ a ] ) e ++;
			e = Math.min( 103, Math.max( - 126, e ) );

		}

		exponent[ a ] = e;

	}

	return { offset, scale, exponent };

}

/** Per primitive, the box of its decoded positions rounded outward to float32: [min3, max3]. */
export function animatedBoxes( ranges, vertexMaps ) {

	return vertexMaps.map( ( map ) => {

		if ( map.length === 0 ) return null;
		const min = [], max = [];
		for ( let a = 0; a < 3; a ++ ) {

			let l = Infinity, h = - Infinity;
			for ( const v of map ) {

				l = Math.min( l, ranges.lo[ v * 3 + a ] );
				h = Math.max( h, ranges.hi[ v * 3 + a ] );

			}

			let fl = Math.fround( l ), fh = Math.fround( h );
			if ( fl > l ) fl = nextFloat( fl, false );
			if ( fh < h ) fh = nextFloat( fh, true );
			min.push( fl );
			max.push( fh );

		}

		return [ min, max ];

	} );

}

/** The base POSITION values of a primitive: frame 0 (f64) + c, rounded to float32 once. */
export function basePositions( ranges, map, offset ) {

	const out = new Float32Array( map.length * 3 );
	for ( let i = 0; i < map.length; i ++ ) {

		for ( let a = 0; a < 3; a ++ ) out[ i * 3 + a ] = ranges.frame0[ map[ i ] * 3 + a ] + offset[ a ];

	}

	return out;

}

/** min/max of a VEC3 float32 array. */
export function bounds3( array ) {

	const min = [ Infinity, Infinity, Infinity ], max = [ - Infinity, - Infinity, - Infinity ];
	for ( let i = 0; i < array.length; i += 3 ) {

		for ( let a = 0; a < 3; a ++ ) {

			const x = array[ i + a ];
			if ( x < min[ a ] ) min[ a ] = x;
			if ( x > max[ a ] ) max[ a ] = x;

		}

	}

	return { min, max };

}
