// The validity rules of EXT_morph_pca_compression (spec/README.md section 6) that a loader checks
// on the glTF JSON and on the decoded data. Each failure throws a MorphPCARuleError whose `code`
// is the rule's code name (conformance/CODES.md). No three.js dependency: plain JSON and arrays.

export const EXTENSION_NAME = 'EXT_morph_pca_compression';

export const RULE_CODES = Object.freeze( {
	EXT_NOT_DECLARED: 'EXT_NOT_DECLARED', // R1
	EXT_REQUIRED_WITHOUT_FALLBACK: 'EXT_REQUIRED_WITHOUT_FALLBACK', // R2
	EXT_PROPERTY_INVALID: 'EXT_PROPERTY_INVALID', // R3
	SECTION_VIEW_INVALID: 'SECTION_VIEW_INVALID', // R4
	SECTION_VIEW_SHARED: 'SECTION_VIEW_SHARED', // R5
	SECTION_COUNT_MISMATCH: 'SECTION_COUNT_MISMATCH', // R6
	HEADER_MISMATCH: 'HEADER_MISMATCH', // R7
	STEP_MISMATCH: 'STEP_MISMATCH', // R8
	PRIMITIVE_COUNT_MISMATCH: 'PRIMITIVE_COUNT_MISMATCH', // R9
	PRIMITIVE_MODE_NOT_TRIANGLES: 'PRIMITIVE_MODE_NOT_TRIANGLES', // R10
	VERTEX_MAP_INVALID: 'VERTEX_MAP_INVALID', // R11
	VERTEX_MAP_OUT_OF_RANGE: 'VERTEX_MAP_OUT_OF_RANGE', // R12
	TRIANGLE_COUNT_MISMATCH: 'TRIANGLE_COUNT_MISMATCH', // R13
	TARGET_LAYOUT_INVALID: 'TARGET_LAYOUT_INVALID', // R14
	CLIP_SAMPLER_INVALID: 'CLIP_SAMPLER_INVALID', // R15
	CLIP_OUTPUT_INVALID: 'CLIP_OUTPUT_INVALID', // R16
	CLIP_RANGE_INVALID: 'CLIP_RANGE_INVALID', // R17
	CLIP_DUPLICATE: 'CLIP_DUPLICATE', // R18
	WEIGHTS_CHANNEL_UNLISTED: 'WEIGHTS_CHANNEL_UNLISTED', // R19
	DEFAULT_WEIGHTS_INVALID: 'DEFAULT_WEIGHTS_INVALID', // R20
	STREAM_INVALID: 'STREAM_INVALID', // R21
	MIN_MAX_MISMATCH: 'MIN_MAX_MISMATCH', // R22
	FALLBACK_MISMATCH: 'FALLBACK_MISMATCH', // R23
	CONNECTIVITY_LAYOUT_INVALID: 'CONNECTIVITY_LAYOUT_INVALID', // R24
	CONNECTIVITY_MISMATCH: 'CONNECTIVITY_MISMATCH', // R25
	DECODED_ACCESSOR_SPARSE: 'DECODED_ACCESSOR_SPARSE', // R26
	STREAM_FEATURES_MISMATCH: 'STREAM_FEATURES_MISMATCH', // R27
	FALLBACK_BUFFER_INVALID: 'FALLBACK_BUFFER_INVALID', // R28
	DERIVED_BOUNDS_INVALID: 'DERIVED_BOUNDS_INVALID', // R29
	DECODED_ACCESSOR_SHARED: 'DECODED_ACCESSOR_SHARED', // R30
	EXT_UNUSED: 'EXT_UNUSED', // R31
	// Not rules of section 6: the validator's codes for core glTF the checks need.
	FILE_INVALID: 'FILE_INVALID',
	GLTF_DATA_INVALID: 'GLTF_DATA_INVALID',
	// The loader's own: a required extension and no usable decoder.
	DECODER_MISSING: 'DECODER_MISSING',
	// The loader's own: progressive loading aborted (AbortSignal, dispose()).
	ABORTED: 'ABORTED',
} );

import { decodedForm, restWeights } from './decoded_form.js';

const C = RULE_CODES;

/** The bitstream features of spec section 3.1 by HEADER flag: bit 0, bit 1. */
export const STREAM_FEATURES = Object.freeze( [ 'connectivity', 'staticTables' ] );

const COMPONENT_SIZES = { 5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4 };
const TYPE_SIZES = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };

/** An Error whose `code` is a rule code of RULE_CODES; `pointer` is the JSON pointer of the field. */
export class MorphPCARuleError extends Error {

	constructor( code, pointer, message, cause ) {

		super( `${EXTENSION_NAME}: ${code}: ${pointer ? pointer + ': ' : ''}${message}` );
		this.name = 'MorphPCARuleError';
		this.code = code;
		this.pointer = pointer;
		if ( cause !== undefined ) this.cause = cause;

	}

}

function fail( code, pointer, message ) {

	throw new MorphPCARuleError( code, pointer, message );

}

const isInt = ( v ) => typeof v === 'number' && Number.isInteger( v );
const isObject = ( v ) => v !== null && typeof v === 'object' && ! Array.isArray( v );

function accessorCount( acc ) {

	return isObject( acc ) && isInt( acc.count ) && acc.count >= 0 ? acc.count : - 1;

}

function accessorIs( acc, type, componentType ) {

	return isObject( acc ) && acc.type === type && acc.componentType === componentType;

}

/**
 * R3: the extension object's schema. Returns a normalised description:
 * { mesh, ptr, V, F, K, n, sections: { header, connectivity, basis, grouping, coarse, levels },
 *   views: [ordered section views], primitives: [{ vertexMap }], clips: [...], step }.
 */
