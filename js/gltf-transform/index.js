// morphpack/gltf-transform: EXT_morph_pca_compression for glTF-Transform, the WebAssembly
// encoder, and transforms in the style of glTF-Transform's draco() and meshopt().
//
//   import { NodeIO } from '@gltf-transform/core';
//   import { MorphpackDecoder } from 'morphpack';
//   import { EXTMorphPCACompression, MorphpackEncoder, morphpack } from 'morphpack/gltf-transform';
//
//   await Promise.all([MorphpackDecoder.ready, MorphpackEncoder.ready]);
//   const io = new NodeIO().registerExtensions([EXTMorphPCACompression]).registerDependencies({
//     'morphpack.decoder': MorphpackDecoder, 'morphpack.encoder': MorphpackEncoder });
//   const document = await io.read('in.glb');           // decoded into ordinary accessors
//   await document.transform(morphpack({ targetKG: 0.1428 }));
//   await io.write('out.glb', document);                // encoded as `morphpack pack` does

import { EXTMorphPCACompression, EXT_MORPH_PCA_COMPRESSION } from './EXTMorphPCACompression.js';
import { MorphpackEncoder } from './encoder.js';

export { EXTMorphPCACompression, EXT_MORPH_PCA_COMPRESSION, MorphPCAStream, MorphpackFileError } from './EXTMorphPCACompression.js';
export { MorphpackEncoder, MorphpackEncodeError } from './encoder.js';

const PACK_OPTIONS = [ 'targetKG', 'maxError', 'basis', 'step', 'levels', 'fastDecode', 'keepVertexOrder', 'fallback' ];

/**
 * Compresses every morph-animated mesh of the document with EXT_morph_pca_compression when it
 * is written (the options of `morphpack pack`: targetKG | maxError | basis (+ step), levels,
 * fastDecode, keepVertexOrder, fallback). The IO must have 'morphpack.encoder' and 'morphpack.decoder'
 * registered. A mesh read compressed and left unchanged keeps its stream.
 */
export function morphpack( options = {} ) {

	for ( const k of Object.keys( options ) ) {

		if ( ! PACK_OPTIONS.includes( k ) ) throw new Error( `morphpack(): unknown option '${k}' (known: ${PACK_OPTIONS.join( ', ' )})` );

	}

	const transform = async ( document ) => {

		await MorphpackEncoder.ready;
		document.createExtension( EXTMorphPCACompression ).setRequired( ! options.fallback ).setEncoderOptions( options );

	};

	Object.defineProperty( transform, 'name', { value: 'morphpack' } );
	return transform;

}

/**
 * Removes the extension: written afterwards, the file holds the decoded form in ordinary
 * buffer views (as `morphpack unpack` writes it) and no stream.
 */
export function unmorphpack() {

	const transform = async ( document ) => {

		const ext = document.getRoot().listExtensionsUsed().find( ( e ) => e.extensionName === EXT_MORPH_PCA_COMPRESSION );
		if ( ext ) ext.dispose();

	};

	Object.defineProperty( transform, 'name', { value: 'unmorphpack' } );
	return transform;

}
