// The arithmetic of the decoded form of EXT_morph_pca_compression (spec/README.md section 2):
// base positions frame 0 + c, basis targets q * 2^e, mean targets D, clip and rest weights
// scaled back. A file of the earlier form (extension version 1, no decodedForm) is read with
// c = 0, D = 1, e = 0. Evaluated in f64 and rounded to float32 once (section 10). No three.js
// dependency.

/** The scaling of the earlier form: integer targets, unit mean targets, zero rest weights. */
export const LEGACY_FORM = Object.freeze( {
	legacy: true,
	offset: Object.freeze( [ 0, 0, 0 ] ),
	scale: Object.freeze( [ 1, 1, 1 ] ),
	exponent: Object.freeze( [ 0, 0, 0 ] ),
	basisScale: Object.freeze( [ 1, 1, 1 ] ),
} );

/**
 * The form of a parsed `decodedForm` ({ baseOffset, meanScale, basisExponent }, already checked
 * by R3), or LEGACY_FORM when it is absent: { legacy, offset c (float32 values), scale D
 * (float32 values), exponent e, basisScale 2^e }.
 */
export function decodedForm( json ) {

	if ( json === undefined || json === null ) return LEGACY_FORM;
	const exponent = json.basisExponent.slice();
	return Object.freeze( {
		legacy: false,
		offset: json.baseOffset.map( Math.fround ),
		scale: json.meanScale.map( Math.fround ),
		exponent,
		basisScale: exponent.map( ( e ) => Math.pow( 2, e ) ),
	} );

}

/** The rest weights (codec frame 0): 3K zeros, then -c_a / D_a (float32). */
export function restWeights( K, form ) {

	const w = new Float32Array( 3 * K + 3 );
	for ( let a = 0; a < 3; a ++ ) w[ 3 * K + a ] = - form.offset[ a ] / form.scale[ a ];
	return w;

}

/**
 * The clip weights of section 2 for codec frames first .. first + count - 1 (float32, frame-major,
 * 3K + 3 per frame): t = 3k + a: s (B_k[aF + g] - B_k[aF]) 2^-e_a; t = 3K + a:
 * (m[aF + g] - m[aF] - c_a) / D_a.
 */
export function clipWeights( mean, basis, K, F, s, first, count, form = LEGACY_FORM ) {

	const T = 3 * K + 3;
	const w = new Float32Array( count * T );
	const inv = form.exponent.map( ( e ) => s * Math.pow( 2, - e ) );
	for ( let j = 0; j < count; j ++ ) {

		const g = first + j;
		for ( let k = 0; k < K; k ++ ) {

			for ( let a = 0; a < 3; a ++ ) {

				const row = k * 3 * F + a * F;
				w[ j * T + 3 * k + a ] = inv[ a ] * ( basis[ row + g ] - basis[ row ] );

			}

		}

		for ( let a = 0; a < 3; a ++ ) w[ j * T + 3 * K + a ] = ( mean[ a * F + g ] - mean[ a * F ] - form.offset[ a ] ) / form.scale[ a ];

	}

	return w;

}

/** Axis a of codec vertex c at codec frame 0 plus c_a, in f64 (q: V*K vertex-major). */
export function baseValue( mean, basis, q, K, F, s, c, a, form = LEGACY_FORM ) {

	let p = 0;
	for ( let k = 0; k < K; k ++ ) p += q[ c * K + k ] * basis[ k * 3 * F + a * F ];
	return mean[ a * F ] + s * p + form.offset[ a ];

}

/** The value of target t (0 .. 3K + 2) on its own axis t % 3 for coefficient row `o` (= c * K). */
export function targetValue( q, o, K, t, form = LEGACY_FORM ) {

	const k = Math.floor( t / 3 ), a = t % 3;
	return k < K ? q[ o + k ] * form.basisScale[ a ] : form.scale[ a ];

}