export function parseExtension( json, meshIndex ) {

	const mesh = json.meshes[ meshIndex ];
	const e = mesh.extensions[ EXTENSION_NAME ];
	const ptr = `/meshes/${meshIndex}/extensions/${EXTENSION_NAME}`;
	const bad = ( p, what ) => fail( C.EXT_PROPERTY_INVALID, p, what );
	if ( ! isObject( e ) ) bad( ptr, 'the extension object is not a JSON object' );
	const integer = ( o, p, key, minimum ) => {

		const v = o[ key ];
		if ( v === undefined ) bad( p, `required property '${key}' is missing` );
		if ( ! isInt( v ) ) bad( `${p}/${key}`, `'${key}' is not an integer` );
		if ( v < minimum ) bad( `${p}/${key}`, `'${key}' is ${v}, less than ${minimum}` );
		return v;

	};

	const numbers3 = ( v, p, key, test = Number.isFinite, what = 'finite numbers' ) => {

		if ( ! Array.isArray( v ) || v.length !== 3 || v.some( ( n ) => typeof n !== 'number' || ! test( n ) ) ) bad( p, `'${key}' is not an array of 3 ${what}` );
		return v.slice();

	};

	const x = { mesh: meshIndex, ptr };
	x.V = integer( e, ptr, 'vertexCount', 1 );
	x.F = integer( e, ptr, 'frameCount', 1 );
	x.K = integer( e, ptr, 'basisCount', 0 );
	x.n = integer( e, ptr, 'levelCount', 0 );
	const sp = ptr + '/sections';
	const s = e.sections;
	if ( s === undefined ) bad( ptr, "required property 'sections' is missing" );
	if ( ! isObject( s ) ) bad( sp, "'sections' is not an object" );
	x.sections = {};
	for ( const key of [ 'header', 'basis', 'grouping', 'coarse' ] ) x.sections[ key ] = integer( s, sp, key, 0 );
	if ( s.connectivity !== undefined ) x.sections.connectivity = integer( s, sp, 'connectivity', 0 );
	if ( s.levels === undefined ) bad( sp, "required property 'levels' is missing" );
	if ( ! Array.isArray( s.levels ) ) bad( sp + '/levels', "'levels' is not an array" );
	s.levels.forEach( ( v, i ) => {

		if ( ! isInt( v ) || v < 0 ) bad( `${sp}/levels/${i}`, 'a level view is not a glTFid (integer >= 0)' );

	} );
	x.sections.levels = s.levels.slice();
	if ( e.primitives === undefined ) bad( ptr, "required property 'primitives' is missing" );
	if ( ! Array.isArray( e.primitives ) || e.primitives.length === 0 ) bad( ptr + '/primitives', "'primitives' is not a non-empty array" );
	x.primitives = e.primitives.map( ( po, i ) => {

		const pp = `${ptr}/primitives/${i}`;
		if ( ! isObject( po ) ) bad( pp, 'a primitive entry is not an object' );
		const out = { vertexMap: po.vertexMap !== undefined ? integer( po, pp, 'vertexMap', 0 ) : - 1 };
		// Spec 3.3: animatedMin and animatedMax, both or neither (R3).
		if ( ( po.animatedMin === undefined ) !== ( po.animatedMax === undefined ) ) bad( pp, "'animatedMin' and 'animatedMax' are both present or both absent (spec section 3.3)" );
		for ( const key of [ 'animatedMin', 'animatedMax' ] ) {

			if ( po[ key ] === undefined ) continue;
			out[ key ] = numbers3( po[ key ], `${pp}/${key}`, key );

		}

		return out;

	} );
	if ( e.clips === undefined ) bad( ptr, "required property 'clips' is missing" );
	if ( ! Array.isArray( e.clips ) || e.clips.length === 0 ) bad( ptr + '/clips', "'clips' is not a non-empty array" );
	x.clips = e.clips.map( ( co, i ) => {

		const cp = `${ptr}/clips/${i}`;
		if ( ! isObject( co ) ) bad( cp, 'a clip is not an object' );
		return {
			animation: integer( co, cp, 'animation', 0 ),
			sampler: integer( co, cp, 'sampler', 0 ),
			firstFrame: integer( co, cp, 'firstFrame', 0 ),
			// frameCount >= 1 is R17's; R3 checks that it is an integer.
			frameCount: integer( co, cp, 'frameCount', - Infinity ),
		};

	} );
	const q = e.quantizationStep;
	if ( q === undefined ) bad( ptr, "required property 'quantizationStep' is missing" );
	if ( typeof q !== 'number' || ! ( q > 0 ) || ! Number.isFinite( q ) ) bad( ptr + '/quantizationStep', "'quantizationStep' is not a number > 0" );
	x.step = q;
	for ( const key of [ 'kgError', 'maxError' ] ) {

		const v = e[ key ];
		if ( v !== undefined && ( typeof v !== 'number' || ! ( v >= 0 ) ) ) bad( `${ptr}/${key}`, `'${key}' is not a number >= 0` );

	}

	// Version 2 (spec section 3.1, 3.5): streamFeatures and decodedForm, both or neither.
	const hasFeatures = e.streamFeatures !== undefined, hasForm = e.decodedForm !== undefined;
	if ( hasFeatures !== hasForm ) {

		bad( ptr, hasFeatures ? "'streamFeatures' is present without 'decodedForm' (both or neither, spec section 3.1)"
			: "'decodedForm' is present without 'streamFeatures' (both or neither, spec section 3.1)" );

	}

	x.features = null;
	x.decodedForm = null;
	if ( hasFeatures ) {

		const f = e.streamFeatures;
		const fp = ptr + '/streamFeatures';
		if ( ! Array.isArray( f ) || f.some( ( n ) => typeof n !== 'string' ) ) bad( fp, "'streamFeatures' is not an array of strings" );
		if ( new Set( f ).size !== f.length ) bad( fp, "'streamFeatures' names a feature twice" );
		x.features = f.slice();
		const d = e.decodedForm;
		const dp = ptr + '/decodedForm';
		if ( ! isObject( d ) ) bad( dp, "'decodedForm' is not an object" );
		for ( const key of [ 'baseOffset', 'meanScale', 'basisExponent' ] ) if ( d[ key ] === undefined ) bad( dp, `required property '${key}' is missing` );
		x.decodedForm = {
			baseOffset: numbers3( d.baseOffset, dp + '/baseOffset', 'baseOffset' ),
			meanScale: numbers3( d.meanScale, dp + '/meanScale', 'meanScale', ( n ) => Number.isFinite( n ) && Math.fround( n ) > 0, 'numbers > 0' ),
			basisExponent: numbers3( d.basisExponent, dp + '/basisExponent', 'basisExponent', ( n ) => Number.isInteger( n ) && n >= - 126 && n <= 103, 'integers from -126 to 103' ),
		};
		if ( x.decodedForm.baseOffset.some( ( n ) => ! Number.isFinite( Math.fround( n ) ) ) ) bad( dp + '/baseOffset', "'baseOffset' is not representable as float32" );
		if ( x.decodedForm.meanScale.some( ( n ) => ! Number.isFinite( Math.fround( n ) ) ) ) bad( dp + '/meanScale', "'meanScale' is not representable as float32" );

	}

	x.form = decodedForm( x.decodedForm );
	x.views = [ x.sections.header ];
	x.viewNames = [ 'header' ];
	if ( x.sections.connectivity !== undefined ) {

		x.views.push( x.sections.connectivity );
		x.viewNames.push( 'connectivity' );

	}

	for ( const key of [ 'basis', 'grouping', 'coarse' ] ) {

		x.views.push( x.sections[ key ] );
		x.viewNames.push( key );

	}

	x.sections.levels.forEach( ( v, i ) => {

		x.views.push( v );
		x.viewNames.push( `levels/${i}` );

	} );
	return x;

}

