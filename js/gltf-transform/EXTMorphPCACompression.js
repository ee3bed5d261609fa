// EXT_morph_pca_compression for glTF-Transform (@gltf-transform/core): reads files by decoding
// every compressed mesh through the wasm decoder (morphpack) into ordinary accessors, the
// decoded form of spec/README.md section 2 (base POSITION, 3K + 3 POSITION targets, the clip
// samplers' weights, the rest weights; with sections.connectivity the indices), so that every
// other transform works on them; writes files by encoding every morph-animated mesh through the
// wasm encoder (./encoder.js) as `morphpack pack` does (gltf-tools/gltf_write.cpp): welding,
// the clips' keyframes as the frame sequence, the stream sections in their own buffer views,
// the decoded form's accessors without bufferView (the compressed form, extensionsRequired).
// A compressed mesh that was read and not changed is written with its original section bytes.
//
//   import { NodeIO } from '@gltf-transform/core';
//   import { MorphpackDecoder } from 'morphpack';
//   import { EXTMorphPCACompression, MorphpackEncoder } from 'morphpack/gltf-transform';
//   await Promise.all([MorphpackDecoder.ready, MorphpackEncoder.ready]);
//   const io = new NodeIO().registerExtensions([EXTMorphPCACompression]).registerDependencies({
//     'morphpack.decoder': MorphpackDecoder, 'morphpack.encoder': MorphpackEncoder });

import { Extension, ExtensionProperty, PropertyType } from '@gltf-transform/core';
import { decodedForm as parseForm, clipWeights, restWeights, targetValue } from '../three/decoded_form.js';
import { vertexRanges, chooseDecodedForm, animatedBoxes, basePositions, bounds3, shortFloat } from './decoded.js';

export const EXT_MORPH_PCA_COMPRESSION = 'EXT_morph_pca_compression';
const NAME = EXT_MORPH_PCA_COMPRESSION;
const GLB_BUFFER = '@glb.bin';
const FEATURES = { connectivity: 'hasConnectivity', staticTables: 'hasStaticTables' };

/** A damaged or unsupported file: the message names the glTF field at fault. */
export class MorphpackFileError extends Error {

	constructor( message, field ) {

		super( `${NAME}: ${message}` );
		this.name = 'MorphpackFileError';
		this.field = field;

	}

}

// ---------------------------------------------------------------------------------------------
// Hashing of the decoded data, to tell an untouched mesh from a changed one at write time.

function hashArray( h, array ) {

	if ( ! array ) return Math.imul( h ^ 0x9e3779b9, 16777619 ) >>> 0;
	const bytes = new Uint8Array( array.buffer, array.byteOffset, array.byteLength );
	const words = bytes.byteLength >> 2;
	const u = ( array.byteOffset & 3 ) === 0 ? new Uint32Array( array.buffer, array.byteOffset, words ) : new Uint32Array( bytes.slice( 0, words * 4 ).buffer );
	let a = h ^ array.length, b = ( h * 31 + array.BYTES_PER_ELEMENT ) | 0;
	for ( let i = 0; i < words; i ++ ) {

		a = Math.imul( a ^ u[ i ], 0x85ebca6b );
		b = Math.imul( b + u[ i ], 0xc2b2ae35 ) ^ ( b >>> 13 );

	}

	for ( let i = words * 4; i < bytes.length; i ++ ) a = Math.imul( a ^ bytes[ i ], 16777619 );
	return ( ( a ^ ( b >>> 7 ) ) + Math.imul( b, 0x27d4eb2d ) ) >>> 0;

}

function hashMesh( mesh, clips ) {

	let h = 2166136261;
	const prims = mesh.listPrimitives();
	h = Math.imul( h ^ prims.length, 16777619 );
	for ( const p of prims ) {

		h = hashArray( h, p.getAttribute( 'POSITION' )?.getArray() );
		h = hashArray( h, p.getIndices()?.getArray() );
		h = Math.imul( h ^ p.getMode(), 16777619 );
		h = Math.imul( h ^ p.listTargets().length, 16777619 );
		for ( const t of p.listTargets() ) {

			h = hashArray( h, t.getAttribute( 'POSITION' )?.getArray() );
			h = Math.imul( h ^ t.listSemantics().length, 16777619 );

		}

		for ( const s of p.listSemantics() ) h = Math.imul( h ^ p.getAttribute( s ).getCount(), 16777619 );

	}

	h = hashArray( h, Float64Array.from( mesh.getWeights() ) );
	for ( const c of clips ) {

		h = hashArray( h, c.sampler.getInput()?.getArray() );
		h = hashArray( h, c.sampler.getOutput()?.getArray() );
		h = Math.imul( h ^ c.sampler.getInterpolation().length, 16777619 );

	}

	return h;

}

// ---------------------------------------------------------------------------------------------
// The record of a compressed mesh as read: kept on the Mesh, re-emitted if nothing changed.

/** What a read kept of a compressed mesh (its stream bytes and JSON); see the module comment. */
export class MorphPCAStream extends ExtensionProperty {

	static EXTENSION_NAME = NAME;

	init() {

		this.extensionName = NAME;
		this.propertyType = 'MorphPCAStream';
		this.parentTypes = [ PropertyType.MESH ];

	}

	getDefaults() {

		return Object.assign( super.getDefaults(), { stream: null } );

	}

	/** { json, sections: Uint8Array[] (stream order), sectionNames, vertexMaps, clips, hash }. */
	getStream() {

		return this.get( 'stream' );

	}

	setStream( stream ) {

		return this.set( 'stream', stream );

	}

}

// ---------------------------------------------------------------------------------------------
// Reading.

const COMPONENTS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };

function viewBytes( jsonDoc, index, field ) {

	const views = jsonDoc.json.bufferViews || [];
	if ( ! Number.isInteger( index ) || index < 0 || index >= views.length ) throw new MorphpackFileError( `${field}: bufferView ${index} does not exist (${views.length} buffer views)`, field );
	const v = views[ index ];
	const buffers = jsonDoc.json.buffers || [];
	const b = buffers[ v.buffer ];
	if ( ! b ) throw new MorphpackFileError( `${field}: bufferViews[${index}].buffer ${v.buffer} does not exist`, field );
	const data = b.uri ? jsonDoc.resources[ b.uri ] : jsonDoc.resources[ GLB_BUFFER ];
	if ( ! data ) throw new MorphpackFileError( `${field}: buffers[${v.buffer}] has no data`, field );
	const start = v.byteOffset || 0;
	if ( v.byteStride !== undefined || v.target !== undefined ) throw new MorphpackFileError( `${field}: SECTION_VIEW_INVALID: bufferViews[${index}] has byteStride or target`, field );
	if ( ! Number.isInteger( v.byteLength ) || start + v.byteLength > data.byteLength ) throw new MorphpackFileError( `${field}: bufferViews[${index}] (bytes ${start} + ${v.byteLength}) runs past buffers[${v.buffer}] (${data.byteLength} bytes)`, field );
	return new Uint8Array( data.buffer, data.byteOffset + start, v.byteLength );

}

function isIndex( x ) {

	return Number.isInteger( x ) && x >= 0;

}

function meshLabel( json, m ) {

	const name = json.meshes[ m ].name;
	return `meshes[${m}]${name ? ` '${name}'` : ''}`;

}

