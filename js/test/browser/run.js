#!/usr/bin/env node
// Browser test runner: serves js/ (and the repository's conformance data and the fixture
// cache) from 127.0.0.1, drives headless Chromium (/usr/bin/chromium or $CHROMIUM) through
// playwright-core, opens one page per test of every js/test/browser/*.test.js module, and
// prints one line per test and `N passed, N failed, N skipped`. Exits 1 on any failure.
//
// usage: node test/browser/run.js [--verbose] [--timeout-scale X] [SUBSTRING...]
//   SUBSTRING  run only tests whose "module > name" contains one of them
//
// A test fails on a thrown error, a page error, an unhandled rejection, a console error or a
// crash, unless it was registered with { expectErrors: true }; a page that does not report
// within its timeout (fixture time excluded) fails and is closed. The browser and the server
// are closed on every exit path; a global watchdog ends the run if anything hangs.

import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { startServer } from '../../viewer/static-server.js';
import { handleFixture, saveUpload, JS_DIR, REPO, CACHE } from './fixtures.js';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
export const CHROMIUM_ARGS = [
  '--no-sandbox',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--no-first-run',
  '--enable-unsafe-swiftshader',
];

/** The import map every page uses: the package's modules and three from js/node_modules. */
export function importMap() {
  return {
    imports: {
      morphpack: '/js/morphpack_decoder.js',
      'morphpack/three': '/js/three/GLTFMorphPCACompression.js',
      three: '/js/node_modules/three/build/three.module.js',
      'three/addons/': '/js/node_modules/three/examples/jsm/',
    },
  };
}

export function shellPage() {
  return `<!doctype html>
<html><head><meta charset="utf-8"><title>morphpack browser test</title>
<script type="importmap">${JSON.stringify(importMap())}</script>
<style>html,body{margin:0;background:#202124}</style></head>
<body>
<script type="module">
import { runFromQuery } from '/js/test/browser/harness.js';
runFromQuery(new URLSearchParams(location.search));
</script>
</body></html>`;
}

/** Starts the server the tests (and the benchmark) use. */
export async function startTestServer(log, extraRoutes = {}) {
  fs.mkdirSync(CACHE, { recursive: true });
  return startServer({
    mounts: {
      '/js/': JS_DIR,
      // A development override of js/node_modules (three, meshoptimizer) for the pages.
      ...(process.env.MORPHPACK_NODE_MODULES ? { '/js/node_modules/': process.env.MORPHPACK_NODE_MODULES } : {}),
      '/repo/conformance/': path.join(REPO, 'conformance'),
      '/cache/': CACHE,
    },
    routes: {
      ...extraRoutes,
      '/__upload': (req, res, url) => {
        if (req.method !== 'POST') {
          res.writeHead(405);
          res.end();
          return;
        }
        const parts = [];
        req.on('data', (d) => parts.push(d));
        req.on('end', () => {
          try {
            saveUpload(url.searchParams.get('name') || '', Buffer.concat(parts));
            res.writeHead(204);
          } catch (e) {
            res.writeHead(400, { 'Content-Type': 'text/plain' });
            res.write(e.message);
          }
          res.end();
        });
      },
      '/favicon.ico': (req, res) => {
        res.writeHead(204);
        res.end();
      },
      '/__test/page.html': (req, res) => {
        res.writeHead(200, { 'Content-Type': 'text/html; charset=utf-8', 'Cache-Control': 'no-store' });
        res.end(shellPage());
      },
    },
    log,
  });
}

export async function loadPlaywright() {
  try {
    if (process.env.MORPHPACK_NODE_MODULES) return await import(pathToFileURL(path.join(process.env.MORPHPACK_NODE_MODULES, 'playwright-core', 'index.mjs')).href);
    return await import('playwright-core');
  } catch (e) {
    throw new Error(`playwright-core is not installed (run npm install in ${JS_DIR}): ${e.message}`);
  }
}

export async function launchBrowser() {
  if (!fs.existsSync(CHROMIUM)) throw new Error(`Chromium not found at ${CHROMIUM} (apt-get install chromium, or set CHROMIUM)`);
  const { chromium } = await loadPlaywright();
  return chromium.launch({ executablePath: CHROMIUM, headless: true, args: CHROMIUM_ARGS, timeout: 60000 });
}

function fmtMs(ms) {
  return ms >= 1000 ? `${(ms / 1000).toFixed(1)} s` : `${Math.round(ms)} ms`;
}

/**
 * Opens the shell page for a module (list mode or one test) and waits for its report.
 * Resolves to { report, errors, notes }. Never waits longer than timeoutMs plus the time spent
 * in fixtures.
 */