/** R4, R6 for one mesh; `bufferLength(i)` gives buffer i's byteLength when known (else undefined). */
export function checkSections( json, x, bufferLength ) {

	const views = json.bufferViews || [];
	x.views.forEach( ( v, i ) => {

		const p = `${x.ptr}/sections/${x.viewNames[ i ]}`;
		const bv = views[ v ];
		if ( ! isObject( bv ) ) fail( C.SECTION_VIEW_INVALID, p, `bufferViews[${v}] does not exist` );
		if ( bv.byteStride !== undefined || bv.target !== undefined ) fail( C.SECTION_VIEW_INVALID, p, `bufferViews[${v}] has byteStride or target` );
		const offset = bv.byteOffset || 0;
		const buffer = ( json.buffers || [] )[ bv.buffer ];
		if ( ! isInt( bv.buffer ) || ! isObject( buffer ) ) fail( C.SECTION_VIEW_INVALID, p, `bufferViews[${v}].buffer is not a valid buffer` );
		const length = bufferLength ? bufferLength( bv.buffer ) : undefined;
		const limit = Math.min( buffer.byteLength ?? Infinity, length ?? Infinity );
		if ( ! isInt( bv.byteLength ) || ! isInt( offset ) || offset < 0 || offset + bv.byteLength > limit ) {

			fail( C.SECTION_VIEW_INVALID, p, `bufferViews[${v}] (bytes ${offset} + ${bv.byteLength}) lies outside buffers[${bv.buffer}] (${limit} bytes)` );

		}

	} );
	if ( x.sections.levels.length !== x.n ) {

		fail( C.SECTION_COUNT_MISMATCH, x.ptr + '/sections/levels', `sections.levels has ${x.sections.levels.length} entries, levelCount is ${x.n}` );

	}

}

/** R5 across every mesh with the extension. */
export function checkShared( json, exts ) {

	const used = new Map();
	( json.accessors || [] ).forEach( ( a, i ) => {

		if ( ! isObject( a ) ) return;
		if ( isInt( a.bufferView ) && ! used.has( a.bufferView ) ) used.set( a.bufferView, `accessors[${i}]` );
		const sp = a.sparse;
		if ( isObject( sp ) ) {

			if ( isInt( sp.indices?.bufferView ) && ! used.has( sp.indices.bufferView ) ) used.set( sp.indices.bufferView, `accessors[${i}].sparse.indices` );
			if ( isInt( sp.values?.bufferView ) && ! used.has( sp.values.bufferView ) ) used.set( sp.values.bufferView, `accessors[${i}].sparse.values` );

		}

	} );
	( json.images || [] ).forEach( ( im, i ) => {

		if ( isInt( im?.bufferView ) && ! used.has( im.bufferView ) ) used.set( im.bufferView, `images[${i}]` );

	} );
	for ( const x of exts ) {

		x.views.forEach( ( v, i ) => {

			if ( used.has( v ) ) fail( C.SECTION_VIEW_SHARED, `${x.ptr}/sections/${x.viewNames[ i ]}`, `bufferViews[${v}] is already used by ${used.get( v )}` );
			used.set( v, `meshes[${x.mesh}] sections.${x.viewNames[ i ]}` );

		} );

	}

}

/**
 * R9, R10, R11, R14, R24 (layout), the JSON part of R12, for one mesh. Fills x.prims with
 * { positionAccessor, count, indices (accessor index or -1), vertexMap, offset }.
 */