// Checks the extension object's JSON (R3 to R6, R9, R17, R18 in part) and returns it parsed.
function parseExtension( json, m ) {

	const at = `${meshLabel( json, m )}.extensions.${NAME}`;
	const e = json.meshes[ m ].extensions[ NAME ];
	const fail = ( field, what ) => {

		throw new MorphpackFileError( `${at}.${field}: ${what}`, `${at}.${field}` );

	};

	if ( ! e || typeof e !== 'object' ) throw new MorphpackFileError( `${at}: not an object`, at );
	for ( const k of [ 'vertexCount', 'frameCount' ] ) if ( ! Number.isInteger( e[ k ] ) || e[ k ] < 1 ) fail( k, `EXT_PROPERTY_INVALID: ${JSON.stringify( e[ k ] )}, needs an integer >= 1` );
	for ( const k of [ 'basisCount', 'levelCount' ] ) if ( ! isIndex( e[ k ] ) ) fail( k, `EXT_PROPERTY_INVALID: ${JSON.stringify( e[ k ] )}, needs an integer >= 0` );
	if ( typeof e.quantizationStep !== 'number' || ! ( e.quantizationStep > 0 ) ) fail( 'quantizationStep', `EXT_PROPERTY_INVALID: ${JSON.stringify( e.quantizationStep )}, needs a number > 0` );
	const s = e.sections;
	if ( ! s || typeof s !== 'object' ) fail( 'sections', 'EXT_PROPERTY_INVALID: missing' );
	for ( const k of [ 'header', 'basis', 'grouping', 'coarse' ] ) if ( ! isIndex( s[ k ] ) ) fail( `sections.${k}`, `SECTION_VIEW_INVALID: ${JSON.stringify( s[ k ] )}, needs a bufferView index` );
	if ( s.connectivity !== undefined && ! isIndex( s.connectivity ) ) fail( 'sections.connectivity', `SECTION_VIEW_INVALID: ${JSON.stringify( s.connectivity )}` );
	if ( ! Array.isArray( s.levels ) || ! s.levels.every( isIndex ) ) fail( 'sections.levels', 'SECTION_VIEW_INVALID: needs an array of bufferView indices' );
	if ( s.levels.length !== e.levelCount ) fail( 'sections.levels', `SECTION_COUNT_MISMATCH: ${s.levels.length} entries, levelCount is ${e.levelCount}` );
	const views = [ s.header, ...( s.connectivity !== undefined ? [ s.connectivity ] : [] ), s.basis, s.grouping, s.coarse, ...s.levels ];
	if ( new Set( views ).size !== views.length ) fail( 'sections', 'SECTION_VIEW_SHARED: a buffer view is named twice' );
	if ( ! Array.isArray( e.primitives ) ) fail( 'primitives', 'EXT_PROPERTY_INVALID: needs an array' );
	if ( e.primitives.length !== json.meshes[ m ].primitives.length ) fail( 'primitives', `PRIMITIVE_COUNT_MISMATCH: ${e.primitives.length} entries for ${json.meshes[ m ].primitives.length} primitives` );
	if ( ! Array.isArray( e.clips ) || e.clips.length < 1 ) fail( 'clips', 'EXT_PROPERTY_INVALID: needs at least one clip' );
	e.clips.forEach( ( c, i ) => {

		for ( const k of [ 'animation', 'sampler', 'firstFrame' ] ) if ( ! isIndex( c && c[ k ] ) ) fail( `clips[${i}].${k}`, `EXT_PROPERTY_INVALID: ${JSON.stringify( c && c[ k ] )}` );
		if ( ! Number.isInteger( c.frameCount ) || c.frameCount < 1 ) fail( `clips[${i}].frameCount`, `CLIP_RANGE_INVALID: ${JSON.stringify( c.frameCount )}` );
		if ( c.firstFrame + c.frameCount > e.frameCount ) fail( `clips[${i}]`, `CLIP_RANGE_INVALID: frames ${c.firstFrame} + ${c.frameCount} beyond frameCount ${e.frameCount}` );

	} );
	if ( ( e.streamFeatures === undefined ) !== ( e.decodedForm === undefined ) ) fail( 'decodedForm', 'EXT_PROPERTY_INVALID: streamFeatures and decodedForm are both present or both absent' );
	if ( e.streamFeatures !== undefined ) {

		if ( ! Array.isArray( e.streamFeatures ) ) fail( 'streamFeatures', 'EXT_PROPERTY_INVALID: needs an array' );
		for ( const f of e.streamFeatures ) if ( ! ( f in FEATURES ) ) fail( 'streamFeatures', `the stream needs '${f}', which this decoder does not implement` );
		const d = e.decodedForm;
		const vec = ( k, ok ) => Array.isArray( d && d[ k ] ) && d[ k ].length === 3 && d[ k ].every( ok );
		if ( ! vec( 'baseOffset', Number.isFinite ) ) fail( 'decodedForm.baseOffset', 'EXT_PROPERTY_INVALID: needs 3 numbers' );
		if ( ! vec( 'meanScale', ( x ) => typeof x === 'number' && Math.fround( x ) > 0 && Number.isFinite( Math.fround( x ) ) ) ) fail( 'decodedForm.meanScale', 'EXT_PROPERTY_INVALID: needs 3 numbers > 0' );
		if ( ! vec( 'basisExponent', ( x ) => Number.isInteger( x ) && x >= - 126 && x <= 103 ) ) fail( 'decodedForm.basisExponent', 'EXT_PROPERTY_INVALID: needs 3 integers from -126 to 103' );

	}

	return { e, at, views };

}

function accessorDef( json, index, field ) {

	const a = ( json.accessors || [] )[ index ];
	if ( ! isIndex( index ) || ! a ) throw new MorphpackFileError( `${field}: accessor ${index} does not exist`, field );
	return a;

}

// Reads an index-like accessor (vertexMap, indices) from its buffer view (no sparse).
function readUints( jsonDoc, index, field ) {

	const a = accessorDef( jsonDoc.json, index, field );
	if ( a.type !== 'SCALAR' || ! [ 5121, 5123, 5125 ].includes( a.componentType ) || a.normalized || a.sparse ) throw new MorphpackFileError( `${field}: accessors[${index}] must be SCALAR UNSIGNED_BYTE/SHORT/INT, not normalized, not sparse`, field );
	if ( a.bufferView === undefined ) throw new MorphpackFileError( `${field}: accessors[${index}] has no bufferView`, field );
	const bytes = viewBytesAny( jsonDoc, a.bufferView, field );
	const size = { 5121: 1, 5123: 2, 5125: 4 }[ a.componentType ];
	const stride = jsonDoc.json.bufferViews[ a.bufferView ].byteStride || size;
	const off = a.byteOffset || 0;
	if ( ! Number.isInteger( a.count ) || a.count < 0 || ( a.count > 0 && off + ( a.count - 1 ) * stride + size > bytes.byteLength ) ) throw new MorphpackFileError( `${field}: accessors[${index}] (count ${a.count}) runs past its buffer view`, field );
	const dv = new DataView( bytes.buffer, bytes.byteOffset, bytes.byteLength );
	const out = new Uint32Array( a.count );
	for ( let i = 0; i < a.count; i ++ ) {

		const o = off + i * stride;
		out[ i ] = size === 1 ? dv.getUint8( o ) : size === 2 ? dv.getUint16( o, true ) : dv.getUint32( o, true );

	}

	return out;

}

function viewBytesAny( jsonDoc, index, field ) {

	const v = ( jsonDoc.json.bufferViews || [] )[ index ];
	if ( ! v ) throw new MorphpackFileError( `${field}: bufferView ${index} does not exist`, field );
	const b = ( jsonDoc.json.buffers || [] )[ v.buffer ];
	const data = b && ( b.uri ? jsonDoc.resources[ b.uri ] : jsonDoc.resources[ GLB_BUFFER ] );
	const start = v.byteOffset || 0;
	if ( ! data || start + v.byteLength > data.byteLength ) throw new MorphpackFileError( `${field}: bufferViews[${index}] runs past its buffer`, field );
	return new Uint8Array( data.buffer, data.byteOffset + start, v.byteLength );

}

