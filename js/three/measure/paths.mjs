// Measurement (not a test): render time per frame in Chromium (WebGL2) of the plugin's two
// paths, 'morph' (three.js GPU morph targets, 3K + 3 layers) and 'cpu' (positions, and with
// normals the transported normals, evaluated in JS and uploaded each frame).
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
  const renderer = new THREE.WebGLRenderer( { canvas: document.getElementById( 'c' ) } );
  const gl = renderer.getContext();
  const loader = new GLTFLoader();
  loader.register( ( p ) => new GLTFMorphPCACompression( p, MorphpackDecoder, { ...options, maxMorphTargets: 100000 } ) );
  const gltf = await loader.loadAsync( url );
  const scene = new THREE.Scene();
  scene.add( gltf.scene, new THREE.HemisphereLight( 0xffffff, 0x444444, 2 ) );
  let mesh;
  gltf.scene.traverse( ( o ) => { if ( o.isMesh && ! mesh ) mesh = o; } );
  const sphere = mesh.geometry.boundingSphere;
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
    gl.readPixels( 0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px );
  };
  for ( let i = 0; i < 5; i ++ ) frame( i ); // compile, upload
  const runs = [];
  for ( let r = 0; r < 3; r ++ ) {
    const t0 = performance.now();
    for ( let i = 0; i < 60; i ++ ) frame( i );
    runs.push( ( performance.now() - t0 ) / 60 );
  }
  runs.sort( ( a, b ) => a - b );
  const info = GLTFMorphPCACompression.getInfo( mesh );
  const limits = { layers: gl.getParameter( gl.MAX_ARRAY_TEXTURE_LAYERS ), vertexUniforms: gl.getParameter( gl.MAX_VERTEX_UNIFORM_VECTORS ), renderer: gl.getParameter( gl.RENDERER ) };
  renderer.dispose();
  return { ms: runs[ 1 ], info, limits, vertices: mesh.geometry.attributes.position.count };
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

		for ( const [ label, options ] of [ [ 'morph', { path: 'morph', normals: 'static' } ], [ 'cpu', { path: 'cpu', normals: 'static' } ], [ 'cpu + normals', { path: 'cpu', normals: 'recompute' } ] ] ) {

			const r = await tab.evaluate( ( [ url, o ] ) => window.measure( url, o ), [ `${server.origin}/f${i}/${basename( files[ i ] )}`, options ] );
			if ( ! printed ) {

				console.log( `device: ${r.limits.renderer}; MAX_ARRAY_TEXTURE_LAYERS ${r.limits.layers}, MAX_VERTEX_UNIFORM_VECTORS ${r.limits.vertexUniforms}` );
				printed = true;

			}

			console.log( `${basename( files[ i ] )}: ${r.vertices} vertices, K ${r.info.basisCount} (${3 * r.info.basisCount + 3} targets), path ${r.info.path}${label.includes( 'normals' ) ? ' + normals' : ''}: ${r.ms.toFixed( 2 )} ms per frame` );

		}

	}

} finally {

	await browser.close();
	await server.close();

}