export function checkPrimitives( json, x ) {

	const mesh = json.meshes[ x.mesh ];
	const mp = `/meshes/${x.mesh}`;
	const prims = mesh.primitives;
	if ( ! Array.isArray( prims ) ) fail( C.GLTF_DATA_INVALID, mp, 'primitives is not an array' );
	if ( prims.length !== x.primitives.length ) {

		fail( C.PRIMITIVE_COUNT_MISMATCH, x.ptr + '/primitives', `the extension has ${x.primitives.length} primitive entries, the mesh ${prims.length} primitives` );

	}

	const conn = x.sections.connectivity !== undefined;
	if ( conn && prims.length !== 1 ) {

		fail( C.CONNECTIVITY_LAYOUT_INVALID, mp + '/primitives', `with sections.connectivity the mesh must have exactly one primitive, it has ${prims.length}` );

	}

	const accessors = json.accessors || [];
	const T = 3 * x.K + 3;
	let offset = 0;
	x.prims = prims.map( ( prim, p ) => {

		const pp = `${mp}/primitives/${p}`;
		const xp = `${x.ptr}/primitives/${p}`;
		if ( ! isObject( prim ) ) fail( C.GLTF_DATA_INVALID, pp, 'the primitive is not an object' );
		const pos = prim.attributes?.POSITION;
		const posAcc = isInt( pos ) ? accessors[ pos ] : undefined;
		const n = accessorCount( posAcc );
		if ( n < 0 ) fail( C.TARGET_LAYOUT_INVALID, pp + '/attributes', 'the primitive has no valid POSITION accessor' );
		if ( ! accessorIs( posAcc, 'VEC3', 5126 ) ) fail( C.TARGET_LAYOUT_INVALID, pp + '/attributes/POSITION', `POSITION accessors[${pos}] is not VEC3 FLOAT` );
		// R14 (spec section 12): Draco would supply POSITION in its own vertex order and no
		// morph targets; the decoded form needs both in the glTF order.
		if ( isObject( prim.extensions ) && prim.extensions.KHR_draco_mesh_compression !== undefined ) {

			fail( C.TARGET_LAYOUT_INVALID, pp + '/extensions/KHR_draco_mesh_compression', 'a primitive of a compressed mesh has KHR_draco_mesh_compression (Draco supplies POSITION in its own vertex order and no morph targets)' );

		}

		const targets = Array.isArray( prim.targets ) ? prim.targets : [];
		if ( targets.length !== T ) fail( C.TARGET_LAYOUT_INVALID, prim.targets ? pp + '/targets' : pp, `the primitive has ${targets.length} morph targets, 3K + 3 = ${T}` );
		targets.forEach( ( t, i ) => {

			const tp = `${pp}/targets/${i}`;
			if ( ! isObject( t ) || Object.keys( t ).length !== 1 || ! isInt( t.POSITION ) || ! isObject( accessors[ t.POSITION ] ) ) {

				fail( C.TARGET_LAYOUT_INVALID, tp, `target ${i} does not have exactly one attribute, a valid POSITION` );

			}

			const ta = accessors[ t.POSITION ];
			if ( ! accessorIs( ta, 'VEC3', 5126 ) || accessorCount( ta ) !== n ) {

				fail( C.TARGET_LAYOUT_INVALID, tp + '/POSITION', `target ${i} POSITION accessors[${t.POSITION}] is not VEC3 FLOAT with ${n} elements` );

			}

		} );
		if ( prim.mode !== undefined && prim.mode !== 4 ) fail( C.PRIMITIVE_MODE_NOT_TRIANGLES, pp + '/mode', 'mode is not 4 (TRIANGLES)' );
		const info = { positionAccessor: pos, count: n, indices: isInt( prim.indices ) ? prim.indices : - 1, vertexMap: x.primitives[ p ].vertexMap, offset };
		offset += n;
		if ( conn ) {

			if ( info.vertexMap >= 0 ) fail( C.CONNECTIVITY_LAYOUT_INVALID, xp + '/vertexMap', 'with sections.connectivity the primitive must not have a vertexMap' );
			const acc = info.indices >= 0 ? accessors[ info.indices ] : undefined;
			if ( ! isObject( acc ) ) fail( C.CONNECTIVITY_LAYOUT_INVALID, prim.indices !== undefined ? pp + '/indices' : pp, 'with sections.connectivity the primitive must have a valid indices accessor' );
			const typeOk = acc.type === 'SCALAR' && ( acc.componentType === 5125 || ( acc.componentType === 5123 && x.V <= 65535 ) );
			if ( ! typeOk || acc.bufferView !== undefined || acc.sparse !== undefined || accessorCount( acc ) < 0 ) {

				fail( C.CONNECTIVITY_LAYOUT_INVALID, pp + '/indices', `with sections.connectivity indices accessors[${info.indices}] must be SCALAR UNSIGNED_INT (or UNSIGNED_SHORT when vertexCount <= 65535) with neither bufferView nor sparse` );

			}

			if ( n !== x.V ) fail( C.CONNECTIVITY_LAYOUT_INVALID, pp + '/attributes/POSITION', `with sections.connectivity the POSITION count ${n} must equal vertexCount ${x.V}` );
			return info;

		}

		if ( info.indices >= 0 ) {

			const acc = accessors[ info.indices ];
			if ( ! isObject( acc ) ) fail( C.GLTF_DATA_INVALID, pp + '/indices', 'indices is not a valid accessor index' );
			if ( accessorCount( acc ) % 3 !== 0 ) fail( C.PRIMITIVE_MODE_NOT_TRIANGLES, pp + '/indices', `the index count ${acc.count} is not a multiple of 3` );

		} else if ( n % 3 !== 0 ) {

			fail( C.PRIMITIVE_MODE_NOT_TRIANGLES, pp, `the primitive has no indices and its POSITION count ${n} is not a multiple of 3` );

		}

		if ( info.vertexMap >= 0 ) {

			const acc = accessors[ info.vertexMap ];
			if ( ! isObject( acc ) ) fail( C.VERTEX_MAP_INVALID, xp + '/vertexMap', `accessors[${info.vertexMap}] does not exist` );
			if ( acc.type !== 'SCALAR' || ! [ 5121, 5123, 5125 ].includes( acc.componentType ) || acc.normalized === true ||
				acc.sparse !== undefined || acc.bufferView === undefined || accessorCount( acc ) !== n ) {

				fail( C.VERTEX_MAP_INVALID, xp + '/vertexMap', `accessors[${info.vertexMap}] is not a SCALAR unsigned integer accessor with a bufferView, not normalized, not sparse, with the POSITION count ${n}` );

			}

		} else if ( info.offset + n > x.V ) {

			fail( C.VERTEX_MAP_OUT_OF_RANGE, xp, `the concatenation map takes codec vertices ${info.offset} .. ${info.offset + n - 1}, vertexCount is ${x.V}` );

		}

		return info;

	} );

}

/** R17, R15, R16 for one mesh (the validator's order within a clip). */
export function checkClips( json, x ) {

	const T = 3 * x.K + 3;
	const accessors = json.accessors || [];
	x.clips.forEach( ( clip, c ) => {

		const cp = `${x.ptr}/clips/${c}`;
		if ( clip.frameCount < 1 || clip.firstFrame + clip.frameCount > x.F ) {

			fail( C.CLIP_RANGE_INVALID, cp + '/frameCount', `frames ${clip.firstFrame} + ${clip.frameCount} do not lie within frameCount ${x.F}` );

		}

		const anim = ( json.animations || [] )[ clip.animation ];
		if ( ! isObject( anim ) ) fail( C.CLIP_SAMPLER_INVALID, cp + '/animation', `animations[${clip.animation}] does not exist` );
		const sampler = Array.isArray( anim.samplers ) ? anim.samplers[ clip.sampler ] : undefined;
		if ( ! isObject( sampler ) ) fail( C.CLIP_SAMPLER_INVALID, cp + '/sampler', `animations[${clip.animation}].samplers[${clip.sampler}] does not exist` );
		const sp = `/animations/${clip.animation}/samplers/${clip.sampler}`;
		if ( sampler.interpolation !== undefined && sampler.interpolation !== 'LINEAR' && sampler.interpolation !== 'STEP' ) {

			fail( C.CLIP_SAMPLER_INVALID, sp + '/interpolation', 'the interpolation is not LINEAR or STEP' );

		}

		const inAcc = isInt( sampler.input ) ? accessors[ sampler.input ] : undefined;
		if ( accessorCount( inAcc ) !== clip.frameCount ) {

			fail( C.CLIP_SAMPLER_INVALID, sp + '/input', `the input accessor does not exist or its count is not the clip's frameCount ${clip.frameCount}` );

		}

		( Array.isArray( anim.channels ) ? anim.channels : [] ).forEach( ( ch, i ) => {

			if ( ! isObject( ch ) || ch.sampler !== clip.sampler ) return;
			const node = ( json.nodes || [] )[ ch.target?.node ];
			if ( ch.target?.path !== 'weights' || ! isObject( node ) || node.mesh !== x.mesh ) {

				fail( C.CLIP_SAMPLER_INVALID, `/animations/${clip.animation}/channels/${i}`, `a channel using the clip's sampler does not target the weights of a node with mesh ${x.mesh}` );

			}

		} );
		const outAcc = isInt( sampler.output ) ? accessors[ sampler.output ] : undefined;
		if ( ! accessorIs( outAcc, 'SCALAR', 5126 ) || accessorCount( outAcc ) !== clip.frameCount * T ) {

			fail( C.CLIP_OUTPUT_INVALID, sp + '/output', `the output accessor is not SCALAR FLOAT with frameCount * (3K + 3) = ${clip.frameCount * T} elements` );

		}

		clip.input = sampler.input;
		clip.output = sampler.output;

	} );

}