// Decodes mesh m and fills its decoded-form accessors. Returns what read() keeps.
function decodeMesh( context, decoder, m ) {

	const jsonDoc = context.jsonDoc;
	const json = jsonDoc.json;
	const meshDef = json.meshes[ m ];
	const { e, at, views } = parseExtension( json, m );
	const s = e.sections;
	const names = [ 'header', ...( s.connectivity !== undefined ? [ 'connectivity' ] : [] ), 'basis', 'grouping', 'coarse', ...s.levels.map( ( _, i ) => `levels[${i}]` ) ];
	const sections = views.map( ( v, i ) => viewBytes( jsonDoc, v, `${at}.sections.${names[ i ]}` ) );
	// Accessors that use a section view (R5).
	for ( const [ i, a ] of ( json.accessors || [] ).entries() ) if ( a.bufferView !== undefined && views.includes( a.bufferView ) ) throw new MorphpackFileError( `${at}.sections: SECTION_VIEW_SHARED: bufferViews[${a.bufferView}] is also used by accessors[${i}]`, `${at}.sections` );

	// The HEADER first (R7, R8, R25, R27), and the memory it declares, before anything is
	// allocated from the JSON's counts.
	let info;
	try {

		info = decoder.readHeader( sections[ 0 ] );

	} catch ( err ) {

		throw new MorphpackFileError( `${at}.sections.header: ${err.message}`, `${at}.sections.header` );

	}

	for ( const [ k, h ] of [ [ 'vertexCount', 'vertexCount' ], [ 'frameCount', 'frameCount' ], [ 'basisCount', 'basisCount' ], [ 'levelCount', 'levelCount' ] ] ) {

		if ( e[ k ] !== info[ h ] ) throw new MorphpackFileError( `${at}.${k}: HEADER_MISMATCH: ${e[ k ]}, the HEADER says ${info[ h ]}`, `${at}.${k}` );

	}

	if ( Math.abs( Math.fround( e.quantizationStep ) - info.coefficientStep ) > 1e-6 * info.coefficientStep ) throw new MorphpackFileError( `${at}.quantizationStep: STEP_MISMATCH: ${e.quantizationStep}, the HEADER says ${info.coefficientStep}`, `${at}.quantizationStep` );
	if ( info.hasConnectivity !== ( s.connectivity !== undefined ) ) throw new MorphpackFileError( `${at}.sections.connectivity: CONNECTIVITY_MISMATCH: ${s.connectivity !== undefined ? 'present' : 'absent'}, the HEADER's flag is ${info.hasConnectivity ? 'set' : 'clear'}`, `${at}.sections.connectivity` );
	if ( e.streamFeatures !== undefined ) {

		const want = Object.keys( FEATURES ).filter( ( f ) => info[ FEATURES[ f ] ] );
		if ( want.length !== e.streamFeatures.length || ! want.every( ( f ) => e.streamFeatures.includes( f ) ) ) throw new MorphpackFileError( `${at}.streamFeatures: STREAM_FEATURES_MISMATCH: ${JSON.stringify( e.streamFeatures )}, the HEADER's flags say ${JSON.stringify( want )}`, `${at}.streamFeatures` );

	}

	if ( decoder.estimateMemory && decoder.estimateMemory( info ) > decoder.memoryLimit ) throw new MorphpackFileError( `${at}.sections.header: STREAM_INVALID: MPK_ERROR_LIMIT: the stream would need ${decoder.estimateMemory( info )} bytes, above the decoder's memoryLimit ${decoder.memoryLimit}`, `${at}.sections.header` );

	// Vertex maps (section 4) and the triangle list.
	const prims = meshDef.primitives;
	let offset = 0;
	const vertexMaps = prims.map( ( p, i ) => {

		const pf = `${meshLabel( json, m )}.primitives[${i}]`;
		if ( ! p.attributes || p.attributes.POSITION === undefined ) throw new MorphpackFileError( `${pf}.attributes.POSITION: TARGET_LAYOUT_INVALID: missing`, `${pf}.attributes.POSITION` );
		const pos = accessorDef( json, p.attributes.POSITION, `${pf}.attributes.POSITION` );
		if ( p.mode !== undefined && p.mode !== 4 ) throw new MorphpackFileError( `${pf}.mode: PRIMITIVE_MODE_NOT_TRIANGLES: mode ${p.mode}`, `${pf}.mode` );
		if ( pos.type !== 'VEC3' || pos.componentType !== 5126 || pos.sparse ) throw new MorphpackFileError( `${pf}.attributes.POSITION: TARGET_LAYOUT_INVALID: needs VEC3 FLOAT, not sparse`, `${pf}.attributes.POSITION` );
		const n = pos.count;
		const ep = e.primitives[ i ] || {};
		let map;
		if ( ep.vertexMap !== undefined ) {

			map = readUints( jsonDoc, ep.vertexMap, `${at}.primitives[${i}].vertexMap` );
			if ( map.length !== n ) throw new MorphpackFileError( `${at}.primitives[${i}].vertexMap: VERTEX_MAP_INVALID: count ${map.length}, POSITION has ${n}`, `${at}.primitives[${i}].vertexMap` );
			for ( const v of map ) if ( v >= e.vertexCount ) throw new MorphpackFileError( `${at}.primitives[${i}].vertexMap: VERTEX_MAP_OUT_OF_RANGE: ${v} >= vertexCount ${e.vertexCount}`, `${at}.primitives[${i}].vertexMap` );

		} else {

			if ( offset + n > e.vertexCount ) throw new MorphpackFileError( `${pf}: VERTEX_MAP_OUT_OF_RANGE: vertices ${offset} + ${n} beyond vertexCount ${e.vertexCount}`, pf );
			map = new Uint32Array( n );
			for ( let j = 0; j < n; j ++ ) map[ j ] = offset + j;

		}

		offset += n;
		const T = 3 * e.basisCount + 3;
		if ( ! Array.isArray( p.targets ) || p.targets.length !== T ) throw new MorphpackFileError( `${pf}.targets: TARGET_LAYOUT_INVALID: ${p.targets ? p.targets.length : 0} targets, 3K + 3 = ${T} needed`, `${pf}.targets` );
		p.targets.forEach( ( t, k ) => {

			const keys = Object.keys( t );
			const a = keys.length === 1 && t.POSITION !== undefined ? accessorDef( json, t.POSITION, `${pf}.targets[${k}].POSITION` ) : null;
			if ( ! a || a.type !== 'VEC3' || a.componentType !== 5126 || a.count !== n || a.sparse ) throw new MorphpackFileError( `${pf}.targets[${k}]: TARGET_LAYOUT_INVALID: needs exactly one POSITION, VEC3 FLOAT, count ${n}, not sparse`, `${pf}.targets[${k}]` );

		} );
		return map;

	} );

	let triangles = null;
	if ( s.connectivity !== undefined ) {

		const pf = `${meshLabel( json, m )}.primitives[0]`;
		if ( prims.length !== 1 || ( e.primitives[ 0 ] && e.primitives[ 0 ].vertexMap !== undefined ) ) throw new MorphpackFileError( `${meshLabel( json, m )}: CONNECTIVITY_LAYOUT_INVALID: the triangles in the stream need one primitive without vertexMap`, meshLabel( json, m ) );
		const ia = prims[ 0 ].indices !== undefined ? accessorDef( json, prims[ 0 ].indices, `${pf}.indices` ) : null;
		if ( ! ia || ia.type !== 'SCALAR' || ! ( ia.componentType === 5125 || ( ia.componentType === 5123 && e.vertexCount <= 65535 ) ) || ia.bufferView !== undefined || ia.sparse || vertexMaps[ 0 ].length !== e.vertexCount ) throw new MorphpackFileError( `${pf}.indices: CONNECTIVITY_LAYOUT_INVALID: needs SCALAR UNSIGNED_INT (or SHORT), no bufferView, and POSITION count vertexCount`, `${pf}.indices` );

	} else {

		const list = [];
		prims.forEach( ( p, i ) => {

			const map = vertexMaps[ i ];
			const idx = p.indices !== undefined ? readUints( jsonDoc, p.indices, `${meshLabel( json, m )}.primitives[${i}].indices` ) : null;
			const count = idx ? idx.length : map.length;
			if ( count % 3 ) throw new MorphpackFileError( `${meshLabel( json, m )}.primitives[${i}]: PRIMITIVE_MODE_NOT_TRIANGLES: ${count} indices, not a multiple of 3`, `${meshLabel( json, m )}.primitives[${i}]` );
			for ( let t = 0; t < count; t += 3 ) {

				const ii = idx ? [ idx[ t ], idx[ t + 1 ], idx[ t + 2 ] ] : [ t, t + 1, t + 2 ];
				if ( ii.some( ( x ) => x >= map.length ) ) throw new MorphpackFileError( `${meshLabel( json, m )}.primitives[${i}].indices: index ${Math.max( ...ii )} beyond the ${map.length} vertices`, `${meshLabel( json, m )}.primitives[${i}].indices` );
				const a = map[ ii[ 0 ] ], b = map[ ii[ 1 ] ], c = map[ ii[ 2 ] ];
				if ( a === b || b === c || a === c ) continue;
				list.push( a, b, c );

			}

		} );
		triangles = Uint32Array.from( list );

	}

	if ( triangles && triangles.length !== 3 * info.triangleCount ) throw new MorphpackFileError( `${meshLabel( json, m )}: TRIANGLE_COUNT_MISMATCH: the primitives give ${triangles.length / 3} triangles, the HEADER says ${info.triangleCount}`, meshLabel( json, m ) );
	// The stream (R13, R21).
	let d;
	try {

		d = decoder.decode( sections[ 0 ], sections.slice( 1 ), triangles );

	} catch ( err ) {

		const decoderNames = [ 'HEADER', ...( s.connectivity !== undefined ? [ 'CONNECTIVITY' ] : [] ), 'BASIS', 'GROUPING', 'COARSE', ...s.levels.map( ( _, i ) => `LEVEL ${e.levelCount - i}` ) ];
		const which = err.section ? names[ decoderNames.indexOf( err.section ) ] : undefined;
		const field = `${at}.sections${which ? '.' + which : err.section ? ` (${err.section})` : ''}`;
		throw new MorphpackFileError( `${field}: STREAM_INVALID: ${err.message}`, field );

	}

	if ( d.levelsRefined !== info.levelCount || d.sectionsDone !== sections.length ) throw new MorphpackFileError( `${at}.sections: STREAM_INVALID: only ${d.sectionsDone} of ${sections.length} sections decoded`, `${at}.sections` );

	// Clips (R15, R16, R18).
	const K = info.basisCount, F = info.frameCount, T = 3 * K + 3;
	const seen = new Set();
	e.clips.forEach( ( c, i ) => {

		const an = ( json.animations || [] )[ c.animation ];
		const smp = an && ( an.samplers || [] )[ c.sampler ];
		if ( ! smp ) throw new MorphpackFileError( `${at}.clips[${i}]: CLIP_SAMPLER_INVALID: animations[${c.animation}].samplers[${c.sampler}] does not exist`, `${at}.clips[${i}]` );
		const key = `${c.animation}/${c.sampler}`;
		if ( seen.has( key ) ) throw new MorphpackFileError( `${at}.clips[${i}]: CLIP_DUPLICATE: animations[${c.animation}].samplers[${c.sampler}] listed twice`, `${at}.clips[${i}]` );
		seen.add( key );
		if ( smp.interpolation !== undefined && smp.interpolation !== 'LINEAR' && smp.interpolation !== 'STEP' ) throw new MorphpackFileError( `${at}.clips[${i}]: CLIP_SAMPLER_INVALID: interpolation ${smp.interpolation}`, `${at}.clips[${i}]` );
		const input = accessorDef( json, smp.input, `animations[${c.animation}].samplers[${c.sampler}].input` );
		if ( input.count !== c.frameCount ) throw new MorphpackFileError( `${at}.clips[${i}].frameCount: CLIP_SAMPLER_INVALID: ${c.frameCount}, the sampler's input has ${input.count} times`, `${at}.clips[${i}].frameCount` );
		const out = accessorDef( json, smp.output, `animations[${c.animation}].samplers[${c.sampler}].output` );
		if ( out.type !== 'SCALAR' || out.componentType !== 5126 || out.count !== c.frameCount * T || out.sparse ) throw new MorphpackFileError( `animations[${c.animation}].samplers[${c.sampler}].output: CLIP_OUTPUT_INVALID: needs SCALAR FLOAT with ${c.frameCount} x ${T} elements, not sparse`, `animations[${c.animation}].samplers[${c.sampler}].output` );

	} );

	// The decoded form (section 2), into the accessors.
	const form = parseForm( e.decodedForm );
	const { mean, basis, quantized: q } = d;
	const step = info.coefficientStep;
	prims.forEach( ( p, i ) => {

		const map = vertexMaps[ i ];
		const n = map.length;
		const base = new Float32Array( n * 3 );
		for ( let j = 0; j < n; j ++ ) {

			let pk = 0;
			for ( let a = 0; a < 3; a ++ ) {

				pk = 0;
				const c = map[ j ];
				for ( let k = 0; k < K; k ++ ) pk += q[ c * K + k ] * step * basis[ k * 3 * F + a * F ];
				base[ j * 3 + a ] = mean[ a * F ] + pk + form.offset[ a ];

			}

		}

		context.accessors[ p.attributes.POSITION ].setArray( base );
		for ( let t = 0; t < T; t ++ ) {

			const arr = new Float32Array( n * 3 );
			const axis = t % 3;
			for ( let j = 0; j < n; j ++ ) arr[ j * 3 + axis ] = targetValue( q, map[ j ] * K, K, t, form );
			context.accessors[ p.targets[ t ].POSITION ].setArray( arr );

		}

		if ( s.connectivity !== undefined ) {

			const ia = json.accessors[ p.indices ];
			context.accessors[ p.indices ].setArray( ia.componentType === 5123 ? Uint16Array.from( d.indices ) : Uint32Array.from( d.indices ) );

		}

	} );
	for ( const c of e.clips ) {

		const smp = json.animations[ c.animation ].samplers[ c.sampler ];
		context.accessors[ smp.output ].setArray( clipWeights( mean, basis, K, F, step, c.firstFrame, c.frameCount, form ) );

	}

	// Accessors without bufferView come without a Buffer; glTF-Transform writes an accessor
	// only through its buffer.
	const buffer = context.buffers[ 0 ];
	const give = ( i ) => { if ( ! context.accessors[ i ].getBuffer() ) context.accessors[ i ].setBuffer( buffer ); };
	for ( const p of prims ) {

		give( p.attributes.POSITION );
		for ( const t of p.targets ) give( t.POSITION );
		if ( s.connectivity !== undefined ) give( p.indices );

	}

	for ( const c of e.clips ) give( json.animations[ c.animation ].samplers[ c.sampler ].output );
	const rest = restWeights( K, form );
	return { json: JSON.parse( JSON.stringify( e ) ), sections: sections.map( ( x ) => x.slice() ), vertexMaps, rest, info };

}

