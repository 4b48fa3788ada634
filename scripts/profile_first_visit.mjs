// Where a fresh browser's first visit of a page spends its CPU (issues 13 and 17): a server on
// DB (health polled until its warmer has looked at the experiment, so the answers are stored),
// then a new browser with a fresh profile opens the page, three times not instrumented (the
// browser's CPU and the page's mark: the numbers to compare), then once each:
//  1. with a Chrome trace (CDP Tracing): the renderer's and the other threads' time by kind
//     (script compile, script run, style, layout, paint, GC, raster/GPU), summed over the
//     trace's complete events of each thread, nested events counted once (self time);
//  2. with the V8 sampling profiler (CDP Profiler): JS self time by script (Plotly's bundle,
//     our modules, the engine's own garbage collection and compilation).
// and prints the top costs (both instruments add their own overhead: their shares are the
// point, the plain visits' totals are the cost). The browser's own CPU (all its processes) is reported as in
// bench_plots.mjs. The page is ready when its `mpbench:drawn:<mark>` performance mark exists.
//
//   [VISITS=3] [PLAIN_ONLY=1] node scripts/profile_first_visit.mjs DB [HASH_PATH] [MARK]
//     HASH_PATH defaults to experiments/1, MARK to experiment-plots (MPBENCH_BINARY=build/mpbench)
import { resolve } from 'node:path';
import { launchBrowser } from '../tests/web/lib/browser.mjs';
import { api, startServer } from '../tests/web/lib/server.mjs';
import { browserCpu, loadAverage as load, median } from '../tests/web/lib/process-cpu.mjs';

const [db, hashPath = 'experiments/1', mark = 'experiment-plots'] = process.argv.slice(2);
if (!db) {
  console.error('usage: node scripts/profile_first_visit.mjs DB [HASH_PATH] [MARK]');
  process.exit(2);
}
const visits = Number(process.env.VISITS || 3);
const plainOnly = process.env.PLAIN_ONLY === '1'; // skip the instrumented visits
const binary = resolve(process.env.MPBENCH_BINARY || 'build/mpbench');
const drawn = (name) => performance.getEntriesByName(`mpbench:drawn:${name}`).length > 0;

// What a trace event is, by name: the kinds DevTools' performance panel shows.
const kindOf = (name) => {
  if (/compile|Compile|parseOnBackground|Parse(Script|Function)|v8\.parse|StreamingCompile/.test(name)) return 'script compile/parse';
  if (/GC|Gc|gc|MinorGC|MajorGC|V8\.GC/.test(name)) return 'garbage collection';
  if (/^(EvaluateScript|FunctionCall|v8\.run|v8\.callFunction|TimerFire|FireAnimationFrame|EventDispatch|RunMicrotasks|v8\.evaluateModule|V8\.Execute)/.test(name)) return 'script run';
  if (/UpdateLayoutTree|RecalcStyle|ParseAuthorStyleSheet|StyleInvalidat/.test(name)) return 'style';
  if (/^(Layout|UpdateLayerTree|HitTest|PrePaint|Layerize)/.test(name)) return 'layout';
  if (/Paint|Raster|Decode|Composit|Commit|Draw|Tile|Gpu|GPU|SwapBuffers|Skia|Display/.test(name)) return 'paint/raster/GPU';
  if (/ParseHTML|HTMLDocumentParser/.test(name)) return 'HTML parse';
  if (/ResourceSendRequest|ResourceReceive|ResourceFinish|Loader|URLLoader|Network|Resource/.test(name)) return 'loading';
  return 'other';
};

