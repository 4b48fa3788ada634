// The plots on a big database (issue 17's benchmark): the experiment page with all its plots
// (distributions, success against complexity, paired comparison) drawn in real headless
// Chromium, timed from navigation start to the page's 'mpbench:drawn:experiment-plots' mark,
// after the experiment's summary is cached (one GET /summary first, as a viewer's first visit
// leaves it). Reported: the first load (the server's warmer and the page's requests compute the
// three plot aggregates) and the median of later loads (aggregates cached), and each aggregate
// endpoint's wall time and the server's CPU time for it, cold and warm. Then the lab case: a
// fresh server on the same database (the answers stored by the first one), health polled until
// its warmer has looked at the experiment, and the page's first visit in a fresh browser. The
// CPU numbers are the fair ones on a loaded machine.
//
//   node scripts/bench_plots.mjs DB [EXPERIMENT_ID]   (MPBENCH_BINARY=build/mpbench)
//
// Make the database with `mpbench fixture --db DB --maps 20000 --trials 1000000`.
import { resolve } from 'node:path';
import { launchBrowser } from '../tests/web/lib/browser.mjs';
import { api, startServer } from '../tests/web/lib/server.mjs';
import { browserCpu, cpuOf, loadAverage as load, median, rssMb } from '../tests/web/lib/process-cpu.mjs';

const [db, idArg = '1'] = process.argv.slice(2);
if (!db) {
  console.error('usage: node scripts/bench_plots.mjs DB [EXPERIMENT_ID]');
  process.exit(2);
}
const id = Number(idArg);
const binary = resolve(process.env.MPBENCH_BINARY || 'build/mpbench');

const server = await startServer({ binary, db, log: '/tmp/mpbench-bench-plots-server.log' });
let browser = null;
try {
  const serverPid = server.pid;
  async function timed(name, path) {
    const before = cpuOf(serverPid);
    const t0 = performance.now();
    const r = await api(server.url, path);
    const wall = performance.now() - t0;
    const cpu = cpuOf(serverPid) - before;
    console.log(`   ${name.padEnd(44)} wall ${(wall / 1000).toFixed(3)} s   server CPU ${cpu.toFixed(2)} s   (${r.status}, load ${load()})`);
    return r;
  }
  const trials = (await api(server.url, `/api/experiments/${id}/trials?limit=1`)).body.total;
  console.log(`== ${trials} trials in experiment ${id}; load ${load()}`);
  await timed('summary (cached from here on)', `/api/experiments/${id}/summary`);

  browser = await launchBrowser();
  const page = await browser.context.newPage();
  // The renderer's main-thread time (CDP Performance.TaskDuration, seconds of tasks run): what
  // the page cost the browser, less inflated by the machine's load than the wall time.
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Performance.enable');
  const taskSeconds = async () => (await cdp.send('Performance.getMetrics')).metrics.find((m) => m.name === 'TaskDuration').value;
  const url = `${server.url}/#/experiments/${id}`;
  const open = async (first) => {
    if (first) {
      await page.goto('about:blank');
      await page.goto(url, { waitUntil: 'commit' });
    } else {
      await page.reload({ waitUntil: 'commit' });
    }
    const before = first ? 0 : await taskSeconds();
    const cpuBefore = browserCpu(server.pid);
    await page.waitForFunction(() => document.querySelector('[data-testid=experiment-plots]')?.dataset.drawn === '1', null, { timeout: 600_000 });
    const main = (await taskSeconds()) - before;
    const cpu = browserCpu(server.pid) - cpuBefore;
    const marks = await page.evaluate(() => ({
      tables: performance.getEntriesByName('mpbench:drawn:experiment')[0]?.startTime,
      plots: performance.getEntriesByName('mpbench:drawn:experiment-plots')[0]?.startTime,
      draws: performance.getEntriesByType('measure').filter((m) => m.name.startsWith('mpbench:plot:'))
        .map((m) => `${m.name.slice(13)} ${Math.round(m.startTime)}+${Math.round(m.duration)}`).join(', '),
    }));
    return { ...marks, main, cpu };
  };
  // The first load also fills the browser's cache (Plotly, modules): later loads are warm in
  // both the browser and the server.
  const serverBefore = cpuOf(serverPid);
  const first = await open(true);
  console.log(`== experiment page, first load (plot aggregates computed): tables ${Math.round(first.tables)} ms, all plots ${Math.round(first.plots)} ms; server CPU ${(cpuOf(serverPid) - serverBefore).toFixed(2)} s, Chromium ${first.cpu.toFixed(2)} s; load ${load()}`);
  const later = [];
  for (let i = 0; i < 5; i++) later.push(await open(false));
  const ms = (xs) => xs.map((t) => Math.round(t)).join(', ');
  console.log(`== experiment page reloaded, aggregates cached: all plots drawn at ${ms(later.map((t) => t.plots))} ms (median ${Math.round(median(later.map((t) => t.plots)))}); tables median ${Math.round(median(later.map((t) => t.tables)))} ms; load ${load()}`);
  console.log(`   Chromium's CPU time (all its processes) from reload to all plots drawn: ${ms(later.map((t) => 1000 * t.cpu))} ms (median ${Math.round(1000 * median(later.map((t) => t.cpu)))})`);
  console.log(`   each plot's Plotly.react (start+duration ms), last load: ${later.at(-1).draws}`);
  console.log(`   renderer main-thread time to all plots drawn: ${ms(later.map((t) => 1000 * t.main))} ms (median ${Math.round(1000 * median(later.map((t) => t.main)))})`);
  const gd = await page.$eval('[data-testid=paired]', (el) => el.dataset.state);
  console.log(`   paired panel state: ${gd}`);

  // The endpoints alone, on a filter the page has not asked for (cold), then again (warm).
  console.log('== aggregates, cold then warm (map_kind=maze)');
  const pair = (await api(server.url, `/api/experiments/${id}`)).body.spec;
  const a = `${pair.frontends[0]}/${pair.backends[0]}`;
  const b = `${pair.frontends[1] ?? pair.frontends[0]}/${pair.backends[1] ?? pair.backends[0]}`;
  for (const [name, path] of [
    ['distributions metric=backend_ms', `/api/experiments/${id}/distributions?metric=backend_ms&map_kind=maze`],
    ['success-by-ecs', `/api/experiments/${id}/success-by-ecs?map_kind=maze`],
    [`paired ${a} vs ${b}`, `/api/experiments/${id}/paired?a=${a}&b=${b}&map_kind=maze`],
  ]) {
    await timed(`${name}, cold`, path);
    await timed(`${name}, warm`, path);
  }
  console.log(`== server RSS ${rssMb(serverPid) | 0} MB`);
} finally {
  await browser?.close();
  await server.stop();
}