// ---------------------------------------------------------------------------------------------
// Writing: which meshes are morph-animated, and their frame sequence (gltf-tools/gltf_read.cpp).

// The weight samplers of each mesh, in the order pack lists them (animations, then channels).
function listDrivers( document ) {

	const drivers = new Map(); // Mesh -> [{ animation, sampler }]
	const owner = new Map(); // AnimationSampler -> Mesh
	for ( const animation of document.getRoot().listAnimations() ) {

		for ( const channel of animation.listChannels() ) {

			if ( channel.getTargetPath() !== 'weights' ) continue;
			const node = channel.getTargetNode();
			const mesh = node && node.getMesh();
			const sampler = channel.getSampler();
			if ( ! mesh || ! sampler ) continue;
			if ( owner.has( sampler ) ) {

				if ( owner.get( sampler ) !== mesh ) throw new MorphpackFileError( `animations '${animation.getName()}': a weight sampler drives two meshes; not supported`, 'animations' );
				continue;

			}

			owner.set( sampler, mesh );
			if ( ! drivers.has( mesh ) ) drivers.set( mesh, [] );
			drivers.get( mesh ).push( { animation, sampler } );

		}

	}

	return drivers;

}

// Weights of T targets at time t of a sampler (LINEAR, STEP, CUBICSPLINE at keyframes).
function sampleAtKeys( sampler, T, where ) {

	const keys = sampler.getInput()?.getArray();
	const values = sampler.getOutput()?.getArray();
	const ip = sampler.getInterpolation();
	if ( ! keys || ! values || keys.length === 0 ) throw new MorphpackFileError( `${where}.input: no keyframes`, `${where}.input` );
	for ( let i = 1; i < keys.length; i ++ ) if ( ! ( keys[ i ] > keys[ i - 1 ] ) ) throw new MorphpackFileError( `${where}.input: times not strictly increasing at key ${i}`, `${where}.input` );
	const per = ip === 'CUBICSPLINE' ? 3 : 1;
	if ( values.length !== keys.length * T * per ) throw new MorphpackFileError( `${where}.output: count ${values.length}, expected ${keys.length * T * per} (${keys.length} keys x ${T} targets${per === 3 ? ' x 3' : ''})`, `${where}.output` );
	const w = new Float32Array( keys.length * T );
	const norm = sampler.getOutput().getNormalized();
	for ( let i = 0; i < keys.length; i ++ ) {

		for ( let t = 0; t < T; t ++ ) {

			// CUBICSPLINE: in-tangent, value, out-tangent per key; the value is the middle one.
			const x = values[ ( i * per + ( per === 3 ? 1 : 0 ) ) * T + t ];
			w[ i * T + t ] = norm ? normalizedValue( x, values ) : x;
			if ( ! Number.isFinite( w[ i * T + t ] ) ) throw new MorphpackFileError( `${where}.output: not finite at key ${i}`, `${where}.output` );

		}

	}

	return { times: keys, weights: w };

}

