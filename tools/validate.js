#!/usr/bin/env node
// Runs the Khronos glTF-Validator (tools/node/node_modules/gltf-validator, installed by
// scripts/setup.sh) on one .glb/.gltf and prints its JSON report on stdout.
//
//   node tools/validate.js FILE [--max-issues N]
//
// Exit code: 0 when the report has no errors, 1 when it has errors, 2 when the file cannot be
// read or the validator is missing. Warnings do not change the exit code: the caller decides
// which ones the spec explains (spec/README.md, "Validator notes").
'use strict';
const fs = require('fs');
const path = require('path');

let validator;
try {
  validator = require(path.join(__dirname, 'node', 'node_modules', 'gltf-validator'));
} catch (e) {
  console.error('validate.js: gltf-validator is not installed (run scripts/setup.sh)');
  process.exit(2);
}

const args = process.argv.slice(2);
if (args.length < 1) {
  console.error('usage: node tools/validate.js FILE [--max-issues N]');
  process.exit(2);
}
const file = path.resolve(args[0]);
let maxIssues = 1000;
const m = args.indexOf('--max-issues');
if (m >= 0 && args[m + 1]) maxIssues = parseInt(args[m + 1], 10);

let bytes;
try {
  bytes = fs.readFileSync(file);
} catch (e) {
  console.error(`validate.js: ${file}: ${e.message}`);
  process.exit(2);
}

validator
  .validateBytes(new Uint8Array(bytes), {
    uri: path.basename(file),
    maxIssues: maxIssues,
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        const p = path.resolve(path.dirname(file), decodeURIComponent(uri));
        fs.readFile(p, (err, data) => (err ? reject(err.toString()) : resolve(new Uint8Array(data))));
      }),
  })
  .then((report) => {
    process.stdout.write(JSON.stringify(report, null, 2) + '\n');
    process.exit(report.issues.numErrors > 0 ? 1 : 0);
  })
  .catch((error) => {
    console.error(`validate.js: ${file}: ${error}`);
    process.exit(2);
  });
