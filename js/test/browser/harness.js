// In-page side of the browser test runner (run.js). A test module registers tests with
// `test(name, fn, options)`; run.js opens one page per test and this module runs it and
// reports the result through the functions run.js exposes (window.__mpReport, __mpFixture).
//
// options: { timeout: ms (default 60000), expectErrors: true (page errors and console errors
// do not fail the test), allowConsole: [RegExp] (console errors matching one do not) }. A test skips itself with `skip(reason)`.

const registry = [];

export function test(name, fn, options = {}) {
  if (registry.some((t) => t.name === name)) throw new Error(`duplicate test name: ${name}`);
  registry.push({ name, fn, options });
}

export class SkipSignal extends Error {
  constructor(reason) {
    super(reason);
    this.name = 'SkipSignal';
  }
}

export function skip(reason) {
  throw new SkipSignal(reason);
}

/** Asks run.js (Node) for a fixture: packed files, decoded frames, listings. Resolves to JSON. */
export async function fixture(kind, args = {}) {
  if (typeof window.__mpFixture !== 'function') throw new Error('not running under run.js');
  const r = JSON.parse(await window.__mpFixture(kind, JSON.stringify(args)));
  if (r.skip) throw new SkipSignal(r.skip);
  if (r.error) throw new Error(`fixture ${kind}: ${r.error}`);
  return r.value;
}

/** Prints a line in run.js's output under the test's name (figures, notes). */
export function note(text) {
  if (typeof window.__mpNote === 'function') window.__mpNote(String(text));
}

export async function fetchBytes(url) {
  const r = await fetch(url);
  if (!r.ok) throw new Error(`${url}: HTTP ${r.status}`);
  return new Uint8Array(await r.arrayBuffer());
}

export async function fetchJson(url) {
  const r = await fetch(url);
  if (!r.ok) throw new Error(`${url}: HTTP ${r.status}`);
  return r.json();
}

export const assert = {
  ok(value, message) {
    if (!value) throw new Error(message || `expected a true value, got ${value}`);
  },
  equal(actual, expected, message) {
    if (actual !== expected) throw new Error(`${message ? message + ': ' : ''}expected ${expected}, got ${actual}`);
  },
  below(actual, limit, message) {
    if (!(actual <= limit)) throw new Error(`${message ? message + ': ' : ''}${actual} is not <= ${limit}`);
  },
  /** Element-wise equality of two typed arrays; the message names the first differing index. */
  arraysEqual(actual, expected, message) {
    if (actual.length !== expected.length)
      throw new Error(`${message ? message + ': ' : ''}length ${actual.length}, expected ${expected.length}`);
    for (let i = 0; i < actual.length; i++) {
      if (actual[i] !== expected[i] && !(Number.isNaN(actual[i]) && Number.isNaN(expected[i])))
        throw new Error(`${message ? message + ': ' : ''}element ${i} is ${actual[i]}, expected ${expected[i]}`);
    }
  },
  async rejects(promise, check, message) {
    let value;
    try {
      value = await promise;
    } catch (e) {
      if (check) check(e);
      return e;
    }
    throw new Error(`${message ? message + ': ' : ''}expected a rejection, resolved with ${value}`);
  },
};

function describeError(e) {
  if (e && e.stack && typeof e.stack === 'string') return e.stack.includes(e.message) ? e.stack : `${e.message}\n${e.stack}`;
  return String(e);
}

window.addEventListener('unhandledrejection', (ev) => {
  if (typeof window.__mpPageError === 'function') window.__mpPageError(`unhandled rejection: ${describeError(ev.reason)}`);
});
window.addEventListener('error', (ev) => {
  if (typeof window.__mpPageError === 'function') window.__mpPageError(`uncaught error: ${ev.message} (${ev.filename}:${ev.lineno})`);
});

/** Called by the page shell run.js serves: ?module=URL&test=NAME or ?module=URL&list=1. */
export async function runFromQuery(params) {
  const moduleUrl = params.get('module');
  let status = 'fail';
  let message = '';
  const t0 = performance.now();
  try {
    await import(moduleUrl);
  } catch (e) {
    await window.__mpReport(JSON.stringify({ status: 'fail', message: `cannot load ${moduleUrl}: ${describeError(e)}` }));
    return;
  }
  if (params.get('list')) {
    await window.__mpReport(JSON.stringify({
      status: 'list',
      tests: registry.map((t) => ({ name: t.name, timeout: t.options.timeout || 60000, expectErrors: !!t.options.expectErrors, allowConsole: (t.options.allowConsole || []).map((r) => r.source) })),
    }));
    return;
  }
  const t = registry.find((x) => x.name === params.get('test'));
  if (!t) {
    await window.__mpReport(JSON.stringify({ status: 'fail', message: `no test named ${params.get('test')}` }));
    return;
  }
  try {
    await t.fn();
    status = 'pass';
  } catch (e) {
    if (e instanceof SkipSignal) {
      status = 'skip';
      message = e.message;
    } else {
      status = 'fail';
      message = describeError(e);
    }
  }
  await window.__mpReport(JSON.stringify({ status, message, ms: performance.now() - t0 }));
}