function normalizedValue( x, array ) {

	if ( array instanceof Int8Array ) return Math.max( x / 127, - 1 );
	if ( array instanceof Uint8Array ) return x / 255;
	if ( array instanceof Int16Array ) return Math.max( x / 32767, - 1 );
	if ( array instanceof Uint16Array ) return x / 65535;
	return x;

}

function floatArray( accessor, what ) {

	const a = accessor.getArray();
	if ( ! a ) throw new MorphpackFileError( `${what}: no data`, what );
	// glTF-Transform holds sparse accessors densely: getArray() is the substituted data.
	const out = a instanceof Float32Array ? a : Float32Array.from( a, ( x ) => accessor.getNormalized() ? normalizedValue( x, a ) : x );
	for ( let i = 0; i < out.length; i ++ ) if ( ! Number.isFinite( out[ i ] ) ) throw new MorphpackFileError( `${what}: value ${i} is not finite`, what );
	return out;

}

function primitivesOf( mesh, where ) {

	const prims = mesh.listPrimitives();
	const T = prims[ 0 ].listTargets().length;
	return prims.map( ( p, pi ) => {

		const pf = `${where}.primitives[${pi}]`;
		const pos = p.getAttribute( 'POSITION' );
		if ( ! pos ) throw new MorphpackFileError( `${pf}: morph targets but no POSITION attribute`, pf );
		const base = floatArray( pos, `${pf}.attributes.POSITION` );
		const n = pos.getCount();
		for ( const s of p.listSemantics() ) if ( p.getAttribute( s ).getCount() !== n ) throw new MorphpackFileError( `${pf}.attributes.${s}: count ${p.getAttribute( s ).getCount()}, POSITION has ${n}`, `${pf}.attributes.${s}` );
		if ( p.listTargets().length !== T ) throw new MorphpackFileError( `${pf}.targets: ${p.listTargets().length} targets, the mesh's first primitive has ${T}`, `${pf}.targets` );
		const delta = p.listTargets().map( ( t, ti ) => {

			const a = t.getAttribute( 'POSITION' );
			for ( const s of t.listSemantics() ) if ( t.getAttribute( s ).getCount() !== n ) throw new MorphpackFileError( `${pf}.targets[${ti}].${s}: count ${t.getAttribute( s ).getCount()}, POSITION has ${n}`, `${pf}.targets[${ti}].${s}` );
			return a ? floatArray( a, `${pf}.targets[${ti}].POSITION` ) : new Float32Array( n * 3 );

		} );
		let tri;
		const idx = p.getIndices();
		if ( idx ) {

			tri = Uint32Array.from( idx.getArray() );
			for ( const i of tri ) if ( i >= n ) throw new MorphpackFileError( `${pf}.indices: index ${i} beyond the ${n} vertices`, `${pf}.indices` );

		} else {

			tri = new Uint32Array( n );
			for ( let i = 0; i < n; i ++ ) tri[ i ] = i;

		}

		if ( tri.length % 3 ) throw new MorphpackFileError( `${pf}.indices: count ${tri.length} is not a multiple of 3`, `${pf}.indices` );
		return { prim: p, base, delta, count: n, triangles: tri };

	} );

}

// gltf-tools/weld.cpp: vertices whose base and every target displacement are equal bit for
// bit (-0 = +0) share a codec vertex; used when at least 5 % of the glTF vertices weld.
function weld( prims, T ) {

	const index = new Map();
	const key = new Float32Array( 3 * ( T + 1 ) );
	const keyChars = new Uint16Array( key.buffer ); // the key as a string, in Node and browsers
	const maps = [];
	const representative = [];
	let count = 0, global = 0;
	for ( const p of prims ) {

		const map = new Uint32Array( p.count );
		for ( let v = 0; v < p.count; v ++, global ++ ) {

			for ( let a = 0; a < 3; a ++ ) key[ a ] = p.base[ v * 3 + a ] + 0; // -0 -> +0
			for ( let t = 0; t < T; t ++ ) for ( let a = 0; a < 3; a ++ ) key[ 3 * ( t + 1 ) + a ] = p.delta[ t ][ v * 3 + a ] + 0;
			let k = '';
			for ( let i = 0; i < keyChars.length; i += 4096 ) k += String.fromCharCode.apply( null, keyChars.subarray( i, i + 4096 ) );
			let id = index.get( k );
			if ( id === undefined ) {

				id = count ++;
				index.set( k, id );
				representative.push( global );

			}

			map[ v ] = id;

		}

		maps.push( map );

	}

	return { maps, count, representative };

}

function concatenate( prims ) {

	const maps = [], representative = [];
	let count = 0;
	for ( const p of prims ) {

		const map = new Uint32Array( p.count );
		for ( let v = 0; v < p.count; v ++ ) {

			map[ v ] = count;
			representative.push( count ++ );

		}

		maps.push( map );

	}

	return { maps, count, representative };

}

function weldedTriangles( prims, maps ) {

	const out = [];
	prims.forEach( ( p, i ) => {

		const t = p.triangles, map = maps[ i ];
		for ( let j = 0; j + 2 < t.length; j += 3 ) {

			const a = map[ t[ j ] ], b = map[ t[ j + 1 ] ], c = map[ t[ j + 2 ] ];
			if ( a === b || b === c || a === c ) continue;
			out.push( a, b, c );

		}

	} );
	return Uint32Array.from( out );

}

// Only the primitives of `mesh` (and their targets) and the given samplers may use `accessor`.
function usedOnlyBy( accessor, allowed ) {

	return accessor.listParents().every( ( p ) => p.propertyType === PropertyType.ROOT || allowed.has( p ) );

}

// A copy of the bytes of `array` padded to a multiple of 4 (the next view stays aligned).
function padded( array ) {

	const bytes = new Uint8Array( ( array.byteLength + 3 ) & ~ 3 );
	bytes.set( new Uint8Array( array.buffer, array.byteOffset, array.byteLength ) );
	return bytes;

}

// A buffer view of the fallback data (spec 7) for accessor definition `def`.
function fallbackView( views, def, array, target ) {

	views.push( { bytes: padded( array ), defs: [ def ], target, fallback: true } );

}

// Section views: padded like accessor data (pack aligns them too); write() sets byteLength
// back to the section's size (spec 3.2), the padding stays as a gap.
function sectionView( kind, bytes ) {

	return { kind, level: kind === 'level', bytes: padded( bytes ), length: bytes.byteLength };

}

// ---------------------------------------------------------------------------------------------

export class EXTMorphPCACompression extends Extension {

	static EXTENSION_NAME = NAME;
	extensionName = NAME;
	prereadTypes = [ PropertyType.BUFFER, PropertyType.PRIMITIVE ];
	prewriteTypes = [ PropertyType.ACCESSOR ];
	readDependencies = [ 'morphpack.decoder' ];
	writeDependencies = [ 'morphpack.encoder', 'morphpack.decoder' ];

	_decoder = null;
	_encoder = null;
	_options = {};
	_decodedMeshes = new Map(); // mesh index -> decodeMesh result, between preread and read

	install( key, dependency ) {

		if ( key === 'morphpack.decoder' && dependency ) this._decoder = dependency;
		if ( key === 'morphpack.encoder' && dependency ) this._encoder = dependency;
		return this;

	}

	/**
	 * The options of `morphpack pack`: { targetKG | maxError | basis (+ step), levels,
	 * fastDecode, keepVertexOrder }. Take effect when the document is written.
	 */
	setEncoderOptions( options = {} ) {

		this._options = { ...options };
		return this;

	}

	getEncoderOptions() {

		return { ...this._options };

	}

