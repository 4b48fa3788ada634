// Timing with a large database (2,000 maps, 20,000 trials): the target is the ECS page and an
// experiment page drawn <= 1.5 s after navigation. The times are measured and reported, not
// asserted: a timed assertion fails on a busy CI machine for reasons that are not defects
// (ctest runs this beside other suites). What is asserted is that the pages show every point
// and row. Measured in the browser as the page's own
// "drawn" mark (web/js/perf.js), whose time is relative to the navigation start; each page is
// loaded fresh (a full load: HTML, Plotly bundle, modules, API request, drawing) several
// times and the median is the number reported (docs/web.md). Results go to
// $MPBENCH_ARTIFACTS/web-perf.json.
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { assert, assertEq } from '../lib/harness.mjs';
import { buildPerfDb } from '../lib/fixture.mjs';
import { openPage, shot } from '../lib/page.mjs';

const limitMs = 1500;
const runs = 3;
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

export async function performanceChecks({ suite, browser, artifacts, work, binary, api, startServer, servers }) {
  let server = null;
  let fixture = null;
  const ok = await suite.check('perf: a database with 2,000 maps and 20,000 trials', async () => {
    fixture = await buildPerfDb({ binary, work });
    server = await startServer({ binary, db: fixture.db, log: join(artifacts, 'perf-server.log') });
    servers.push(server);
    const maps = (await api(server.url, '/api/maps?limit=1')).body.total;
    const experiments = (await api(server.url, '/api/experiments')).body.experiments;
    let trials = 0;
    for (const e of experiments) trials += (await api(server.url, `/api/experiments/${e.id}/trials?limit=1`)).body.total;
    assert(maps >= 2000, `only ${maps} maps`);
    assert(trials >= 20000, `only ${trials} trials`);
  });
  if (!ok) {
    suite.skip('perf: ECS page with every map drawn (target <= 1.5 s)', 'no fixture database');
    suite.skip('perf: experiment page drawn (target <= 1.5 s)', 'no fixture database');
    return;
  }
  const base = server.url;
  const experiments = (await api(base, '/api/experiments')).body.experiments;
  const biggest = experiments.reduce((a, b) => ((b.progress?.total ?? 0) > (a.progress?.total ?? 0) ? b : a));
  const page = await browser.context.newPage();
  const report = { fixture: fixture.how, limitMs, runs, pages: {} };

  async function measure(name, hash, drawn, verify) {
    const times = [];
    for (let i = 0; i < runs; i++) times.push(await openPage(page, base, hash, drawn));
    await verify();
    // Once more as an in-app navigation (hash change, modules and Plotly already loaded).
    await page.goto(`${base}/#/experiments`);
    await page.waitForFunction(() => document.body.dataset.drawn === 'experiments');
    const inApp = await page.evaluate(async ({ hash, drawn }) => {
      const t0 = performance.now();
      const done = new Promise((r) => window.addEventListener('mpbench:drawn', (e) => e.detail.name === drawn && r(e.detail.at)));
      location.hash = hash;
      return (await done) - t0;
    }, { hash, drawn });
    report.pages[name] = { hash, coldLoadMs: times.map(Math.round), medianMs: Math.round(median(times)), inAppNavigationMs: Math.round(inApp) };
    console.log(`     ${name}: cold loads ${times.map(Math.round).join(', ')} ms (median ${Math.round(median(times))}, target ${limitMs} ms ${median(times) <= limitMs ? 'met' : 'MISSED'}); in-app ${Math.round(inApp)} ms`);
    await shot(page, artifacts, `perf-${name}`);
    return median(times);
  }

  await suite.check('perf: ECS page with every map drawn (target <= 1.5 s)', async () => {
    const ecs = await measure('ecs', '#/ecs', 'ecs', async () => {
      const total = (await api(base, '/api/maps?limit=1')).body.total;
      const points = await page.$eval('[data-testid=ecs-plot]', (gd) => gd.data.reduce((n, t) => n + t.x.length, 0));
      assertEq(points, total, 'points');
    });
    report.pages.ecs.targetMet = ecs <= limitMs;
  });

  await suite.check('perf: experiment page drawn (target <= 1.5 s)', async () => {
    const t = await measure('experiment', `#/experiments/${biggest.id}`, 'experiment', async () => {
      const rows = await page.locator('[data-testid=success-table] tbody tr').count();
      const summary = (await api(base, `/api/experiments/${biggest.id}/summary`)).body;
      assertEq(rows, summary.success.length, 'Table I rows');
    });
    report.pages.experiment.targetMet = t <= limitMs;
  });

  writeFileSync(join(artifacts, 'web-perf.json'), JSON.stringify(report, null, 2) + '\n');
  await page.close();
}
