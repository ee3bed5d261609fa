// A configuration for the glTF-Transform CLI (`gltf-transform --config config.mjs ...`): every
// command reads and writes EXT_morph_pca_compression, and two commands are added:
//
//   gltf-transform morphpack IN OUT [--target-kg X | --max-error X | --basis K [--step S]]
//                  [--levels N] [--fast-decode] [--keep-vertex-order] [--fallback] --config config.mjs
//   gltf-transform unmorphpack IN OUT --config config.mjs      (the decoded form, no stream)
//
// A config's `dependencies` replace the CLI's defaults, so Draco's and meshoptimizer's modules
// are added back here (both are dependencies of @gltf-transform/cli).

import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import { MorphpackDecoder } from '../morphpack_decoder.js';
import { EXTMorphPCACompression, MorphpackEncoder, morphpack, unmorphpack } from './index.js';

async function optional( name ) {

	try {

		return await import( name );

	} catch {

		return null;

	}

}

const [ draco3d, meshopt ] = await Promise.all( [ optional( 'draco3dgltf' ), optional( 'meshoptimizer' ) ] );
await Promise.all( [ MorphpackDecoder.ready, MorphpackEncoder.ready ] );
const dependencies = { 'morphpack.decoder': MorphpackDecoder, 'morphpack.encoder': MorphpackEncoder };
if ( draco3d ) {

	const d = draco3d.default || draco3d;
	const [ decoder, encoder ] = await Promise.all( [ d.createDecoderModule(), d.createEncoderModule() ] );
	dependencies[ 'draco3d.decoder' ] = decoder;
	dependencies[ 'draco3d.encoder' ] = encoder;

}

if ( meshopt ) {

	await Promise.all( [ meshopt.MeshoptDecoder.ready, meshopt.MeshoptEncoder.ready ] );
	dependencies[ 'meshopt.decoder' ] = meshopt.MeshoptDecoder;
	dependencies[ 'meshopt.encoder' ] = meshopt.MeshoptEncoder;

}

function number( name, integer = false ) {

	return ( value ) => {

		const x = Number( value );
		if ( ! Number.isFinite( x ) || ( integer && ! Number.isInteger( x ) ) ) throw new Error( `--${name} needs ${integer ? 'an integer' : 'a number'}, got '${value}'` );
		return x;

	};

}

// Errors of these commands name the input file (the extension itself sees no file name).
async function named( file, promise ) {

	try {

		return await promise;

	} catch ( e ) {

		e.message = `${file}: ${e.message}`;
		throw e;

	}

}

export default {
	extensions: [ ...ALL_EXTENSIONS, EXTMorphPCACompression ],
	dependencies,
	onProgramReady: ( { program, io, Session } ) => {

		program
			.command( 'morphpack', 'Compress morph-target animations with EXT_morph_pca_compression (the options of `morphpack pack`)' )
			.argument( '<input>', 'Path to read glTF 2.0 (.glb, .gltf) model' )
			.argument( '<output>', 'Path to write output' )
			.option( '--target-kg <kg>', 'KG error target (default 0.1428)', { validator: number( 'target-kg' ) } )
			.option( '--max-error <e>', 'Largest vertex error, relative to the bounding-box diagonal', { validator: number( 'max-error' ) } )
			.option( '--basis <k>', 'Fixed basis count K', { validator: number( 'basis', true ) } )
			.option( '--step <s>', 'Coefficient step with --basis', { validator: number( 'step' ) } )
			.option( '--levels <n>', 'At most n decimation levels', { validator: number( 'levels', true ) } )
			.option( '--fast-decode', 'Static-table coding (bitstream 1.2)', { default: false } )
			.option( '--keep-vertex-order', 'Keep the vertex order and plain indices', { default: false } )
			.option( '--fallback', 'Also write the decoded animation in buffer views, for loaders without the extension', { default: false } )
			.action( ( { args, options, logger } ) => {

				const o = {};
				if ( options.targetKg !== undefined ) o.targetKG = options.targetKg;
				if ( options.maxError !== undefined ) o.maxError = options.maxError;
				if ( options.basis !== undefined ) o.basis = options.basis;
				if ( options.step !== undefined ) o.step = options.step;
				if ( options.levels !== undefined ) o.levels = options.levels;
				if ( options.fastDecode ) o.fastDecode = true;
				if ( options.keepVertexOrder ) o.keepVertexOrder = true;
				if ( options.fallback ) o.fallback = true;
				return named( args.input, Session.create( io, logger, args.input, args.output ).transform( morphpack( o ) ) );

			} );
		program
			.command( 'unmorphpack', 'Decode EXT_morph_pca_compression into ordinary accessors and remove it' )
			.argument( '<input>', 'Path to read glTF 2.0 (.glb, .gltf) model' )
			.argument( '<output>', 'Path to write output' )
			.action( ( { args, logger } ) => named( args.input, Session.create( io, logger, args.input, args.output ).transform( unmorphpack() ) ) );

	},
};