/** R18 across meshes. */
export function checkDuplicateClips( exts ) {

	const seen = new Set();
	for ( const x of exts ) {

		x.clips.forEach( ( clip, c ) => {

			const key = clip.animation + ':' + clip.sampler;
			if ( seen.has( key ) ) fail( C.CLIP_DUPLICATE, `${x.ptr}/clips/${c}`, `animations[${clip.animation}].samplers[${clip.sampler}] is listed by an earlier clip` );
			seen.add( key );

		} );

	}

}

/** Whether a JSON pointer names the weights of mesh m, of a node instantiating it, or an element of them. */
function pointsAtWeights( json, m, pointer ) {

	const names = ( prefix ) => pointer === prefix || pointer.startsWith( prefix + '/' );
	if ( names( `/meshes/${m}/weights` ) ) return true;
	return ( json.nodes || [] ).some( ( node, n ) => isObject( node ) && node.mesh === m && names( `/nodes/${n}/weights` ) );

}

/** R19, R20 for one mesh. */
export function checkChannelsAndWeights( json, x ) {

	const listed = new Set( x.clips.map( ( c ) => c.animation + ':' + c.sampler ) );
	( json.animations || [] ).forEach( ( anim, a ) => {

		( anim?.channels || [] ).forEach( ( ch, i ) => {

			// R19 (spec section 12): a KHR_animation_pointer channel must not drive the weights
			// of this mesh or of a node that instantiates it; only the clips do.
			const pointer = ch?.target?.extensions?.KHR_animation_pointer?.pointer;
			if ( typeof pointer === 'string' && pointsAtWeights( json, x.mesh, pointer ) ) {

				fail( C.WEIGHTS_CHANNEL_UNLISTED, `/animations/${a}/channels/${i}`, `a KHR_animation_pointer channel (${pointer}) drives the weights of mesh ${x.mesh}, which only its clips may drive` );

			}

			const node = ( json.nodes || [] )[ ch?.target?.node ];
			if ( ch?.target?.path !== 'weights' || ! isObject( node ) || node.mesh !== x.mesh ) return;
			if ( ! listed.has( a + ':' + ch.sampler ) ) {

				fail( C.WEIGHTS_CHANNEL_UNLISTED, `/animations/${a}/channels/${i}`, `the channel drives the weights of mesh ${x.mesh} with samplers[${ch.sampler}], which is not one of its clips` );

			}

		} );

	} );
	// R20: the rest weights (frame 0) of section 2, within the tolerance of section 10; in a
	// file of the earlier form, when present, 3K + 3 zeros.
	const T = 3 * x.K + 3;
	const rest = restWeights( x.K, x.form );
	// The magnitude per axis (section 10): the rest weights t with t mod 3 = a.
	const magnitude = [ 0, 0, 0 ];
	rest.forEach( ( v, t ) => {

		magnitude[ t % 3 ] = Math.max( magnitude[ t % 3 ], Math.abs( v ) );

	} );
	const check = ( w, p ) => {

		if ( w === undefined ) {

			if ( ! x.form.legacy && p.startsWith( '/meshes/' ) ) fail( C.DEFAULT_WEIGHTS_INVALID, `/meshes/${x.mesh}`, `mesh.weights is missing (required with decodedForm: the ${T} rest weights)` );
			return;

		}

		if ( ! Array.isArray( w ) || w.length !== T ) fail( C.DEFAULT_WEIGHTS_INVALID, p, `the weights are not an array of 3K + 3 = ${T} numbers` );
		for ( let t = 0; t < T; t ++ ) {

			if ( typeof w[ t ] !== 'number' || ! ( Math.abs( w[ t ] - rest[ t ] ) <= tolerance( magnitude[ t % 3 ] ) ) ) {

				fail( C.DEFAULT_WEIGHTS_INVALID, `${p}/${t}`, x.form.legacy
					? `the weights are not ${T} zeros (3K + 3; a file without decodedForm)`
					: `weight ${t} is ${w[ t ]}, the rest weight (codec frame 0: 3K zeros, then -c/D) is ${rest[ t ]}` );

			}

		}

	};

	check( json.meshes[ x.mesh ].weights, `/meshes/${x.mesh}/weights` );
	( json.nodes || [] ).forEach( ( node, i ) => {

		if ( node?.mesh === x.mesh ) check( node.weights, `/nodes/${i}/weights` );

	} );

}

/** The accessors of the decoded form of one mesh (section 2), for R2 and for skipping fallback data. */
export function decodedAccessors( json, x ) {

	const out = [];
	for ( const prim of json.meshes[ x.mesh ].primitives ) {

		if ( isInt( prim.attributes?.POSITION ) ) out.push( prim.attributes.POSITION );
		if ( x.sections.connectivity !== undefined && isInt( prim.indices ) ) out.push( prim.indices );
		for ( const t of prim.targets || [] ) if ( isInt( t?.POSITION ) ) out.push( t.POSITION );

	}

	for ( const c of x.clips ) {

		const sampler = json.animations?.[ c.animation ]?.samplers?.[ c.sampler ];
		if ( isInt( sampler?.output ) ) out.push( sampler.output );

	}

	return out;

}

/**
 * R30: every accessor of the decoded form and every vertexMap accessor of a compressed mesh is
 * used once in the asset, at its place (the extension supplies or owns its data, section 12).
 * Called after R9 .. R20 passed, so each of those places is itself valid.
 */