async function runPage(context, origin, moduleUrl, testName, timeoutMs, verbose) {
  const page = await context.newPage();
  const errors = [];
  const notes = [];
  let fixtureBusy = 0;
  let fixtureMs = 0;
  let settle;
  const reported = new Promise((resolve) => (settle = resolve));
  page.on('pageerror', (e) => errors.push(`page error: ${e.message}`));
  page.on('crash', () => {
    errors.push('page crashed');
    settle({ status: 'fail', message: 'page crashed' });
  });
  page.on('console', (msg) => {
    if (verbose) console.log(`    [console.${msg.type()}] ${msg.text()}`);
    if (msg.type() === 'error') errors.push(`console error: ${msg.text()}`);
  });
  page.on('worker', (w) => {
    w.on('console', (msg) => {
      if (msg.type() === 'error') errors.push(`worker console error: ${msg.text()}`);
    });
  });
  await page.exposeFunction('__mpReport', (json) => settle(JSON.parse(json)));
  await page.exposeFunction('__mpNote', (text) => notes.push(text));
  await page.exposeFunction('__mpPageError', (text) => errors.push(text));
  await page.exposeFunction('__mpFixture', async (kind, argsJson) => {
    fixtureBusy++;
    const t0 = Date.now();
    try {
      return JSON.stringify(await handleFixture(kind, JSON.parse(argsJson)));
    } finally {
      fixtureBusy--;
      fixtureMs += Date.now() - t0;
    }
  });
  const q = new URLSearchParams({ module: moduleUrl });
  if (testName === null) q.set('list', '1');
  else q.set('test', testName);
  const start = Date.now();
  let timer;
  const timeout = new Promise((resolve) => {
    const tick = () => {
      // Fixture time (packing files with the command line) does not count against the page.
      const spent = Date.now() - start - fixtureMs;
      if (fixtureBusy === 0 && spent > timeoutMs) resolve({ status: 'fail', message: `timed out after ${fmtMs(timeoutMs)} (page did not report)` });
      else timer = setTimeout(tick, 250);
    };
    timer = setTimeout(tick, 250);
  });
  try {
    await page.goto(`${origin}/__test/page.html?${q}`, { timeout: 30000, waitUntil: 'load' }).catch((e) => settle({ status: 'fail', message: `navigation failed: ${e.message}` }));
    const report = await Promise.race([reported, timeout]);
    return { report, errors, notes, ms: Date.now() - start };
  } finally {
    clearTimeout(timer);
    await page.close({ runBeforeUnload: false }).catch(() => {});
  }
}

async function main() {
  const argv = process.argv.slice(2);
  const verbose = argv.includes('--verbose');
  let scale = 1;
  const filters = [];
  for (let i = 0; i < argv.length; i++) {
    if (argv[i] === '--verbose') continue;
    if (argv[i] === '--timeout-scale') scale = Number(argv[++i]);
    else filters.push(argv[i]);
  }
  const modules = fs.readdirSync(HERE).filter((f) => f.endsWith('.test.js')).sort();
  let passed = 0, failed = 0, skipped = 0;
  let server = null, browser = null;
  // The watchdog: nothing here may hang the run (a wedged browser process included).
  const watchdog = setTimeout(() => {
    console.log('browser tests: global timeout (60 min); aborting');
    console.log(`${passed} passed, ${failed + 1} failed, ${skipped} skipped`);
    if (browser) try { browser.process && browser.process()?.kill('SIGKILL'); } catch {}
    process.exit(1);
  }, 60 * 60 * 1000);
  watchdog.unref();
  const cleanup = async () => {
    if (browser) await Promise.race([browser.close().catch(() => {}), new Promise((r) => setTimeout(r, 10000))]);
    browser = null;
    if (server) await server.close();
    server = null;
  };
  for (const sig of ['SIGINT', 'SIGTERM']) {
    process.on(sig, async () => {
      await cleanup();
      process.exit(130);
    });
  }
  try {
    server = await startTestServer(verbose ? (l) => console.log(`    [http] ${l}`) : null);
    browser = await launchBrowser();
    for (const mod of modules) {
      const moduleUrl = `/js/test/browser/${mod}`;
      const context = await browser.newContext({ viewport: { width: 960, height: 640 }, deviceScaleFactor: 1 });
      try {
        const listing = await runPage(context, server.origin, moduleUrl, null, 30000 * scale, verbose);
        if (listing.report.status !== 'list') {
          failed++;
          console.log(`FAIL ${mod}: ${listing.report.message}${listing.errors.length ? '\n     ' + listing.errors.join('\n     ') : ''}`);
          continue;
        }
        for (const t of listing.report.tests) {
          const full = `${mod.replace(/\.test\.js$/, '')} > ${t.name}`;
          if (filters.length && !filters.some((f) => full.includes(f))) continue;
          const r = await runPage(context, server.origin, moduleUrl, t.name, t.timeout * scale, verbose);
          let { status, message } = r.report;
          const allowed = (t.allowConsole || []).map((x) => new RegExp(x));
          r.errors = r.errors.filter((e) => !(e.startsWith('console error: ') && allowed.some((re) => re.test(e))));
          if (status === 'pass' && r.errors.length && !t.expectErrors) {
            status = 'fail';
            message = r.errors.join('\n');
          } else if (status === 'fail' && r.errors.length && !t.expectErrors) {
            message += '\n' + r.errors.join('\n');
          }
          const when = fmtMs(r.ms);
          if (status === 'pass') {
            passed++;
            console.log(`ok   ${full} (${when})`);
          } else if (status === 'skip') {
            skipped++;
            console.log(`skip ${full}: ${message}`);
          } else {
            failed++;
            console.log(`FAIL ${full} (${when})\n     ${String(message).split('\n').slice(0, 30).join('\n     ')}`);
          }
          for (const n of r.notes) console.log(`     ${n}`);
        }
      } finally {
        await context.close().catch(() => {});
      }
    }
  } catch (e) {
    failed++;
    console.log(`FAIL runner: ${e && e.stack || e}`);
  } finally {
    await cleanup();
    clearTimeout(watchdog);
  }
  console.log(`${passed} passed, ${failed} failed, ${skipped} skipped`);
  process.exitCode = failed ? 1 : 0;
}

if (import.meta.url === pathToFileURL(process.argv[1]).href) main();
