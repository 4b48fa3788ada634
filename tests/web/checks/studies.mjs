// Tuning studies in the dashboard (docs/tuning.md) against a real server whose real tuning child
// (scripts/tune.py, Optuna) ran a small seeded study of a pair (RRT*'s range and GCOPTER's rho in
// one joint space): the study page draws the optimisation history, the importances and the
// held-out comparison with the API's numbers; "use the best parameters" opens the experiment form
// filled with both planners' values and the experiment it submits carries them; the studies page
// lists the study, offers the chosen back-end's parameters and shows the server's refusal of a
// bad range.
import { join } from 'node:path';
import { assert, assertEq } from '../lib/harness.mjs';
import { openPage, shot } from '../lib/page.mjs';

const study = {
  name: 'e2e-range-rho',
  frontend: 'rrtstar',
  backend: 'gcopter',
  params: { range: { low: 0.1, high: 6, log: true }, 'gcopter.rho': { low: 1, high: 10000, log: true } },
  start: { range: 0.1, 'gcopter.rho': 1 },
  spec: {
    seed: 7,
    maps: [{ kind: 'maze', count: 2, params: { size_x: 10, size_y: 6, size_z: 3, p: 0.6 } }],
    problems_per_map: 1,
    min_problem_distance: 4,
    budget_iters: 200,
  },
  held_out: { seed: 21 },
  objective: { cost: 'duration_s' },
  n_trials: 5,
  seed: 3,
};

async function waitFinal(api, base, id, seconds = 900) {
  const deadline = Date.now() + seconds * 1000;
  for (;;) {
    const s = (await api(base, `/api/studies/${id}`)).body;
    if (['done', 'failed', 'cancelled'].includes(s.status) || Date.now() > deadline) return s;
    await new Promise((r) => setTimeout(r, 250));
  }
}

export async function studiesChecks({ suite, browser, artifacts, work, binary, api, startServer, servers }) {
  const server = await startServer({ binary, db: join(work, 'studies.db'), log: join(artifacts, 'studies-server.log') });
  servers.push(server);
  const base = server.url;
  const posted = await api(base, '/api/studies', { method: 'POST', body: JSON.stringify(study) });
  assertEq(posted.status, 202, 'study accepted');
  const id = posted.body.id;
  const done = await waitFinal(api, base, id);
  const page = await browser.context.newPage();
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(e.message));
  const plotData = (testid) => page.$eval(`[data-testid=${testid}-plot]`, (gd) => gd.data);

  const ran = await suite.check('studies: a seeded study finishes in the server', async () => {
    assertEq(done.status, 'done', `status (${done.error ?? ''})`);
    assertEq(done.history.length, study.n_trials, 'trials');
  });
  if (!ran) {
    suite.skip('studies: the study page draws the API\'s history, importances and held-out', 'the study did not finish');
    suite.skip('studies: use the best parameters fills the experiment form', 'the study did not finish');
  } else {
    await suite.check('studies: the study page draws the API\'s history, importances and held-out', async () => {
      await openPage(page, base, `#/studies/${id}`, 'study');
      await page.waitForSelector(`[data-testid=study-history][data-state=ready][data-trials="${study.n_trials}"]`, { timeout: 60_000 });
      const [objective, best] = await plotData('study-history');
      assertEq(objective.x, done.history.map((t) => t.number), 'history x: trial numbers');
      assertEq(objective.y, done.history.map((t) => t.value), 'history y: the objective per trial');
      assertEq(best.y, done.history.map((t) => t.best_value), 'best so far');
      assert(best.y.every((v, i) => i === 0 || v >= best.y[i - 1]), 'best so far never falls');
      const [bars] = await plotData('study-importances');
      assertEq(bars.y, Object.keys(done.importances), 'importance bars: the parameters');
      assertEq(bars.x, Object.values(done.importances), 'importance bars: the shares');
      await page.waitForSelector('[data-testid=study-heldout][data-state=ready]');
      const [held] = await plotData('study-heldout');
      assertEq(held.x, ['start', 'tuned'], 'held-out sets');
      assertEq(held.y, [done.held_out.start.rate, done.held_out.tuned.rate], 'held-out success rates');
      assertEq(held.error_y.array.map((v, i) => v + held.y[i]), [done.held_out.start.wilson95[1], done.held_out.tuned.wilson95[1]], 'upper Wilson bounds');
      const rows = await page.$$eval('[data-testid=study-trials] tbody tr', (trs) => trs.map((tr) => tr.dataset.trial));
      assertEq(rows.length, study.n_trials, 'trials table rows');
      await shot(page, artifacts, 'study-page');
      assertEq(pageErrors, [], 'page errors');
    });

    await suite.check('studies: use the best parameters fills the experiment form', async () => {
      await page.click('[data-action=use-best]');
      const extra = page.locator('[data-testid=study-experiment-form] textarea[name=extra]');
      await extra.waitFor();
      assertEq(JSON.parse(await extra.inputValue()), {
        frontend_params: { rrtstar: { range: done.best.params.range } },
        backend_params: { gcopter: { rho: done.best.params['gcopter.rho'] } },
      }, 'extra spec: each planner its own values');
      assert(await page.isChecked('[data-testid=study-experiment-form] input[name=frontend][value=rrtstar]'), 'rrtstar ticked');
      assert(await page.isChecked('[data-testid=study-experiment-form] input[name=backend][value=gcopter]'), 'gcopter ticked');
      await page.click('[data-testid=study-experiment-form] button[type=submit]');
      await page.waitForFunction(() => /^#\/experiments\/\d+/.test(location.hash), null, { timeout: 30_000 });
      const eid = Number((await page.evaluate(() => location.hash)).match(/experiments\/(\d+)/)[1]);
      const e = (await api(base, `/api/experiments/${eid}`)).body;
      assertEq(e.spec.frontend_params.rrtstar.range, done.best.params.range, 'the submitted experiment runs the best range');
      assertEq(e.spec.backend_params.gcopter.rho, done.best.params['gcopter.rho'], 'and the best rho');
      await api(base, `/api/experiments/${eid}/cancel`, { method: 'POST' });
    });
  }

  await suite.check('studies: the list shows the study and the form shows the server\'s refusal', async () => {
    await openPage(page, base, '#/studies', 'studies');
    await page.waitForSelector(`[data-testid=study-list] tr[data-study-id="${id}"] td.status[data-status=${done.status}]`);
    await page.selectOption('[data-testid=study-form] select[name=frontend]', 'rrtstar');
    assertEq(await page.locator('[data-testid=study-form] input[name="tune-gcopter.rho"]').count(), 0, 'no back-end parameters before one is chosen');
    await page.selectOption('[data-testid=study-form] select[name=backend]', 'gcopter');
    await page.waitForSelector('[data-testid=study-form] input[name="tune-gcopter.rho"]');
    await page.check('[data-testid=study-form] input[name=tune-range]');
    await page.fill('[data-testid=study-form] input[name=low-range]', '0.001');
    await page.click('[data-testid=study-form] button[type=submit]');
    const error = await page.waitForSelector('[data-testid=study-server-error]');
    const text = await error.textContent();
    assert(text.includes('leaves the declared range'), `server's message shown: ${text}`);
    assertEq((await api(base, '/api/studies')).body.studies.length, 1, 'nothing more stored');
  });
  await page.close();
}