export function checkDecodedShared( json, exts ) {

	const uses = new Map();
	const use = ( a, ptr ) => {

		if ( ! isInt( a ) ) return;
		if ( ! uses.has( a ) ) uses.set( a, [] );
		uses.get( a ).push( ptr );

	};

	const useAll = ( o, ptr ) => {

		if ( isObject( o ) ) for ( const [ k, a ] of Object.entries( o ) ) use( a, `${ptr}/${k}` );

	};

	( json.meshes || [] ).forEach( ( mesh, m ) => {

		( mesh?.primitives || [] ).forEach( ( prim, p ) => {

			const pp = `/meshes/${m}/primitives/${p}`;
			useAll( prim?.attributes, pp + '/attributes' );
			use( prim?.indices, pp + '/indices' );
			( prim?.targets || [] ).forEach( ( t, i ) => useAll( t, `${pp}/targets/${i}` ) );

		} );
		( mesh?.extensions?.[ EXTENSION_NAME ]?.primitives || [] ).forEach( ( po, p ) => use( po?.vertexMap, `/meshes/${m}/extensions/${EXTENSION_NAME}/primitives/${p}/vertexMap` ) );

	} );
	( json.animations || [] ).forEach( ( anim, a ) => ( anim?.samplers || [] ).forEach( ( s, i ) => {

		use( s?.input, `/animations/${a}/samplers/${i}/input` );
		use( s?.output, `/animations/${a}/samplers/${i}/output` );

	} ) );
	( json.skins || [] ).forEach( ( skin, i ) => use( skin?.inverseBindMatrices, `/skins/${i}/inverseBindMatrices` ) );
	( json.nodes || [] ).forEach( ( node, i ) => useAll( node?.extensions?.EXT_mesh_gpu_instancing?.attributes, `/nodes/${i}/extensions/EXT_mesh_gpu_instancing/attributes` ) );
	for ( const x of exts ) {

		const owned = decodedAccessors( json, x );
		for ( const po of x.primitives ) if ( po.vertexMap >= 0 ) owned.push( po.vertexMap );
		for ( const a of owned ) {

			const u = uses.get( a ) || [];
			if ( u.length > 1 ) fail( C.DECODED_ACCESSOR_SHARED, `/accessors/${a}`, `accessors[${a}] belongs to the decoded form of mesh ${x.mesh} and is used by ${u.length} places: ${u.join( ', ' )}` );

		}

	}

}

/**
 * R31 (validate mode; a loader need not check it, spec section 11): the extension is in
 * extensionsUsed only when a mesh has its extension object (a fallback marker alone does not count).
 */
export function checkUnused( json, meshesWithExtension ) {

	if ( meshesWithExtension === 0 && ( json.extensionsUsed || [] ).includes( EXTENSION_NAME ) ) {

		fail( C.EXT_UNUSED, '/extensionsUsed', `${EXTENSION_NAME} is in extensionsUsed, but no mesh has its extension object` );

	}

}

/**
 * Spec section 8.1 step 1, from the JSON alone (before any section is fetched): a name of
 * streamFeatures that this version does not define is refused (R27: no HEADER flag of this
 * bitstream version can match it). Returns the known features the decoder lacks (`supported`:
 * the names it implements); the caller refuses the stream when there are any.
 */
export function checkStreamFeatureNames( x, supported = STREAM_FEATURES ) {

	if ( ! x.features ) return [];
	x.features.forEach( ( f, i ) => {

		if ( ! STREAM_FEATURES.includes( f ) ) {

			fail( C.STREAM_FEATURES_MISMATCH, `${x.ptr}/streamFeatures/${i}`, `'${f}' is not a bitstream feature of this version (${STREAM_FEATURES.join( ', ' )}): the stream needs a later decoder` );

		}

	} );
	return x.features.filter( ( f ) => ! supported.includes( f ) );

}

/** R26: no accessor of the decoded form has `sparse`. */
export function checkNotSparse( json, x ) {

	for ( const a of decodedAccessors( json, x ) ) {

		const acc = json.accessors[ a ];
		if ( isObject( acc ) && acc.sparse !== undefined ) {

			fail( C.DECODED_ACCESSOR_SPARSE, `/accessors/${a}/sparse`, `accessors[${a}] of the decoded form of mesh ${x.mesh} has sparse (the extension supplies its data)` );

		}

	}

}

/**
 * R28: every buffer's fallback marker has fallbackByteOffset from 0 to byteLength, and the buffer
 * views at or after it are used only by accessors of the decoded form of the meshes `exts`.
 * Returns a Map buffer index -> fallbackByteOffset.
 */
export function checkFallbackMarkers( json, exts ) {

	const markers = new Map();
	const decoded = new Set();
	for ( const x of exts ) for ( const a of decodedAccessors( json, x ) ) decoded.add( a );
	const users = new Map(); // buffer view -> what uses it other than a decoded accessor
	const use = ( v, what ) => {

		if ( isInt( v ) && ! users.has( v ) ) users.set( v, what );

	};

	( json.accessors || [] ).forEach( ( a, i ) => {

		if ( ! isObject( a ) ) return;
		if ( ! decoded.has( i ) ) use( a.bufferView, `accessors[${i}]` );
		if ( isObject( a.sparse ) ) {

			use( a.sparse.indices?.bufferView, `accessors[${i}].sparse.indices` );
			use( a.sparse.values?.bufferView, `accessors[${i}].sparse.values` );

		}

	} );
	( json.images || [] ).forEach( ( im, i ) => use( im?.bufferView, `images[${i}]` ) );
	for ( const x of exts ) x.views.forEach( ( v, i ) => use( v, `meshes[${x.mesh}] sections.${x.viewNames[ i ]}` ) );
	( json.buffers || [] ).forEach( ( b, i ) => {

		const m = isObject( b ) && isObject( b.extensions ) ? b.extensions[ EXTENSION_NAME ] : undefined;
		if ( m === undefined ) return;
		const p = `/buffers/${i}/extensions/${EXTENSION_NAME}`;
		if ( ! isObject( m ) ) fail( C.FALLBACK_BUFFER_INVALID, p, 'the fallback marker is not an object' );
		const o = m.fallbackByteOffset;
		if ( ! isInt( o ) || o < 0 || ( isInt( b.byteLength ) && o > b.byteLength ) ) {

			fail( C.FALLBACK_BUFFER_INVALID, p + '/fallbackByteOffset', `fallbackByteOffset ${o} is not an integer from 0 to the buffer's byteLength ${b.byteLength}` );

		}

		( json.bufferViews || [] ).forEach( ( bv, v ) => {

			if ( ! isObject( bv ) || bv.buffer !== i ) return;
			const end = ( bv.byteOffset || 0 ) + ( bv.byteLength || 0 );
			if ( end > o && users.has( v ) ) {

				fail( C.FALLBACK_BUFFER_INVALID, p + '/fallbackByteOffset', `bufferViews[${v}] (bytes up to ${end}) reaches fallbackByteOffset ${o} but is used by ${users.get( v )}, not only by accessors of the decoded form` );

			}

		} );
		markers.set( i, o );

	} );
	return markers;

}

