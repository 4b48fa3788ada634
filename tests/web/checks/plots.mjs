// The plots (issue 17) against a real server over a fixture database (`mpbench fixture`: two
// map kinds, ten planner pairs, 6,000 trials, so the distributions arrive as quantile sketches):
// each figure shows the numbers the API returns (quartiles, ECDF steps, Wilson bands, the
// paired counts and p-values), follows the URL and the filters, and exports PNG, SVG and CSV
// with the filters in the file name. The ECS page draws success against complexity for the
// chosen experiment.
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { assert, assertEq } from '../lib/harness.mjs';
import { openPage, shot } from '../lib/page.mjs';
import { boxRows, ecdfFigure } from '../../../web/js/plots/distributions.js';
import { boxStats, signTest, mcnemarExact, wilson } from '../../../web/js/plots/stats.js';
import { pairedModel } from '../../../web/js/plots/paired.js';
import { toCsv } from '../../../web/js/plots/export.js';

const near = (a, b, what, tol = 1e-9) => assert(Math.abs(a - b) <= tol * Math.max(1, Math.abs(b)), `${what}: ${a} != ${b}`);

export async function plotsChecks({ suite, browser, artifacts, work, binary, api, startServer, servers }) {
  const db = join(work, 'plots.db');
  execFileSync(binary, ['fixture', '--db', db, '--maps', '40', '--trials', '6000', '--seed', '5', '--name', 'plots'], { stdio: 'ignore' });
  const server = await startServer({ binary, db, log: join(artifacts, 'plots-server.log') });
  servers.push(server);
  const base = server.url;
  const id = (await api(base, '/api/experiments')).body.experiments[0].id;
  const page = await browser.context.newPage();
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(e.message));
  const requests = [];
  page.on('request', (r) => { if (r.url().includes(`/api/experiments/${id}/`)) requests.push(r.url()); });
  const plotData = (testid) => page.$eval(`[data-testid=${testid}-plot]`, (gd) => ({ data: gd.data, layout: gd.layout }));
  const plotsDrawn = (loads = 1) => page.waitForFunction((n) => Number(document.querySelector('[data-testid=experiment-plots]')?.dataset.loads ?? 0) >= n, loads, { timeout: 60_000 });
  const loads = () => page.$eval('[data-testid=experiment-plots]', (el) => Number(el.dataset.loads ?? 0));

  await suite.check('plots: box plots and ECDFs per pair equal the API\'s sketches', async () => {
    await openPage(page, base, `#/experiments/${id}`, 'experiment');
    await plotsDrawn();
    const dist = (await api(base, `/api/experiments/${id}/distributions?metric=total_ms`)).body;
    assertEq(dist.groups.length, 10, 'pairs');
    assert(dist.groups.some((g) => !g.ok.exact), 'some group arrives as a sketch');
    const { data, layout } = await plotData('distribution');
    const ok = data.find((t) => t.type === 'box' && t.offsetgroup === 'ok');
    assertEq(ok.x.length, dist.groups.length, 'boxes of successful trials');
    dist.groups.forEach((g, i) => {
      const s = boxStats(g.ok);
      for (const k of ['q1', 'median', 'q3', 'lowerfence', 'upperfence']) near(ok[k][i], s[k], `${g.frontend}/${g.backend} ${k}`);
    });
    assert(data.some((t) => t.type === 'box' && t.offsetgroup === 'failed'), 'failed trials are drawn beside');
    assert(layout.yaxis.title.text.includes('total compute time'), 'axis title names the metric');
    const ecdf = await plotData('ecdf');
    const expected = ecdfFigure(dist).data;
    assertEq(ecdf.data.length, expected.length, 'ECDF curves');
    ecdf.data.forEach((t, i) => {
      assertEq(t.x.length, expected[i].x.length, `${t.name} steps`);
      near(t.y.at(-1), dist.groups[i].ok.n / dist.groups[i].trials, `${t.name} ends at its success fraction`);
    });
    await shot(page, artifacts, 'plots-distributions', '[data-testid=distributions]');
  });

  await suite.check('plots: the URL chooses metric, violin, log scale and the map kind filter', async () => {
    requests.length = 0;
    await openPage(page, base, `#/experiments/${id}?kind=maze&metric=backend_ms&dist=violin&scale=log`, 'experiment');
    await plotsDrawn();
    assert(requests.some((u) => u.includes('/distributions?') && u.includes('metric=backend_ms') && u.includes('map_kind=maze')), `distribution request: ${requests.join(' ')}`);
    assert(requests.some((u) => u.includes('/success-by-ecs?') && u.includes('map_kind=maze')), 'success-by-ecs follows the kind filter');
    const dist = (await api(base, `/api/experiments/${id}/distributions?metric=backend_ms&map_kind=maze`)).body;
    const { data, layout } = await plotData('distribution');
    assert(data.length && data.every((t) => t.type === 'violin'), 'violins');
    assertEq(layout.yaxis.type, 'log', 'y axis type');
    const okViolins = data.filter((t) => t.side === 'positive');
    assertEq(okViolins.length, dist.groups.filter((g) => g.ok.n).length, 'one violin per pair');
    assertEq(okViolins[0].y.length, dist.groups[0].ok.values.length, 'violin values');
    // The metric selector writes the URL, and the page follows it.
    const before = await loads();
    await page.selectOption('[data-testid=distribution-controls] select[name=metric]', 'duration_s');
    await page.waitForFunction(() => location.hash.includes('metric=duration_s'));
    await plotsDrawn(before + 1);
    await page.waitForSelector('[data-testid=distributions][data-metric=duration_s]');
    const after = await plotData('distribution');
    assert(after.layout.yaxis.title.text.includes('trajectory duration'), 'axis follows the metric');
  });

  await suite.check('plots: success against each ECS component with Wilson bands, per kind', async () => {
    await openPage(page, base, `#/experiments/${id}?component=density`, 'experiment');
    await plotsDrawn();
    const s = (await api(base, `/api/experiments/${id}/success-by-ecs`)).body;
    const { data, layout } = await plotData('success-ecs');
    const lines = data.filter((t) => t.mode === 'lines+markers');
    const kinds = s.kinds.length;
    assertEq(lines.length, kinds * 10, 'a curve per pair per kind');
    assert(layout.xaxis.title.text === 'density', 'x axis is the component');
    const comp = s.kinds[0].components.density;
    const first = comp.pairs[0];
    const rate = lines[0];
    const band = data[data.indexOf(rate) - 1]; // upper bounds out, lower bounds back
    assertEq(band.fill, 'toself', 'the band');
    const bins = first.trials.length;
    assert(first.trials.every((n) => n > 0), 'every bin has trials');
    first.trials.forEach((n, b) => {
      const w = wilson(first.successes[b], n);
      near(rate.y[b], w.rate, `bin ${b} rate`);
      near(band.y[b], w.upper, `bin ${b} upper`);
      near(band.y[2 * bins - 1 - b], w.lower, `bin ${b} lower`);
      near(rate.x[b], comp.x[b], `bin ${b} x`);
    });
    // Front-ends alone, from the same response: no new request.
    requests.length = 0;
    await page.check('[data-testid=success-ecs-controls] input[name=ecs-by][value=frontend]');
    await page.waitForFunction(() => location.hash.includes('by=frontend'));
    await page.waitForFunction(() => document.querySelector('[data-testid=success-ecs-plot]')?.data?.some((t) => t.name?.includes('(front-end)')));
    const fe = await plotData('success-ecs');
    assertEq(fe.data.filter((t) => t.mode === 'lines+markers').length, kinds * 5, 'a curve per front-end per kind');
    assert(!requests.some((u) => u.includes('/success-by-ecs')), 'switching series needs no request');
    await shot(page, artifacts, 'plots-success-ecs', '[data-testid=success-vs-ecs]');
  });

  await suite.check('plots: paired comparison shows the API\'s counts, tests and scatter', async () => {
    await openPage(page, base, `#/experiments/${id}?a=jps/gcopter&b=mpl/altro&pmetric=frontend_ms`, 'experiment');
    await plotsDrawn();
    const p = (await api(base, `/api/experiments/${id}/paired?a=jps/gcopter&b=mpl/altro&metric=frontend_ms`)).body;
    assert(p.problems > 0, 'common problems');
    const cells = await page.$$eval('[data-testid=paired-table] [data-key]', (els) => Object.fromEntries(els.map((e) => [e.dataset.key, e.dataset.value])));
    for (const k of ['both', 'a_only', 'b_only', 'neither']) assertEq(Number(cells[`success/${k}`]), p.success[k], `success ${k}`);
    for (const k of ['compared', 'a_better', 'ties', 'b_better']) assertEq(Number(cells[`metric/${k}`]), p[k], k);
    const model = pairedModel(p);
    assertEq(cells['metric/p'], model.metric.text, 'sign test p');
    assertEq(cells['success/p'], model.success.text, 'McNemar p');
    near(model.metric.p, signTest(p.a_better, p.b_better), 'sign test');
    near(model.success.p, mcnemarExact(p.success.a_only, p.success.b_only), 'McNemar');
    const { data } = await plotData('paired');
    const points = data.filter((t) => t.mode === 'markers').reduce((n, t) => n + t.x.length, 0);
    assertEq(points, p.points.a.length, 'scatter points');
    assert(data.some((t) => t.name === 'y = x'), 'the diagonal');
    const selected = await page.$eval('select[name=paired-a]', (s) => s.value);
    assertEq(selected, 'jps/gcopter', 'pair A from the URL');
    await shot(page, artifacts, 'plots-paired', '[data-testid=paired-comparison]');
  });

  await suite.check('plots: PNG, SVG and CSV exports named after the filters', async () => {
    await openPage(page, base, `#/experiments/${id}?kind=obstacle`, 'experiment');
    await plotsDrawn();
    const panel = page.locator('[data-testid=distribution]');
    const save = async (format) => {
      const [download] = await Promise.all([page.waitForEvent('download'), panel.locator(`button[data-export=${format}]`).click()]);
      return { name: download.suggestedFilename(), bytes: readFileSync(await download.path()) };
    };
    const csv = await save('csv');
    assertEq(csv.name, `experiment-${id}_box_metric-total_ms_kind-obstacle_scale-auto.csv`, 'CSV name');
    const dist = (await api(base, `/api/experiments/${id}/distributions?metric=total_ms&map_kind=obstacle`)).body;
    assertEq(csv.bytes.toString('utf8'), toCsv(boxRows(dist)), 'CSV = the drawn numbers');
    const png = await save('png');
    assertEq(png.name, `experiment-${id}_box_metric-total_ms_kind-obstacle_scale-auto.png`, 'PNG name');
    assertEq(png.bytes.subarray(0, 8).toString('hex'), '89504e470d0a1a0a', 'PNG signature');
    const svg = await save('svg');
    assert(svg.name.endsWith('_kind-obstacle_scale-auto.svg'), `SVG name ${svg.name}`);
    assert(svg.bytes.toString('utf8').includes('<svg'), 'SVG document');
    const [pairedCsv] = await Promise.all([page.waitForEvent('download'), page.locator('[data-testid=paired] button[data-export=csv]').click()]);
    assert(/_paired_a-[a-z]+-[a-z]+_b-[a-z]+-[a-z]+_metric-total_ms_kind-obstacle\.csv$/.test(pairedCsv.suggestedFilename()), `paired CSV ${pairedCsv.suggestedFilename()}`);
  });

  await suite.check('plots: the ECS page draws success against complexity for the chosen experiment', async () => {
    await openPage(page, base, `#/ecs?experiment=${id}&component=structure&by=frontend`, 'ecs');
    await page.waitForSelector('[data-testid=success-ecs][data-state=ready]', { timeout: 60_000 });
    const s = (await api(base, `/api/experiments/${id}/success-by-ecs`)).body;
    const { data, layout } = await plotData('success-ecs');
    assertEq(data.filter((t) => t.mode === 'lines+markers').length, s.kinds.length * 5, 'front-end curves');
    assertEq(layout.xaxis.title.text, 'structure', 'component from the URL');
    const comp = s.kinds[0].components.structure.frontends[0];
    const line = data.find((t) => t.mode === 'lines+markers');
    near(line.y[0], comp.successes[0] / comp.tasks[0], 'first bin rate');
    await shot(page, artifacts, 'plots-ecs-page');
  });

  await suite.check('plots: a running experiment\'s plots follow it to its last trial', async () => {
    // A small real experiment on the same server (twelve small mazes x two problems, JPS, GCOPTER), its page
    // opened while it is queued or running: the page refreshes its plots on progress and once
    // more when it ends, so they end with every trial.
    const spec = {
      name: 'plots-live', seed: 4, problems_per_map: 2, min_problem_distance: 4,
      maps: [{ kind: 'maze', count: 12, params: { size_x: 10, size_y: 6, size_z: 3 } }],
      frontends: ['jps'], backends: ['gcopter'], budget_iters: 100000,
    };
    const posted = await api(base, '/api/experiments', { method: 'POST', body: JSON.stringify(spec) });
    assertEq(posted.status, 202, 'submit status');
    const live = posted.body.id;
    await page.goto('about:blank');
    await page.goto(`${base}/#/experiments/${live}`, { waitUntil: 'commit' });
    const statusAtOpen = (await api(base, `/api/experiments/${live}`)).body.status;
    for (let i = 0; i < 600; i++) {
      const e = (await api(base, `/api/experiments/${live}`)).body;
      if (['done', 'failed', 'cancelled'].includes(e.status)) break;
      await new Promise((r) => setTimeout(r, 500));
    }
    const total = (await api(base, `/api/experiments/${live}/trials?limit=1`)).body.total;
    assertEq(total, 24, 'trials of the finished experiment');
    // The state to wait for: the distributions section drawn with every trial counted.
    await page.waitForSelector(`[data-testid=distributions][data-trials="${total}"]`, { timeout: 120_000 }).catch(async () => {
      const shown = await page.$eval('[data-testid=distributions]', (el) => el.dataset.trials);
      throw new Error(`the plots show ${shown} trials, the experiment has ${total} (it was ${statusAtOpen} when the page opened)`);
    });
    const dist = (await api(base, `/api/experiments/${live}/distributions`)).body;
    const { data } = await plotData('ecdf');
    assertEq(data.map((t) => t.name), dist.groups.map((g) => `JPS + GCOPTER (${g.successes}/${g.trials})`), 'ECDF legend counts');
    console.log(`     (the experiment was ${statusAtOpen} when its page opened; plot loads: ${await loads()})`);
  });

  await suite.check('plots: no page errors', async () => {
    assertEq(pageErrors, [], 'page errors');
  });
  await page.close();
}
