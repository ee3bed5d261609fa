// A worker script for the tests of the worker pool (decoder-robustness.test.js): it stops
// (exits, Node worker_threads) on its first decode job, as a crashed or killed worker would.
import { parentPort } from 'node:worker_threads';

parentPort.on('message', (m) => {
  if (m.type === 'decode') process.exit(7);
});
