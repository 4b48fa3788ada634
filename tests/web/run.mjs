// Browser end-to-end tests of the dashboard (issue 7's acceptance), run by ctest as web.e2e
// with cwd = the repo root, MPBENCH_BINARY = the built mpbench and MPBENCH_ARTIFACTS = a
// folder for screenshots. A real `mpbench serve` with a temporary database, real headless
// Chromium (playwright-core + /usr/bin/chromium + SwiftShader WebGL), no mocks.
//
//   MPBENCH_BINARY=build/mpbench MPBENCH_ARTIFACTS=/tmp/shots node tests/web/run.mjs
//   MPBENCH_E2E_SKIP_PERF=1 ...         skips the 2,000-map / 20,000-trial timing part
//   MPBENCH_E2E_SKIP_FUNCTIONAL=1 ...   skips the small real experiment's checks
//   MPBENCH_E2E_SKIP_PLOTS=1 ...        skips the plots' checks (a fixture database)
//   MPBENCH_E2E_SKIP_STUDIES=1 ...      skips the tuning study's checks (a small real study)
//
// Prints "N passed, M failed" last and exits non-zero on any failure.
import { mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { createSuite } from './lib/harness.mjs';
import { launchBrowser } from './lib/browser.mjs';
import { api, startServer } from './lib/server.mjs';
import { functionalChecks } from './checks/functional.mjs';
import { performanceChecks } from './checks/performance.mjs';
import { plotsChecks } from './checks/plots.mjs';
import { studiesChecks } from './checks/studies.mjs';

const binary = resolve(process.env.MPBENCH_BINARY || 'build/mpbench');
const artifacts = resolve(process.env.MPBENCH_ARTIFACTS || 'test-artifacts');
mkdirSync(artifacts, { recursive: true });
const work = mkdtempSync(join(tmpdir(), 'mpbench-web-e2e-'));
const suite = createSuite();
const started = Date.now();
let browser = null;
const servers = [];

// Hard stop so a hung browser or server never blocks ctest past its timeout.
const watchdog = setTimeout(() => {
  console.log('FAIL watchdog: the e2e run took longer than 14 minutes');
  for (const s of servers) s.kill();
  suite.summary();
  process.exit(1);
}, 14 * 60_000); // under ctest's 900 s TIMEOUT
watchdog.unref();

try {
  browser = await launchBrowser();
  const ctx = { suite, browser, artifacts, work, binary, api, startServer, servers };
  if (process.env.MPBENCH_E2E_SKIP_FUNCTIONAL !== '1') {
    const db = join(work, 'e2e.db');
    const server = await startServer({ binary, db, log: join(artifacts, 'e2e-server.log') });
    servers.push(server);
    await functionalChecks({ ...ctx, base: server.url, db });
  }
  if (process.env.MPBENCH_E2E_SKIP_PLOTS !== '1') await plotsChecks(ctx);
  if (process.env.MPBENCH_E2E_SKIP_STUDIES !== '1') await studiesChecks(ctx);
  if (process.env.MPBENCH_E2E_SKIP_PERF !== '1') await performanceChecks(ctx);
} catch (err) {
  await suite.check('e2e setup', () => { throw err; });
} finally {
  for (const s of servers) await s.stop().catch(() => {});
  await browser?.close();
  rmSync(work, { recursive: true, force: true });
}
console.log(`e2e took ${((Date.now() - started) / 1000).toFixed(1)} s; screenshots in ${artifacts}`);
writeFileSync(join(artifacts, 'web-e2e-done.txt'), new Date().toISOString() + '\n');
const failed = suite.summary();
process.exit(failed ? 1 : 0);