	/** @hidden */
	preread( context, propertyType ) {

		const json = context.jsonDoc.json;
		if ( propertyType === PropertyType.BUFFER ) {

			// Before glTF-Transform maps every buffer view: the section views of this extension
			// are checked here, so that a damaged one is reported by its field.
			for ( const [ m, meshDef ] of ( json.meshes || [] ).entries() ) {

				if ( ! meshDef.extensions || ! meshDef.extensions[ NAME ] ) continue;
				const { at, views } = parseExtension( json, m );
				const s = meshDef.extensions[ NAME ].sections;
				const names = [ 'header', ...( s.connectivity !== undefined ? [ 'connectivity' ] : [] ), 'basis', 'grouping', 'coarse', ...s.levels.map( ( _, i ) => `levels[${i}]` ) ];
				views.forEach( ( v, i ) => viewBytes( context.jsonDoc, v, `${at}.sections.${names[ i ]}` ) );

			}

			return this;

		}

		this._decodedMeshes = new Map();
		const meshes = ( json.meshes || [] ).map( ( m, i ) => [ m, i ] ).filter( ( [ m ] ) => m.extensions && m.extensions[ NAME ] );
		if ( meshes.length === 0 ) return this;
		const decoder = this._decoder;
		if ( ! decoder ) throw new MorphpackFileError( 'reading needs the decoder: registerDependencies({ "morphpack.decoder": MorphpackDecoder }) after awaiting MorphpackDecoder.ready', 'dependencies' );
		for ( const [ , m ] of meshes ) this._decodedMeshes.set( m, decodeMesh( context, decoder, m ) );
		return this;

	}

	/** @hidden */
	read( context ) {

		for ( const [ m, d ] of this._decodedMeshes ) {

			const mesh = context.meshes[ m ];
			const clips = d.json.clips.map( ( c ) => ( { animation: context.animations[ c.animation ], sampler: context.animations[ c.animation ].listSamplers()[ c.sampler ] } ) );
			// The vertex map accessors are the extension's: not kept as data of the document.
			for ( const p of d.json.primitives ) {

				if ( p.vertexMap === undefined ) continue;
				const a = context.accessors[ p.vertexMap ];
				if ( a && a.listParents().every( ( x ) => x.propertyType === PropertyType.ROOT ) ) a.dispose();

			}

			if ( ! mesh.getWeights().length ) mesh.setWeights( Array.from( d.rest ) );
			const prop = new MorphPCAStream( this.document.getGraph() );
			prop.setStream( { json: d.json, sections: d.sections, vertexMaps: d.vertexMaps, clips, hash: hashMesh( mesh, clips ) } );
			mesh.setExtension( NAME, prop );

		}

		this._decodedMeshes = new Map();
		return this;

	}

	/** @hidden */
	prewrite( context ) {

		const document = this.document;
		const logger = document.getLogger();
		const drivers = listDrivers( document );
		const plans = [];
		for ( const mesh of document.getRoot().listMeshes() ) {

			const clips = drivers.get( mesh );
			if ( ! clips ) continue;
			const prims = mesh.listPrimitives();
			const where = `meshes '${mesh.getName()}'`;
			if ( prims.length === 0 || prims[ 0 ].listTargets().length === 0 ) continue;
			if ( ! prims.some( ( p ) => p.listTargets().some( ( t ) => t.getAttribute( 'POSITION' ) ) ) ) continue;
			if ( prims.some( ( p ) => p.getMode() !== 4 ) ) {

				logger.warn( `[${NAME}] ${where}: a primitive is not TRIANGLES; mesh left as is` );
				continue;

			}

			// Every accessor this mesh replaces must be its own.
			const allowed = new Set( [ ...prims, ...prims.flatMap( ( p ) => p.listTargets() ), ...clips.map( ( c ) => c.sampler ) ] );
			const replaced = [ ...prims.map( ( p ) => p.getAttribute( 'POSITION' ) ), ...prims.flatMap( ( p ) => p.listTargets().flatMap( ( t ) => t.listSemantics().map( ( s ) => t.getAttribute( s ) ) ) ), ...clips.map( ( c ) => c.sampler.getOutput() ) ].filter( Boolean );
			if ( ! replaced.every( ( a ) => usedOnlyBy( a, allowed ) ) ) {

				logger.warn( `[${NAME}] ${where}: its POSITION, target or weight accessors are shared with other objects; mesh left as is` );
				continue;

			}

			const kept = mesh.getExtension( NAME );
			const stream = kept && kept.getStream();
			// A stream with CONNECTIVITY has no fallback form (spec 4, R24: its indices come from the
			// stream): with fallback it is encoded again with plain indices.
			const untouched = stream && stream.hash === hashMesh( mesh, stream.clips ) && stream.clips.length === clips.length && stream.clips.every( ( c, i ) => c.sampler === clips[ i ].sampler ) &&
				! ( this._options.fallback && stream.json.sections.connectivity !== undefined );
			plans.push( untouched ? this._keptPlan( context, mesh, stream, clips ) : this._encodePlan( context, mesh, clips, where, allowed ) );

		}

		// Buffer views: per buffer, first the views accessors use (4-byte aligned), then every
		// mesh's HEADER .. COARSE, then the LEVEL sections, then the fallback data (spec 8.3).
		const buffer = document.getRoot().listBuffers()[ 0 ];
		if ( plans.length && ! buffer ) throw new Error( `[${NAME}] writing needs a Buffer in the document` );
		const views = [];
		for ( const p of plans ) views.push( ...p.dataViews );
		for ( const p of plans ) views.push( ...p.sectionViews.filter( ( v ) => ! v.level ) );
		for ( const p of plans ) views.push( ...p.sectionViews.filter( ( v ) => v.level ) );
		for ( const p of plans ) views.push( ...p.fallbackViews );
		if ( views.length ) {

			if ( ! context.otherBufferViews.has( buffer ) ) context.otherBufferViews.set( buffer, [] );
			context.otherBufferViews.get( buffer ).push( ...views.map( ( v ) => v.bytes ) );

		}

		context.extensionData[ NAME ] = plans;
		return this;

	}

	// Accessor definitions without bufferView (the extension supplies the data) or with one of
	// the views this plan adds (bytes filled in write()).
	_addDef( context, def, accessor = null ) {

		const defs = context.jsonDoc.json.accessors;
		const index = defs.length;
		defs.push( def );
		if ( accessor ) context.accessorIndexMap.set( accessor, index );
		return index;

	}

	_keptPlan( context, mesh, stream, clips ) {

		const dataViews = [], fallbackViews = [];
		const fallback = Boolean( this._options.fallback );
		const prims = mesh.listPrimitives();
		const e = stream.json;
		const posDef = ( a ) => {

			// An accessor shared by two targets (after dedup(), say) gets one definition.
			if ( context.accessorIndexMap.has( a ) ) return context.accessorIndexMap.get( a );
			const d = context.createAccessorDef( a );
			if ( d.min ) {

				d.min = d.min.map( shortFloat );
				d.max = d.max.map( shortFloat );

			}

			if ( fallback ) fallbackView( fallbackViews, d, a.getArray(), 34962 );
			return this._addDef( context, d, a );

		};

		for ( const p of prims ) {

			posDef( p.getAttribute( 'POSITION' ) );
			for ( const t of p.listTargets() ) posDef( t.getAttribute( 'POSITION' ) );
			if ( e.sections.connectivity !== undefined ) {

				const d = { type: 'SCALAR', componentType: p.getIndices().getComponentType(), count: p.getIndices().getCount() };
				if ( fallback ) fallbackView( fallbackViews, d, p.getIndices().getArray(), 34963 );
				this._addDef( context, d, p.getIndices() );

			}

		}

		for ( const c of clips ) {

			const out = c.sampler.getOutput();
			if ( context.accessorIndexMap.has( out ) ) continue;
			const d = { type: 'SCALAR', componentType: 5126, count: out.getCount() };
			if ( fallback ) fallbackView( fallbackViews, d, out.getArray() );
			this._addDef( context, d, out );

		}

		const vertexMapDefs = e.primitives.map( ( ep, i ) => {

			if ( ep.vertexMap === undefined ) return undefined;
			return this._vertexMapDef( context, stream.vertexMaps[ i ], e.vertexCount, dataViews );

		} );
		const s = e.sections;
		const kinds = [ 'header', ...( s.connectivity !== undefined ? [ 'connectivity' ] : [] ), 'basis', 'grouping', 'coarse', ...s.levels.map( () => 'level' ) ];
		const sectionViews = stream.sections.map( ( bytes, i ) => sectionView( kinds[ i ], bytes ) );
		return { mesh, json: e, clips, dataViews, sectionViews, fallbackViews, vertexMapDefs, kept: true, weights: null, fallback };

	}