// The lab case: the server restarted on a database whose answers are stored; a new browser.
{
  const again = await startServer({ binary, db, log: '/tmp/mpbench-bench-plots-server2.log' });
  let fresh = null;
  try {
    const t0 = performance.now();
    while ((await api(again.url, '/api/health')).body.warmed_experiments < 1) await new Promise((r) => setTimeout(r, 50));
    console.log(`== fresh server on the same database: its warmer found experiment ${id}'s answers in ${Math.round(performance.now() - t0)} ms, server CPU ${cpuOf(again.pid).toFixed(2)} s since start`);
    fresh = await launchBrowser();
    const page = await fresh.context.newPage();
    const cpuServer = cpuOf(again.pid);
    const cpuBrowser = browserCpu(again.pid);
    await page.goto(`${again.url}/#/experiments/${id}`, { waitUntil: 'commit' });
    await page.waitForFunction(() => document.querySelector('[data-testid=experiment-plots]')?.dataset.drawn === '1', null, { timeout: 600_000 });
    const marks = await page.evaluate(() => ({
      tables: performance.getEntriesByName('mpbench:drawn:experiment')[0]?.startTime,
      plots: performance.getEntriesByName('mpbench:drawn:experiment-plots')[0]?.startTime,
    }));
    console.log(`== first visit, fresh server and fresh browser: tables ${Math.round(marks.tables)} ms, all plots ${Math.round(marks.plots)} ms; server CPU ${(cpuOf(again.pid) - cpuServer).toFixed(2)} s, Chromium ${(browserCpu(again.pid) - cpuBrowser).toFixed(2)} s; load ${load()}`);
    const reloads = [];
    for (let i = 0; i < 3; i++) {
      await page.reload({ waitUntil: 'commit' });
      await page.waitForFunction(() => document.querySelector('[data-testid=experiment-plots]')?.dataset.drawn === '1', null, { timeout: 600_000 });
      reloads.push(await page.evaluate(() => performance.getEntriesByName('mpbench:drawn:experiment-plots')[0]?.startTime));
    }
    console.log(`   then reloaded: all plots drawn at ${reloads.map((t) => Math.round(t)).join(', ')} ms; server RSS ${rssMb(again.pid) | 0} MB`);
  } finally {
    await fresh?.close();
    await again.stop();
  }
}