async function visit(server, how) {
  const browser = await launchBrowser();
  try {
    const page = await browser.context.newPage();
    const cdp = await page.context().newCDPSession(page);
    const cpuBefore = browserCpu(server.pid);
    let result;
    if (how === 'trace') {
      const events = [];
      cdp.on('Tracing.dataCollected', ({ value }) => events.push(...value));
      const done = new Promise((r) => cdp.once('Tracing.tracingComplete', r));
      await cdp.send('Tracing.start', {
        transferMode: 'ReportEvents',
        traceConfig: {
          includedCategories: ['devtools.timeline', 'v8', 'v8.execute', 'blink', 'cc', 'gpu', 'viz', 'loading', 'toplevel',
            'disabled-by-default-devtools.timeline', 'disabled-by-default-v8.compile', 'disabled-by-default-v8.gc'],
        },
      });
      await page.goto(`${server.url}/#/${hashPath}`, { waitUntil: 'commit' });
      await page.waitForFunction(drawn, mark, { timeout: 600_000 });
      result = { at: await page.evaluate((m) => performance.getEntriesByName(`mpbench:drawn:${m}`)[0].startTime, mark) };
      await cdp.send('Tracing.end');
      await done;
      result.events = events;
    } else if (how === 'profile') {
      await cdp.send('Profiler.enable');
      await cdp.send('Profiler.setSamplingInterval', { interval: 500 });
      await cdp.send('Profiler.start');
      await page.goto(`${server.url}/#/${hashPath}`, { waitUntil: 'commit' });
      await page.waitForFunction(drawn, mark, { timeout: 600_000 });
      result = { at: await page.evaluate((m) => performance.getEntriesByName(`mpbench:drawn:${m}`)[0].startTime, mark) };
      result.profile = (await cdp.send('Profiler.stop')).profile;
    } else {
      await page.goto(`${server.url}/#/${hashPath}`, { waitUntil: 'commit' });
      await page.waitForFunction(drawn, mark, { timeout: 600_000 });
      result = { at: await page.evaluate((m) => performance.getEntriesByName(`mpbench:drawn:${m}`)[0].startTime, mark) };
    }
    result.cpu = browserCpu(server.pid) - cpuBefore;
    return result;
  } finally {
    await browser.close();
  }
}

// Self time of each complete event ('X', or B/E pairs) per thread: a thread's events nest, so
// a parent's time less its children's is what that kind of work cost.
function traceSummary(events) {
  const threadName = new Map();
  for (const e of events) if (e.ph === 'M' && e.name === 'thread_name') threadName.set(`${e.pid}:${e.tid}`, e.args.name);
  const byThread = new Map();
  const open = new Map();
  for (const e of events) {
    const key = `${e.pid}:${e.tid}`;
    if (e.ph === 'X' && e.dur > 0) (byThread.get(key) ?? byThread.set(key, []).get(key)).push({ name: e.name, ts: e.ts, end: e.ts + e.dur });
    else if (e.ph === 'B') (open.get(key) ?? open.set(key, []).get(key)).push(e);
    else if (e.ph === 'E') {
      const b = open.get(key)?.pop();
      if (b) (byThread.get(key) ?? byThread.set(key, []).get(key)).push({ name: b.name, ts: b.ts, end: e.ts });
    }
  }
  const rows = [];
  for (const [key, list] of byThread) {
    list.sort((x, y) => x.ts - y.ts || y.end - x.end);
    const self = new Map();
    const stack = [];
    const add = (name, us) => self.set(name, (self.get(name) ?? 0) + us);
    for (const ev of list) {
      while (stack.length && stack.at(-1).end <= ev.ts) stack.pop();
      const parent = stack.at(-1);
      const end = Math.min(ev.end, parent ? parent.end : ev.end);
      if (parent) add(parent.name, -(end - ev.ts));
      add(ev.name, end - ev.ts);
      stack.push({ ...ev, end });
    }
    const total = [...self.values()].reduce((a, b) => a + b, 0);
    rows.push({ thread: threadName.get(key) ?? key, total, self });
  }
  return rows.sort((a, b) => b.total - a.total);
}

function profileSummary(profile) {
  const byId = new Map(profile.nodes.map((n) => [n.id, n]));
  const dt = new Map();
  profile.samples.forEach((id, i) => dt.set(id, (dt.get(id) ?? 0) + (profile.timeDeltas[i] ?? 0)));
  const byScript = new Map();
  const byFunction = new Map();
  for (const [id, us] of dt) {
    const f = byId.get(id).callFrame;
    const script = f.url ? f.url.replace(/^https?:\/\/[^/]+/, '') : f.functionName || '(native)';
    byScript.set(script, (byScript.get(script) ?? 0) + us);
    const fn = `${f.functionName || '(anonymous)'} ${script.split('/').pop()}:${f.lineNumber + 1}`;
    byFunction.set(fn, (byFunction.get(fn) ?? 0) + us);
  }
  return { byScript, byFunction };
}