/** R27 against the HEADER's flags (after readHeader). */
export function checkStreamFeatures( x, info ) {

	if ( ! x.features ) return;
	const want = [];
	if ( info.hasConnectivity ) want.push( 'connectivity' );
	if ( info.hasStaticTables ) want.push( 'staticTables' );
	const have = new Set( x.features );
	if ( want.length !== have.size || want.some( ( f ) => ! have.has( f ) ) ) {

		fail( C.STREAM_FEATURES_MISMATCH, x.ptr + '/streamFeatures', `streamFeatures is [${x.features.join( ', ' )}], the HEADER's flags set [${want.join( ', ' )}]` );

	}

}

/**
 * R29 for primitive p (validate mode): `lo`, `hi` bound the primitive's decoded positions over
 * every codec frame (f64). The box derived from the accessors' min/max (section 2.1) contains
 * them, and animatedMin / animatedMax bound them within the tolerance of section 10.
 */
export function checkDerivedBounds( json, x, p, lo, hi ) {

	if ( x.form.legacy ) return;
	const prim = json.meshes[ x.mesh ].primitives[ p ];
	const accessors = json.accessors;
	const magnitude = Math.max( ...lo.map( Math.abs ), ...hi.map( Math.abs ) );
	const tol = tolerance( magnitude );
	const base = accessors[ prim.attributes.POSITION ];
	const reach = [ 0, 0, 0 ];
	for ( const t of prim.targets ) {

		const acc = accessors[ t.POSITION ];
		for ( let a = 0; a < 3; a ++ ) reach[ a ] = Math.max( reach[ a ], Math.abs( acc.min?.[ a ] ?? 0 ), Math.abs( acc.max?.[ a ] ?? 0 ) );

	}

	for ( let a = 0; a < 3; a ++ ) {

		const dlo = base.min[ a ] - reach[ a ], dhi = base.max[ a ] + reach[ a ];
		if ( ! ( dlo <= lo[ a ] + tol && dhi >= hi[ a ] - tol ) ) {

			fail( C.DERIVED_BOUNDS_INVALID, `/meshes/${x.mesh}/primitives/${p}`, `axis ${a}: the box derived from min/max (section 2.1) is [${dlo}, ${dhi}], the decoded positions reach [${lo[ a ]}, ${hi[ a ]}]` );

		}

	}

	const e = x.primitives[ p ];
	const ep = `${x.ptr}/primitives/${p}`;
	for ( let a = 0; a < 3; a ++ ) {

		if ( e.animatedMin && ! ( Math.abs( Math.fround( e.animatedMin[ a ] ) - lo[ a ] ) <= tol ) ) {

			fail( C.DERIVED_BOUNDS_INVALID, `${ep}/animatedMin/${a}`, `animatedMin[${a}] is ${e.animatedMin[ a ]}, the decoded positions' minimum is ${lo[ a ]}` );

		}

		if ( e.animatedMax && ! ( Math.abs( Math.fround( e.animatedMax[ a ] ) - hi[ a ] ) <= tol ) ) {

			fail( C.DERIVED_BOUNDS_INVALID, `${ep}/animatedMax/${a}`, `animatedMax[${a}] is ${e.animatedMax[ a ]}, the decoded positions' maximum is ${hi[ a ]}` );

		}

	}

}

/** R2 (validate mode). */
export function checkFallbackDeclared( json, x ) {

	if ( ( json.extensionsRequired || [] ).includes( EXTENSION_NAME ) ) return;
	for ( const a of decodedAccessors( json, x ) ) {

		if ( isObject( json.accessors[ a ] ) && json.accessors[ a ].bufferView === undefined ) {

			fail( C.EXT_REQUIRED_WITHOUT_FALLBACK, `/accessors/${a}`, `accessors[${a}] of the decoded form of mesh ${x.mesh} has no bufferView, and ${EXTENSION_NAME} is not in extensionsRequired` );

		}

	}

}

/** R7, R8, R25 against the HEADER's info (MorphpackDecoder.readHeader); R24's count, R13. */
export function checkHeader( json, x, info, triangleCount ) {

	for ( const [ key, letter, h ] of [ [ 'vertexCount', 'V', info.vertexCount ], [ 'frameCount', 'F', info.frameCount ],
		[ 'basisCount', 'K', info.basisCount ], [ 'levelCount', 'n', info.levelCount ] ] ) {

		const v = { vertexCount: x.V, frameCount: x.F, basisCount: x.K, levelCount: x.n }[ key ];
		if ( v !== h ) fail( C.HEADER_MISMATCH, `${x.ptr}/${key}`, `${key} is ${v}, the HEADER's ${letter} is ${h}` );

	}

	// R8: the JSON number read as float32 equals the HEADER's float32 step exactly.
	const step32 = Math.fround( x.step );
	if ( step32 !== Math.fround( info.coefficientStep ) ) {

		fail( C.STEP_MISMATCH, x.ptr + '/quantizationStep', `quantizationStep ${x.step} differs from the HEADER's step ${info.coefficientStep}` );

	}

	const conn = x.sections.connectivity !== undefined;
	if ( conn !== Boolean( info.hasConnectivity ) ) {

		fail( C.CONNECTIVITY_MISMATCH, conn ? x.ptr + '/sections/connectivity' : x.ptr + '/sections',
			conn ? 'sections.connectivity is present, but the HEADER has no connectivity flag (flags bit 0)'
				: 'the HEADER flags a CONNECTIVITY section (flags bit 0), but sections.connectivity is absent' );

	}

	if ( conn ) {

		const p = x.prims[ 0 ];
		const count = json.accessors[ p.indices ].count;
		if ( count !== 3 * info.triangleCount ) {

			fail( C.CONNECTIVITY_LAYOUT_INVALID, `/meshes/${x.mesh}/primitives/0/indices`, `with sections.connectivity indices accessors[${p.indices}] has count ${count}, 3T = ${3 * info.triangleCount} (HEADER)` );

		}

	} else if ( triangleCount !== info.triangleCount ) {

		fail( C.TRIANGLE_COUNT_MISMATCH, x.ptr, `the primitives give ${triangleCount} triangles (degenerate welded triangles dropped), the HEADER's T is ${info.triangleCount}` );

	}

}

/**
 * R12 on the vertex map values, and section 4's triangle list. `maps[p]` is the primitive's vertex
 * map (typed array or null for the concatenation map), `indices[p]` its index array or null.
 * Returns { maps: Uint32Array per primitive, triangles: Uint32Array }.
 */