	_vertexMapDef( context, map, V, dataViews ) {

		const wide = V - 1 >= 65535;
		const data = wide ? Uint32Array.from( map ) : Uint16Array.from( map );
		const bytes = new Uint8Array( ( data.byteLength + 3 ) & ~ 3 );
		bytes.set( new Uint8Array( data.buffer ) );
		const view = { bytes };
		dataViews.push( view );
		const def = { type: 'SCALAR', componentType: wide ? 5125 : 5123, count: map.length, bufferView: - 1 };
		const index = this._addDef( context, def );
		return { index, def, view };

	}

	_encodePlan( context, mesh, clips, where, allowed ) {

		const encoder = this._encoder, decoder = this._decoder;
		if ( ! encoder || ! decoder ) throw new Error( `[${NAME}] writing needs the encoder and the decoder: registerDependencies({ "morphpack.encoder": MorphpackEncoder, "morphpack.decoder": MorphpackDecoder }) after awaiting both .ready` );
		const o = this._options;
		const prims = primitivesOf( mesh, where );
		const T = prims[ 0 ].delta.length;
		if ( mesh.getWeights().length && mesh.getWeights().length !== T ) throw new MorphpackFileError( `${where}.weights: ${mesh.getWeights().length} values for ${T} targets`, `${where}.weights` );
		// Clips: sampled at their keyframes, one after the other (spec 5).
		let first = 0;
		const clipData = clips.map( ( c ) => {

			const idx = c.animation.listSamplers().indexOf( c.sampler );
			const s = sampleAtKeys( c.sampler, T, `animations '${c.animation.getName()}'.samplers[${idx}]` );
			const d = { ...c, ...s, firstFrame: first, interpolation: c.sampler.getInterpolation() === 'STEP' ? 'STEP' : 'LINEAR' };
			first += s.times.length;
			return d;

		} );
		const F = first;
		const gltfVertices = prims.reduce( ( n, p ) => n + p.count, 0 );
		let w = weld( prims, T );
		if ( ! ( ( gltfVertices - w.count ) * 20 >= gltfVertices && w.count < gltfVertices ) ) w = concatenate( prims );
		const V = w.count;
		const triangles = weldedTriangles( prims, w.maps );
		// Frames: base + sum of w_i target_i, accumulated in f64 (gltf_read.cpp EvaluateFrame).
		const positions = new Float32Array( V * F * 3 );
		const offsets = [];
		let o0 = 0;
		for ( const p of prims ) {

			offsets.push( o0 );
			o0 += p.count;

		}

		const primOf = new Uint32Array( gltfVertices );
		prims.forEach( ( p, i ) => primOf.fill( i, offsets[ i ], offsets[ i ] + p.count ) );
		for ( const c of clipData ) {

			for ( let j = 0; j < c.times.length; j ++ ) {

				const g = c.firstFrame + j;
				const wt = c.weights.subarray( j * T, ( j + 1 ) * T );
				const active = [];
				for ( let t = 0; t < T; t ++ ) if ( wt[ t ] !== 0 ) active.push( t );
				for ( let v = 0; v < V; v ++ ) {

					const gv = w.representative[ v ], pi = primOf[ gv ], p = prims[ pi ], lv = gv - offsets[ pi ];
					for ( let a = 0; a < 3; a ++ ) {

						let x = p.base[ lv * 3 + a ];
						for ( const t of active ) x += wt[ t ] * p.delta[ t ][ lv * 3 + a ];
						positions[ ( g * V + v ) * 3 + a ] = x;

					}

				}

			}

		}

		// The triangles go into the stream when the form allows it (gltf_write.cpp): one
		// primitive, no welding, every other attribute its own and plain, indices its own.
		const p0 = prims[ 0 ].prim;
		const fallback = Boolean( o.fallback );
		let inStream = ! fallback && ! o.keepVertexOrder && prims.length === 1 && V === gltfVertices;
		for ( const s of p0.listSemantics() ) {

			if ( s === 'POSITION' ) continue;
			const a = p0.getAttribute( s );
			inStream &&= ! a.getSparse() && a.getArray() && usedOnlyBy( a, allowed );

		}

		if ( p0.getIndices() ) inStream &&= usedOnlyBy( p0.getIndices(), allowed );
		const vertexWeights = V !== gltfVertices ? ( () => {

			const vw = new Float64Array( V );
			for ( const map of w.maps ) for ( const x of map ) vw[ x ] += 1;
			return vw;

		} )() : undefined;
		const encOptions = {
			targetKG: o.targetKG, maxError: o.maxError, basis: o.basis, step: o.step, levels: o.levels, fastDecode: o.fastDecode,
			connectivity: inStream,
			containerBytesPerBasis: 330 * mesh.listPrimitives().length,
			vertexWeights,
		};
		for ( const k of Object.keys( encOptions ) ) if ( encOptions[ k ] === undefined ) delete encOptions[ k ];
		let r;
		try {

			r = encoder.encode( { positions, vertexCount: V, frameCount: F, triangles }, encOptions );

		} catch ( err ) {

			throw new Error( `[${NAME}] ${where}: encoding ${V} welded vertices, ${F} frames: ${err.message}` );

		}

		// Decode what was written, as a loader will, for the decoded form's scaling and bounds.
		const header = r.sections[ 0 ].bytes;
		const decoded = decoder.decode( header, r.sections.slice( 1 ).map( ( s ) => s.bytes ), inStream ? null : triangles );
		const ranges = vertexRanges( decoded );
		const maps = inStream ? [ Uint32Array.from( { length: V }, ( _, i ) => i ) ] : w.maps;
		const form = chooseDecodedForm( decoded, ranges, maps );
		const boxes = animatedBoxes( ranges, maps );
		const K = r.basisCount;
		const TT = 3 * K + 3;
		const q = decoded.quantized;
		const dataViews = [], fallbackViews = [];
		const primDefs = [];
		prims.forEach( ( p, pi ) => {

			const map = maps[ pi ];
			const base = basePositions( ranges, map, form.offset );
			const bb = bounds3( base );
			const posDef = { type: 'VEC3', componentType: 5126, count: map.length, min: bb.min.map( shortFloat ), max: bb.max.map( shortFloat ) };
			if ( fallback ) fallbackView( fallbackViews, posDef, base, 34962 );
			const pos = this._addDef( context, posDef, p.prim.getAttribute( 'POSITION' ) );
			const targets = [];
			for ( let t = 0; t < TT; t ++ ) {

				const axis = t % 3;
				let lo = Infinity, hi = - Infinity;
				for ( let j = 0; j < map.length; j ++ ) {

					const x = t < 3 * K ? q[ map[ j ] * K + Math.floor( t / 3 ) ] * Math.pow( 2, form.exponent[ axis ] ) : form.scale[ axis ];
					if ( x < lo ) lo = x;
					if ( x > hi ) hi = x;

				}

				const min = [ 0, 0, 0 ], max = [ 0, 0, 0 ];
				min[ axis ] = shortFloat( lo ) + 0;
				max[ axis ] = shortFloat( hi ) + 0;
				const def = { type: 'VEC3', componentType: 5126, count: map.length, min, max };
				if ( fallback ) {

					const data = new Float32Array( map.length * 3 );
					for ( let j = 0; j < map.length; j ++ ) data[ j * 3 + axis ] = t < 3 * K ? q[ map[ j ] * K + Math.floor( t / 3 ) ] * Math.pow( 2, form.exponent[ axis ] ) : form.scale[ axis ];
					fallbackView( fallbackViews, def, data, 34962 );

				}

				targets.push( this._addDef( context, def ) );

			}

			// The source's target accessors are replaced: they point at the new ones (the
			// primitive's targets list is rewritten in write()).
			for ( const tg of p.prim.listTargets() ) for ( const s of tg.listSemantics() ) context.accessorIndexMap.set( tg.getAttribute( s ), targets[ 0 ] );
			let indices;
			if ( inStream ) {

				indices = this._addDef( context, { type: 'SCALAR', componentType: V - 1 < 65535 ? 5123 : 5125, count: r.triangles.length } );
				if ( p.prim.getIndices() ) context.accessorIndexMap.set( p.prim.getIndices(), indices );
				// The other attributes follow the stream's vertex order.
				for ( const s of p.prim.listSemantics() ) {

					if ( s === 'POSITION' ) continue;
					const a = p.prim.getAttribute( s );
					const src = a.getArray(), n = a.getElementSize();
					const moved = new src.constructor( src.length );
					for ( let v = 0; v < V; v ++ ) for ( let c = 0; c < n; c ++ ) moved[ r.vertexOrder[ v ] * n + c ] = src[ v * n + c ];
					const bytes = new Uint8Array( ( moved.byteLength + 3 ) & ~ 3 );
					bytes.set( new Uint8Array( moved.buffer ) );
					const view = { bytes };
					dataViews.push( view );
					const def = context.createAccessorDef( a );
					def.bufferView = - 1;
					view.target = 34962;
					const index = this._addDef( context, def, a );
					view.defs = [ def ];
					view.index = index;

				}

			}

			primDefs.push( { pos, targets, indices } );

		} );
		const clipOut = clipData.map( ( c ) => {

			const def = { type: 'SCALAR', componentType: 5126, count: c.times.length * TT };
			if ( fallback ) fallbackView( fallbackViews, def, clipWeights( decoded.mean, decoded.basis, K, F, decoded.info.coefficientStep, c.firstFrame, c.times.length, { offset: form.offset, scale: form.scale, exponent: form.exponent } ) );
			return this._addDef( context, def, c.sampler.getOutput() );

		} );
		const vertexMapDefs = maps.map( ( map, i ) => {

			let identity = true;
			for ( let j = 0; j < map.length && identity; j ++ ) identity = map[ j ] === offsets[ i ] + j;
			return identity || inStream ? undefined : this._vertexMapDef( context, map, V, dataViews );

		} );
		const s = { header: 0 };
		const sectionViews = r.sections.map( ( sec ) => sectionView( sec.kind.toLowerCase(), sec.bytes ) );
		const features = [];
		if ( decoded.info.hasConnectivity ) features.push( 'connectivity' );
		if ( decoded.info.hasStaticTables ) features.push( 'staticTables' );
		const json = {
			vertexCount: V, frameCount: F, basisCount: K, levelCount: r.levelCount,
			sections: s,
			primitives: boxes.map( ( b ) => ( b ? { animatedMin: b[ 0 ].map( shortFloat ), animatedMax: b[ 1 ].map( shortFloat ) } : {} ) ),
			clips: clipData.map( ( c ) => ( { animation: - 1, sampler: - 1, firstFrame: c.firstFrame, frameCount: c.times.length } ) ),
			quantizationStep: r.step, kgError: r.kgError, maxError: r.maxError,
			streamFeatures: features,
			decodedForm: { baseOffset: form.offset.map( shortFloat ), meanScale: form.scale.map( shortFloat ), basisExponent: form.exponent.slice() },
		};
		const rest = Array.from( restWeights( K, parseForm( json.decodedForm ) ), ( x ) => shortFloat( x ) + 0 );
		return { mesh, json, clips: clipData, dataViews, sectionViews, fallbackViews, vertexMapDefs, kept: false, primDefs, clipOut, weights: rest, stats: r, inStream, fallback };

	}

