// The decoding worker of morphpack_decoder.js (MorphpackDecoder.useWorkers): a browser module
// Worker or a Node worker_threads Worker. It receives the compiled WebAssembly.Module from
// the page ({ type: 'init', module }), then decode jobs ({ type: 'decode', id, header,
// sections, triangles }), and answers { id, result } or { id, error }.
import { MorphpackDecoder, MorphpackError } from './morphpack_decoder.js';

let port;
if (typeof WorkerGlobalScope !== 'undefined' && typeof self !== 'undefined' && self instanceof WorkerGlobalScope) {
  port = { on: (f) => (self.onmessage = (ev) => f(ev.data)), post: (m, t) => self.postMessage(m, t) };
} else {
  const { parentPort } = await import('node:worker_threads');
  port = { on: (f) => parentPort.on('message', f), post: (m, t) => parentPort.postMessage(m, t) };
}

let ready = null;

function serialise(e) {
  if (e instanceof MorphpackError) return { code: e.code, detail: e.detail, section: e.section };
  // A programming error or a bad argument: still an answer, never a silent worker.
  return { code: -1, detail: String((e && e.message) || e), section: undefined };
}

port.on(async (m) => {
  if (m.type === 'init') {
    ready = MorphpackDecoder.instantiate(m.module);
    return;
  }
  if (m.type !== 'decode') return;
  try {
    if (!ready) ready = MorphpackDecoder.ready;
    await ready;
    const result = MorphpackDecoder.decode(m.header, m.sections, m.triangles);
    const transfer = [result.mean, result.basis, result.coefficients, result.quantized, result.indices].map(
      (a) => a.buffer,
    );
    port.post({ id: m.id, result }, transfer);
  } catch (e) {
    port.post({ id: m.id, error: serialise(e) });
  }
});
