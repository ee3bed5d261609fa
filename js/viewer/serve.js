#!/usr/bin/env node
// Serves the viewer locally: node viewer/serve.js [FILE.glb | FOLDER] [--port N]
// Prints the viewer's URL (with ?url= for a file; one URL per .glb/.gltf for a folder).
// Serves this package's folder (the viewer, the decoder, node_modules/three) and the given
// file's folder under /files/, from 127.0.0.1 only. Ctrl-C stops it.

import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { startServer } from './static-server.js';

const PKG = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const args = process.argv.slice(2);
let port = 0;
let target = null;
for (let i = 0; i < args.length; i++) {
  if (args[i] === '--port') port = Number(args[++i]);
  else if (args[i] === '--help' || args[i] === '-h') {
    console.log('usage: node viewer/serve.js [FILE.glb | FOLDER] [--port N]');
    process.exit(0);
  } else target = args[i];
}
if (!fs.existsSync(path.join(PKG, 'node_modules', 'three'))) {
  console.error(`serve.js: three is not installed in ${PKG}/node_modules (run npm install there)`);
  process.exit(1);
}
const mounts = { '/': PKG };
let files = [];
if (target) {
  const abs = path.resolve(target);
  if (!fs.existsSync(abs)) {
    console.error(`serve.js: ${target}: no such file or folder`);
    process.exit(1);
  }
  const dir = fs.statSync(abs).isDirectory() ? abs : path.dirname(abs);
  mounts['/files/'] = dir;
  files = fs.statSync(abs).isDirectory()
    ? fs.readdirSync(abs).filter((f) => /\.(glb|gltf)$/i.test(f)).sort()
    : [path.basename(abs)];
}
const server = await startServer({ mounts, port });
const viewer = `${server.origin}/viewer/index.html`;
if (!files.length) console.log(viewer);
for (const f of files) console.log(`${viewer}?url=${encodeURIComponent('/files/' + f)}`);
process.on('SIGINT', async () => {
  await server.close();
  process.exit(0);
});