export function buildTriangleList( x, mapArrays, indexArrays ) {

	const maps = x.prims.map( ( p, i ) => {

		const src = mapArrays[ i ];
		const map = new Uint32Array( p.count );
		if ( src ) {

			for ( let j = 0; j < p.count; j ++ ) {

				const v = src[ j ];
				if ( ! ( v < x.V ) ) fail( C.VERTEX_MAP_OUT_OF_RANGE, `${x.ptr}/primitives/${i}/vertexMap`, `element ${j} is ${v}, vertexCount is ${x.V}` );
				map[ j ] = v;

			}

		} else {

			for ( let j = 0; j < p.count; j ++ ) map[ j ] = p.offset + j;

		}

		return map;

	} );
	if ( x.sections.connectivity !== undefined ) return { maps, triangles: null };
	let total = 0;
	for ( let i = 0; i < x.prims.length; i ++ ) total += indexArrays[ i ] ? indexArrays[ i ].length : x.prims[ i ].count;
	const tri = new Uint32Array( total );
	let t = 0;
	x.prims.forEach( ( p, i ) => {

		const idx = indexArrays[ i ];
		const map = maps[ i ];
		const count = idx ? idx.length : p.count;
		for ( let j = 0; j + 2 < count; j += 3 ) {

			const i0 = idx ? idx[ j ] : j, i1 = idx ? idx[ j + 1 ] : j + 1, i2 = idx ? idx[ j + 2 ] : j + 2;
			if ( ! ( i0 < p.count && i1 < p.count && i2 < p.count ) ) {

				fail( C.GLTF_DATA_INVALID, `/accessors/${p.indices}`, `an index is not below the POSITION count ${p.count}` );

			}

			const a = map[ i0 ], b = map[ i1 ], c = map[ i2 ];
			if ( a === b || b === c || a === c ) continue;
			tri[ t ++ ] = a; tri[ t ++ ] = b; tri[ t ++ ] = c;

		}

	} );
	return { maps, triangles: tri.slice( 0, t ) };

}

/** Section 10's tolerance: 2^-16 (1 + M). */
export function tolerance( magnitude ) {

	return Math.pow( 2, - 16 ) * ( 1 + Math.abs( magnitude ) );

}

/**
 * R22 for one accessor of the decoded form: `lo`, `hi` the decoded data's per-axis bounds,
 * `exact` for targets (f32 equality), else within the tolerance of `magnitude`.
 */
export function checkMinMax( json, accessorIndex, what, lo, hi, exact, magnitude ) {

	const acc = json.accessors[ accessorIndex ];
	const p = `/accessors/${accessorIndex}`;
	const mn = acc.min, mx = acc.max;
	if ( ! Array.isArray( mn ) || ! Array.isArray( mx ) || mn.length !== 3 || mx.length !== 3 ) fail( C.MIN_MAX_MISMATCH, p, `${what} has no min and max of 3 numbers` );
	for ( let a = 0; a < 3; a ++ ) {

		if ( typeof mn[ a ] !== 'number' || typeof mx[ a ] !== 'number' ) fail( C.MIN_MAX_MISMATCH, p, `${what} has a min or max that is not a number` );
		const good = exact
			? Math.fround( mn[ a ] ) === Math.fround( lo[ a ] ) && Math.fround( mx[ a ] ) === Math.fround( hi[ a ] )
			: Math.abs( mn[ a ] - lo[ a ] ) <= tolerance( magnitude ) && Math.abs( mx[ a ] - hi[ a ] ) <= tolerance( magnitude );
		if ( ! good ) fail( C.MIN_MAX_MISMATCH, p, `${what} has min[${a}] ${mn[ a ]}, max[${a}] ${mx[ a ]}; the decoded data's bounds are ${lo[ a ]}, ${hi[ a ]}` );

	}

}

export function failFallback( accessorIndex, message ) {

	fail( C.FALLBACK_MISMATCH, `/accessors/${accessorIndex}`, message );

}

/**
 * The GLB container (validate mode): a BIN chunk shorter than buffers[0].byteLength is a file cut
 * short. `bodyLength` is the BIN chunk's byte count, undefined for a .gltf.
 */
export function checkContainer( json, bodyLength ) {

	const b = ( json.buffers || [] )[ 0 ];
	if ( bodyLength === undefined || ! isObject( b ) || b.uri !== undefined ) return;
	if ( isInt( b.byteLength ) && bodyLength < b.byteLength ) {

		fail( C.FILE_INVALID, '/buffers/0/byteLength', `the GLB's BIN chunk has ${bodyLength} bytes, buffers[0].byteLength is ${b.byteLength}: the file is cut short` );

	}

}

/** R1 (validate mode). */
export function checkDeclared( json, exts ) {

	if ( exts.length && ! ( json.extensionsUsed || [] ).includes( EXTENSION_NAME ) ) {

		fail( C.EXT_NOT_DECLARED, json.extensionsUsed ? '/extensionsUsed' : '', `${EXTENSION_NAME} is used by meshes[${exts[ 0 ].mesh}] but not declared in extensionsUsed` );

	}

}

/**
 * Core glTF data the checks need (validate mode): every accessor lies inside its buffer view and
 * every buffer view inside its buffer (`bufferLength(i)` when known).
 */
export function checkCoreData( json, bufferLength, sectionViews ) {

	( json.bufferViews || [] ).forEach( ( bv, i ) => {

		if ( sectionViews.has( i ) ) return; // R4's
		const len = bufferLength( bv.buffer );
		const end = ( bv.byteOffset || 0 ) + bv.byteLength;
		if ( len !== undefined && end > len ) fail( C.GLTF_DATA_INVALID, `/bufferViews/${i}`, `bytes ${bv.byteOffset || 0} + ${bv.byteLength} lie outside buffers[${bv.buffer}] (${len} bytes)` );

	} );
	( json.accessors || [] ).forEach( ( acc, i ) => {

		if ( ! isInt( acc.bufferView ) ) return;
		const bv = json.bufferViews?.[ acc.bufferView ];
		if ( ! isObject( bv ) ) fail( C.GLTF_DATA_INVALID, `/accessors/${i}/bufferView`, `bufferViews[${acc.bufferView}] does not exist` );
		const elem = ( COMPONENT_SIZES[ acc.componentType ] || 0 ) * ( TYPE_SIZES[ acc.type ] || 0 );
		const stride = bv.byteStride || elem;
		const need = ( acc.byteOffset || 0 ) + ( acc.count > 0 ? stride * ( acc.count - 1 ) + elem : 0 );
		if ( ! elem || need > bv.byteLength ) fail( C.GLTF_DATA_INVALID, `/accessors/${i}`, `the accessor (${acc.count} elements) runs past bufferViews[${acc.bufferView}] (${bv.byteLength} bytes)` );

	} );

}
