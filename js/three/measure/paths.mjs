// Measurement (not a test): render time per frame in Chromium (WebGL2) of the plugin's two
// paths, 'morph' (three.js GPU morph targets, 3K + 3 layers), 'shader' (the PCA evaluated in the
// vertex shader from a coefficient texture) and 'cpu' (positions, and with normals the
// transported normals, evaluated in JS and uploaded each frame); the image of each path at one
// time against the CPU path's.
//
//   node three/measure/paths.mjs PACKED.glb...     (from js/; Chromium at /usr/bin/chromium)
//
// Each frame: mixer.setTime, render 256x256, readPixels of one pixel (waits for the GPU).
// Prints the device limits and, per file and path, ms per frame (median of 3 runs of 60 frames).
import { chromium } from 'playwright-core';
import { basename, dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { startServer } from '../../viewer/static-server.js';

const js = resolve( dirname( fileURLToPath( import.meta.url ) ), '../..' );
const files = process.argv.slice( 2 ).map( ( f ) => resolve( f ) );
const mounts = { '/js/': js };
files.forEach( ( f, i ) => mounts[ `/f${i}/` ] = dirname( f ) );

const page = `<!doctype html><meta charset="utf-8"><canvas id="c" width="256" height="256"></canvas>
<script type="importmap">{ "imports": {
  "three": "/js/node_modules/three/build/three.module.js",
  "three/addons/": "/js/node_modules/three/examples/jsm/",
  "morphpack": "/js/morphpack_decoder.js",
  "morphpack/three": "/js/three/GLTFMorphPCACompression.js" } }</script>
<script type="module">
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { MorphpackDecoder } from 'morphpack';
import { GLTFMorphPCACompression } from 'morphpack/three';
window.measure = async ( url, options ) => {
  await MorphpackDecoder.ready;
  const canvas = document.createElement( 'canvas' );
  canvas.width = canvas.height = 256;
  const renderer = new THREE.WebGLRenderer( { canvas, preserveDrawingBuffer: true } );
  renderer.setClearColor( 0x000000, 1 );
  const gl = renderer.getContext();
  const loader = new GLTFLoader();
  loader.register( ( p ) => new GLTFMorphPCACompression( p, MorphpackDecoder, { ...options, maxMorphTargets: 100000 } ) );
  const gltf = await loader.loadAsync( url );
  const scene = new THREE.Scene();
  scene.add( gltf.scene, new THREE.HemisphereLight( 0xffffff, 0x444444, 2 ) );
  let mesh;
  gltf.scene.traverse( ( o ) => { if ( o.isMesh && ! mesh ) mesh = o; } );
  gltf.scene.updateMatrixWorld( true );
  const sphere = new THREE.Box3().setFromObject( gltf.scene ).getBoundingSphere( new THREE.Sphere() );
  const camera = new THREE.PerspectiveCamera( 40, 1, sphere.radius * 0.1, sphere.radius * 10 );
  camera.position.copy( sphere.center ).add( new THREE.Vector3( 0, 0, sphere.radius * 3 ) );
  camera.lookAt( sphere.center );
  const mixer = new THREE.AnimationMixer( gltf.scene );
  mixer.clipAction( gltf.animations[ 0 ] ).play();
  const d = gltf.animations[ 0 ].duration;
  const px = new Uint8Array( 4 );
  const frame = ( i ) => {
    mixer.setTime( ( d * i ) / 60 );
    renderer.render( scene, camera );
    gl.readPixels( 128, 128, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px );
  };
  for ( let i = 0; i < 5; i ++ ) frame( i ); // compile, upload
  const runs = [];
  for ( let r = 0; r < 3; r ++ ) {
    const t0 = performance.now();
    for ( let i = 0; i < 60; i ++ ) frame( i );
    runs.push( ( performance.now() - t0 ) / 60 );
  }
  runs.sort( ( a, b ) => a - b );
  // The image at one time, to compare the paths.
  frame( 30 );
  const image = new Uint8Array( 256 * 256 * 4 );
  gl.readPixels( 0, 0, 256, 256, gl.RGBA, gl.UNSIGNED_BYTE, image );
  const info = GLTFMorphPCACompression.getInfo( mesh );
  const limits = { layers: gl.getParameter( gl.MAX_ARRAY_TEXTURE_LAYERS ), vertexUniforms: gl.getParameter( gl.MAX_VERTEX_UNIFORM_VECTORS ), renderer: gl.getParameter( gl.RENDERER ) };
  renderer.dispose();
  return { ms: runs[ 1 ], info, limits, vertices: mesh.geometry.attributes.position.count, image: Array.from( image ) };
};
window.ready = true;
</script>`;

const server = await startServer( { mounts, routes: { '/paths.html': ( req, res ) => res.writeHead( 200, { 'Content-Type': 'text/html' } ).end( page ) } } );
const browser = await chromium.launch( { executablePath: '/usr/bin/chromium', headless: true, args: [ '--no-sandbox', '--enable-unsafe-swiftshader', '--use-angle=swiftshader', '--ignore-gpu-blocklist' ] } );
try {

	const tab = await browser.newPage();
	tab.on( 'pageerror', ( e ) => console.error( 'page error:', e.message ) );
	await tab.goto( `${server.origin}/paths.html` );
	await tab.waitForFunction( () => window.ready === true );
	let printed = false;
	for ( let i = 0; i < files.length; i ++ ) {

		let reference = null;
		for ( const [ label, options ] of [ [ 'cpu', { path: 'cpu', normals: 'static' } ], [ 'morph', { path: 'morph', normals: 'static' } ], [ 'shader', { path: 'shader', normals: 'static' } ], [ 'cpu + normals', { path: 'cpu', normals: 'recompute' } ] ] ) {

			const r = await tab.evaluate( ( [ url, o ] ) => window.measure( url, o ), [ `${server.origin}/f${i}/${basename( files[ i ] )}`, options ] );
			if ( ! printed ) {

				console.log( `device: ${r.limits.renderer}; MAX_ARRAY_TEXTURE_LAYERS ${r.limits.layers}, MAX_VERTEX_UNIFORM_VECTORS ${r.limits.vertexUniforms}` );
				printed = true;

			}

			// Image against the CPU path's (static normals): the share of pixels that differ by more than 8.
			let differ = 0, lit = 0;
			if ( ! reference ) reference = r.image;
			for ( let p = 0; p < r.image.length; p += 4 ) {

				const d = Math.max( Math.abs( r.image[ p ] - reference[ p ] ), Math.abs( r.image[ p + 1 ] - reference[ p + 1 ] ), Math.abs( r.image[ p + 2 ] - reference[ p + 2 ] ) );
				if ( d > 8 ) differ ++;
				if ( reference[ p ] + reference[ p + 1 ] + reference[ p + 2 ] > 0 ) lit ++;

			}

			console.log( `${basename( files[ i ] )}: ${r.vertices} vertices, K ${r.info.basisCount} (${3 * r.info.basisCount + 3} targets), path ${r.info.path}${label.includes( 'normals' ) ? ' + normals' : ''}: ${r.ms.toFixed( 2 )} ms per frame; image: ${differ} of ${lit} lit pixels of the CPU path's differ` );

		}

	}

} finally {

	await browser.close();
	await server.close();

}