// One bundle alone: a fresh browser on a small same-origin document adds its <script> and
// waits for it to run (fetch, compile, Plotly's initialisation): its CPU and wall, n times.
async function bundleCost(server, path, n) {
  const runs = [];
  for (let i = 0; i < n; i++) {
    const browser = await launchBrowser();
    try {
      const page = await browser.context.newPage();
      await page.goto(`${server.url}/api/health`);
      const before = browserCpu(server.pid);
      const wall = await page.evaluate((src) => new Promise((resolve, reject) => {
        const t0 = performance.now();
        const script = Object.assign(document.createElement('script'), { src, onerror: reject });
        script.onload = () => resolve(performance.now() - t0);
        document.head.append(script);
      }), path);
      runs.push({ wall, cpu: browserCpu(server.pid) - before });
    } finally {
      await browser.close();
    }
  }
  return runs;
}

const top = (map, n) => [...map].sort((a, b) => b[1] - a[1]).slice(0, n);
const ms = (us) => `${(us / 1000).toFixed(0).padStart(6)} ms`;

const server = await startServer({ binary, db, log: '/tmp/mpbench-profile-server.log' });
try {
  while ((await api(server.url, '/api/health')).body.warmed_experiments < 1) await new Promise((r) => setTimeout(r, 50));
  const list = (xs) => xs.map((x) => x.toFixed(2)).join(', ');
  for (const path of ['/node_modules/plotly.js-dist-min/plotly.min.js', '/node_modules/plotly.js-cartesian-dist-min/plotly-cartesian.min.js']) {
    const runs = await bundleCost(server, path, visits);
    console.log(`== ${path} alone, fresh browser (x${visits}): loaded in ${list(runs.map((r) => r.wall / 1000))} s, Chromium CPU ${list(runs.map((r) => r.cpu))} s (median ${median(runs.map((r) => r.cpu)).toFixed(2)}); load ${load()}`);
  }
  const plain = [];
  for (let i = 0; i < visits; i++) plain.push(await visit(server, 'plain'));
  console.log(`== first visit of #/${hashPath}, fresh browser, not instrumented (x${visits}): ${mark} drawn at ${list(plain.map((v) => v.at / 1000))} s (median ${(median(plain.map((v) => v.at)) / 1000).toFixed(2)}); Chromium CPU ${list(plain.map((v) => v.cpu))} s (median ${median(plain.map((v) => v.cpu)).toFixed(2)}); load ${load()}`);
  if (!plainOnly) {
    const traced = await visit(server, 'trace');
    console.log(`== traced first visit of #/${hashPath}: ${mark} drawn at ${Math.round(traced.at)} ms, Chromium CPU ${traced.cpu.toFixed(2)} s; load ${load()}`);
    const threads = traceSummary(traced.events);
    for (const t of threads.slice(0, 6)) {
      console.log(`   thread ${t.thread}: ${ms(t.total)} in trace events`);
      const kinds = new Map();
      for (const [name, us] of t.self) kinds.set(kindOf(name), (kinds.get(kindOf(name)) ?? 0) + us);
      console.log(`     by kind: ${top(kinds, 9).map(([k, us]) => `${k} ${(us / 1000).toFixed(0)}`).join(', ')} (ms)`);
      console.log(`     top events: ${top(t.self, 8).map(([k, us]) => `${k} ${(us / 1000).toFixed(0)}`).join(', ')} (ms)`);
    }
    const profiled = await visit(server, 'profile');
    console.log(`== profiled first visit: ${mark} drawn at ${Math.round(profiled.at)} ms, Chromium CPU ${profiled.cpu.toFixed(2)} s; load ${load()}`);
    const { byScript, byFunction } = profileSummary(profiled.profile);
    console.log('   renderer JS self time by script (V8 sampling profiler; "(program)" = the engine outside JS, incl. compile, style, layout, paint):');
    for (const [s, us] of top(byScript, 10)) console.log(`   ${ms(us)}  ${s}`);
    console.log('   top functions by self time:');
    for (const [f, us] of top(byFunction, 12)) console.log(`   ${ms(us)}  ${f}`);
  }
} finally {
  await server.stop();
}
