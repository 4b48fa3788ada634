// The dashboard on a big database (issue 13's benchmark): the experiment page (Tables I and II,
// failures, the first trials page) and the ECS page (the scatter of the experiment's maps) in real
// headless Chromium, timed from navigation to the page's own 'mpbench:drawn:<page>' mark. Each
// page is opened once on a fresh server (its aggregates computed: cold) and then reloaded five
// times (server caches warm). Reported per load: the mark's time (wall) and Chromium's CPU time
// (all its processes) from navigation to the mark, and the server's CPU time meanwhile; on a
// loaded machine the CPU numbers are the fair ones.
//
//   node scripts/bench_pages.mjs DB [EXPERIMENT_ID]   (MPBENCH_BINARY=build/mpbench)
//
// BENCH_PAGES=ecs (or experiment) times one page only. Each first load also lists the requests
// the page made before its mark (the browser's resource timing: start, duration, body size).
//
// Make the database with `mpbench fixture --db DB --maps 20000 --trials 1000000`.
import { resolve } from 'node:path';
import { launchBrowser } from '../tests/web/lib/browser.mjs';
import { startServer } from '../tests/web/lib/server.mjs';
import { browserCpu, cpuOf, loadAverage as load, median } from '../tests/web/lib/process-cpu.mjs';

const [db, idArg = '1'] = process.argv.slice(2);
if (!db) {
  console.error('usage: node scripts/bench_pages.mjs DB [EXPERIMENT_ID]');
  process.exit(2);
}
const id = Number(idArg);
const binary = resolve(process.env.MPBENCH_BINARY || 'build/mpbench');

const only = process.env.BENCH_PAGES?.split(',');
const pages = [
  ['experiment', `#/experiments/${id}`],
  ['ecs', `#/ecs?experiment=${id}`],
].filter(([name]) => !only || only.includes(name));

const browser = await launchBrowser();
try {
  for (const [name, hash] of pages) {
    // A fresh server per page: its first load pays the aggregates it needs.
    const server = await startServer({ binary, db, log: `/tmp/mpbench-bench-pages-${name}.log` });
    try {
      const page = await browser.context.newPage();
      const open = async (first) => {
        const cpuBefore = browserCpu(server.pid), serverBefore = cpuOf(server.pid);
        if (first) await page.goto(`${server.url}/${hash}`, { waitUntil: 'commit' });
        else await page.reload({ waitUntil: 'commit' });
        await page.waitForFunction((mark) => performance.getEntriesByName(mark).length > 0, `mpbench:drawn:${name}`, { timeout: 600_000 });
        const { drawn, requests } = await page.evaluate((mark) => {
          const at = performance.getEntriesByName(mark)[0].startTime;
          const requests = performance.getEntriesByType('resource').filter((r) => r.startTime < at && /\/api\//.test(r.name))
            .map((r) => `${new URL(r.name).pathname}${new URL(r.name).search} at ${Math.round(r.startTime)} ms for ${Math.round(r.duration)} ms, ${Math.round(r.encodedBodySize / 1024)} KB`);
          return { drawn: at, requests };
        }, `mpbench:drawn:${name}`);
        return { drawn, requests, cpu: browserCpu(server.pid) - cpuBefore, server: cpuOf(server.pid) - serverBefore };
      };
      const first = await open(true);
      console.log(`== ${name} page, first load on a fresh server: drawn at ${Math.round(first.drawn)} ms; Chromium CPU ${Math.round(1000 * first.cpu)} ms; server CPU ${Math.round(1000 * first.server)} ms; load ${load()}`);
      for (const r of first.requests) console.log(`   ${r}`);
      const later = [];
      for (let i = 0; i < 5; i++) later.push(await open(false));
      const ms = (key, scale = 1) => later.map((t) => Math.round(scale * t[key]));
      console.log(`   reloaded x5: drawn at ${ms('drawn').join(', ')} ms (median ${Math.round(median(later.map((t) => t.drawn)))}); ` +
        `Chromium CPU ${ms('cpu', 1000).join(', ')} ms (median ${Math.round(1000 * median(later.map((t) => t.cpu)))}); ` +
        `server CPU median ${Math.round(1000 * median(later.map((t) => t.server)))} ms; load ${load()}`);
      await page.close();
    } finally {
      await server.stop();
    }
  }
} finally {
  await browser.close();
}