	// The fallback marker (spec 8.3) on the buffer, when the fallback views are its last bytes
	// (another extension's views after them, and there is no marker: it is optional).
	_markFallback( context, plans ) {

		const json = context.jsonDoc.json;
		const mine = new Set( plans.flatMap( ( p ) => p.fallbackViews.map( ( v ) => context.otherBufferViewsIndexMap.get( v.bytes ) ) ) );
		if ( mine.size === 0 ) return;
		const buffer = json.bufferViews[ [ ...mine ][ 0 ] ].buffer;
		const offset = Math.min( ...[ ...mine ].map( ( i ) => json.bufferViews[ i ].byteOffset ) );
		const clean = json.bufferViews.every( ( v, i ) => v.buffer !== buffer || mine.has( i ) || ( v.byteOffset || 0 ) + v.byteLength <= offset );
		if ( ! clean ) return;
		const b = json.buffers[ buffer ];
		b.extensions = { ...( b.extensions || {} ), [ NAME ]: { fallbackByteOffset: offset } };

	}

	/** @hidden */
	write( context ) {

		const plans = context.extensionData[ NAME ] || [];
		const json = context.jsonDoc.json;
		const viewIndex = ( bytes ) => context.otherBufferViewsIndexMap.get( bytes );
		for ( const plan of plans ) {

			const meshDef = json.meshes[ context.meshIndexMap.get( plan.mesh ) ];
			for ( const v of plan.dataViews ) if ( v.target ) json.bufferViews[ viewIndex( v.bytes ) ].target = v.target;
			for ( const v of plan.dataViews ) if ( v.defs ) for ( const d of v.defs ) d.bufferView = viewIndex( v.bytes );
			for ( const v of plan.fallbackViews ) {

				const i = viewIndex( v.bytes );
				for ( const d of v.defs ) d.bufferView = i;
				if ( v.target ) json.bufferViews[ i ].target = v.target;

			}

			for ( const v of plan.sectionViews ) json.bufferViews[ viewIndex( v.bytes ) ].byteLength = v.length;
			for ( const vm of plan.vertexMapDefs ) if ( vm ) vm.def.bufferView = viewIndex( vm.view.bytes );
			const e = JSON.parse( JSON.stringify( plan.json ) );
			const sv = plan.sectionViews.map( ( v ) => viewIndex( v.bytes ) );
			let i = 0;
			e.sections = { header: sv[ i ++ ] };
			if ( plan.sectionViews.some( ( v ) => v.kind === 'connectivity' ) ) e.sections.connectivity = sv[ i ++ ];
			e.sections.basis = sv[ i ++ ];
			e.sections.grouping = sv[ i ++ ];
			e.sections.coarse = sv[ i ++ ];
			e.sections.levels = sv.slice( i );
			e.primitives = e.primitives.map( ( p, pi ) => {

				const out = {};
				if ( plan.vertexMapDefs[ pi ] ) out.vertexMap = plan.vertexMapDefs[ pi ].index;
				if ( p.animatedMin ) {

					out.animatedMin = p.animatedMin;
					out.animatedMax = p.animatedMax;

				}

				return out;

			} );
			e.clips = e.clips.map( ( c, ci ) => {

				const clip = plan.clips[ ci ];
				return { animation: context.animationIndexMap.get( clip.animation ), sampler: clip.animation.listSamplers().indexOf( clip.sampler ), firstFrame: c.firstFrame, frameCount: c.frameCount };

			} );
			meshDef.extensions = meshDef.extensions || {};
			meshDef.extensions[ NAME ] = e;
			if ( ! plan.kept ) {

				meshDef.primitives.forEach( ( pd, pi ) => {

					const d = plan.primDefs[ pi ];
					pd.targets = d.targets.map( ( t ) => ( { POSITION: t } ) );
					if ( d.indices !== undefined ) pd.indices = d.indices;

				} );
				meshDef.weights = plan.weights;
				if ( meshDef.extras ) {

					delete meshDef.extras.targetNames;
					if ( Object.keys( meshDef.extras ).length === 0 ) delete meshDef.extras;

				}

				for ( const c of plan.clips ) {

					const ad = json.animations[ context.animationIndexMap.get( c.animation ) ];
					ad.samplers[ c.animation.listSamplers().indexOf( c.sampler ) ].interpolation = c.interpolation;

				}

				for ( const node of this.document.getRoot().listNodes() ) {

					if ( node.getMesh() !== plan.mesh ) continue;
					const nd = json.nodes[ context.nodeIndexMap.get( node ) ];
					if ( nd && nd.weights ) nd.weights = plan.weights;

				}

			}

		}

		if ( plans.length === 0 ) {

			// Spec 7: no extension in extensionsUsed without an extension object on a mesh.
			for ( const k of [ 'extensionsUsed', 'extensionsRequired' ] ) {

				if ( json[ k ] ) json[ k ] = json[ k ].filter( ( n ) => n !== NAME );
				if ( json[ k ] && json[ k ].length === 0 ) delete json[ k ];

			}

		} else if ( plans.every( ( p ) => p.fallback ) ) {

			// The fallback form (spec 7): every decoded-form accessor has its data; not required.
			if ( json.extensionsRequired ) json.extensionsRequired = json.extensionsRequired.filter( ( n ) => n !== NAME );
			if ( json.extensionsRequired && json.extensionsRequired.length === 0 ) delete json.extensionsRequired;
			this._markFallback( context, plans );

		} else {

			// The compressed form: the decoded form's accessors have no data (spec 7).
			json.extensionsRequired = json.extensionsRequired || [];
			if ( ! json.extensionsRequired.includes( NAME ) ) json.extensionsRequired.push( NAME );

		}

		return this;

	}

}
