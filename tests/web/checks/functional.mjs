// The dashboard against a real server with a small real experiment: submit through the form,
// live progress to done, tables equal to the API's summary, one ECS point per map, WebGL
// viewer with the chosen trajectories, the server's error for a bad value, stored maps (kind db)
// picked in the form and from a map's page, "Which pair to fly here?" on a map's page equal to
// GET /api/recommend (empty database, ranked pairs, k selector, errors), the maps page (a point
// cloud uploaded through the file input, the server's 422 and 413 messages, a maze generated
// through its form, the stored list, newest first), servers with tokens (the 401 message and
// the header's token control; --private pages and live progress once it is set), cancel and
// delete.
import { execFileSync, spawn } from 'node:child_process';
import { randomBytes } from 'node:crypto';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { assert, assertEq } from '../lib/harness.mjs';
import { writeResultLines } from '../lib/fixture.mjs';
import { keyedCells, openPage, shot } from '../lib/page.mjs';
import { analysePng } from '../lib/pixels.mjs';
import {
  displayName, formatCm, formatJerk, formatMs, formatPercent, formatRpm3, formatSeconds,
} from '../../../web/js/format.js';
import { pairColour } from '../../../web/js/plots/palette.js';
import { formatSuccess, recommendationCaption, recommendationColumns } from '../../../web/js/tables/recommendation-table.js';

// A tiny maze experiment: two 10 m x 6 m x 3 m maps, JPS, both back-ends (4 trials).
const smallMaze = { size_x: 10, size_y: 6, size_z: 3 };

export async function functionalChecks({ suite, browser, artifacts, base, api, binary, work, db, startServer, servers }) {
  const page = await browser.context.newPage();
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(e.message));
  // Failed requests are logged by Chromium as console errors; the refused POST is one on
  // purpose, and responses are checked where they matter. Anything else logged is a bug.
  page.on('console', (m) => {
    if (m.type() === 'error' && !m.text().startsWith('Failed to load resource')) pageErrors.push(`console: ${m.text()}`);
  });
  const planners = (await api(base, '/api/planners')).body;
  const has = (list, name) => (list ?? []).some((p) => (p.name ?? p.kind) === name);
  const backends = ['gcopter', 'altro'].filter((b) => has(planners.backends, b));
  let experimentId = null;

  // Fill the submission form for the small maze experiment (the form is built from
  // /api/planners, so the parameter inputs are named after the generator's ParamSpecs).
  async function fillForm(name) {
    const form = page.locator('#submit-form');
    await form.locator('input[name=name]').fill(name);
    await form.locator('input[name=seed]').fill('3');
    await form.locator('input[name=problemsPerMap]').fill('1');
    const set = form.locator('[data-mapset="0"]');
    await set.locator('select[name=kind]').selectOption('maze');
    await set.locator('input[name=count]').fill('2');
    for (const [key, value] of Object.entries(smallMaze)) {
      await set.locator(`input[name="param-${key}-lo"]`).fill(String(value));
    }
    for (const fe of planners.frontends) {
      await form.locator(`input[name=frontend][value="${fe.name}"]`).setChecked(fe.name === 'jps');
    }
    for (const be of planners.backends) {
      await form.locator(`input[name=backend][value="${be.name}"]`).setChecked(backends.includes(be.name));
    }
    await form.locator('input[name=budget]').fill('200');
  }

  // Before any experiment: the database has no trials, so nothing can be ranked.
  await recommendationEmptyCheck({ suite, page, base, api, artifacts });

  await suite.check('experiments page: list and a form built from /api/planners', async () => {
    await openPage(page, base, '#/experiments', 'experiments');
    await page.waitForSelector('#submit-form');
    for (const fe of planners.frontends) await page.waitForSelector(`input[name=frontend][value="${fe.name}"]`);
    for (const be of planners.backends) await page.waitForSelector(`input[name=backend][value="${be.name}"]`);
    for (const p of planners.generators.find((g) => g.kind === 'maze').params) {
      if (!p.choices?.length) await page.waitForSelector(`[data-mapset="0"] input[name="param-${p.name}-lo"]`);
    }
    await shot(page, artifacts, 'experiments-empty');
  });

  await suite.check('form: a bad count is caught before sending', async () => {
    await fillForm('e2e-invalid');
    const requests = [];
    const onRequest = (r) => { if (r.url().endsWith('/api/experiments') && r.method() === 'POST') requests.push(r); };
    page.on('request', onRequest);
    await page.locator('[data-mapset="0"] input[name=count]').fill('0');
    await page.locator('#submit-form button[type=submit]').click();
    await page.waitForSelector('[data-testid=form-errors] li[data-field="maps[0].count"]');
    await page.waitForTimeout(300);
    page.off('request', onRequest);
    assertEq(requests.length, 0, 'POSTs sent for an invalid form');
    await page.locator('[data-mapset="0"] input[name=count]').fill('2');
  });

  await suite.check('form: a value refused by the server shows the server\'s message', async () => {
    await fillForm('e2e-refused');
    await page.locator('#submit-form details summary').click();
    await page.locator('#submit-form textarea[name=extra]').fill('{"bogus_key": 1}');
    const [request] = await Promise.all([
      page.waitForRequest((r) => r.url().endsWith('/api/experiments') && r.method() === 'POST'),
      page.locator('#submit-form button[type=submit]').click(),
    ]);
    const shown = await page.locator('[data-testid=server-error]').textContent({ timeout: 20_000 });
    // The same body straight to the API: the page must show exactly the server's message.
    const direct = await api(base, '/api/experiments', { method: 'POST', body: request.postData() });
    assert(direct.status >= 400 && direct.status < 500, `server accepted a spec with bogus_key (${direct.status})`);
    const message = direct.body?.error?.message;
    assert(message && shown.includes(message), `page shows "${shown}", server says "${message}"`);
    assert(/bogus_key/.test(message), `server message does not name the key: ${message}`);
    await shot(page, artifacts, 'experiments-server-error');
    await page.locator('#submit-form textarea[name=extra]').fill('');
  });

  await suite.check('submit through the form; progress reaches done live, without reloading', async () => {
    await page.evaluate(() => { window.__e2eNoReload = true; });
    await fillForm('e2e-smoke');
    await page.locator('#submit-form button[type=submit]').click();
    await page.waitForFunction(() => /#\d+/.test(document.querySelector('[data-testid=form-status]')?.textContent ?? ''), null, { timeout: 20_000 });
    const status = await page.locator('[data-testid=form-status]').textContent();
    experimentId = Number(/#(\d+)/.exec(status)?.[1]);
    assert(Number.isInteger(experimentId), `no experiment id in "${status}"`);
    const row = `tr[data-experiment-id="${experimentId}"]`;
    await page.waitForSelector(row, { timeout: 20_000 });
    await page.waitForSelector(`${row} td.status[data-status=done]`, { timeout: 240_000 });
    const { done, total } = await page.$eval(`${row} td.progress`, (td) => ({ done: Number(td.dataset.done), total: Number(td.dataset.total) }));
    assert(await page.evaluate(() => window.__e2eNoReload === true), 'the page reloaded');
    const e = (await api(base, `/api/experiments/${experimentId}`)).body;
    assertEq(e.status, 'done', 'API status');
    assertEq({ done, total }, e.progress, 'progress in the row vs the API');
    assertEq(total, 2 * 1 * 1 * backends.length, 'trial count');
    await shot(page, artifacts, 'experiments-done');
  });

  if (!experimentId) {
    suite.skip('experiment page tables', 'no experiment ran');
  } else {
    await experimentPageChecks({ suite, page, base, api, artifacts, experimentId });
    await ecsChecks({ suite, page, base, api, artifacts, experimentId });
    await viewerChecks({ suite, page, base, api, artifacts, experimentId });
    await recommendationChecks({ suite, page, base, api, artifacts, experimentId });
  }

  await storedMapChecks({ suite, page, base, api, artifacts, fillForm, backends, binary, work, db });
  await mapsPageChecks({ suite, page, base, api, artifacts, binary, work, startServer, servers });
  await tokenChecks({ suite, page, api, artifacts, fillForm, binary, work, startServer, servers, pageErrors });

  // The list patches its rows in place (keyed by id), so a running experiment's Cancel stays the
  // same element while progress streams in: ten running experiments in a row, each cancelled by
  // a click, with a busy loop eating a core beside the browser and the server. Then the last
  // one is deleted through the list.
  await suite.check('cancel a running experiment from the list, ten times in a row under CPU load', async () => {
    const spec = (i) => ({
      name: `e2e-cancel-${i}`, seed: 5 + i, maps: [{ kind: 'maze', count: 200, params: smallMaze }], problems_per_map: 2,
      frontends: ['jps'], backends, budget_ms: 200,
    });
    const busy = spawn(process.execPath, ['-e', 'for (;;) {}'], { stdio: 'ignore' });
    let id = null;
    try {
      await openPage(page, base, '#/experiments', 'experiments');
      for (let i = 1; i <= 10; i++) {
        const posted = await api(base, '/api/experiments', { method: 'POST', body: JSON.stringify(spec(i)) });
        assertEq(posted.status, 202, `submit status (${i})`);
        id = posted.body.id;
        const row = `tr[data-experiment-id="${id}"]`;
        await page.waitForSelector(`${row} td.status[data-status=running]`, { timeout: 60_000 });
        const before = await page.locator(`${row} button[data-action=cancel]`).elementHandle();
        await page.locator(`${row} button[data-action=cancel]`).click({ timeout: 15_000 });
        await page.waitForSelector(`${row} td.status[data-status=cancelled]`, { timeout: 30_000 });
        assertEq((await api(base, `/api/experiments/${id}`)).body.status, 'cancelled', `API status after cancel ${i}`);
        // The button clicked was the one first drawn: the row was patched, not rebuilt.
        assert(await before.evaluate((b) => !b.isConnected), `cancel ${i}: the Cancel button is gone once cancelled`);
        if (i < 10) assertEq((await api(base, `/api/experiments/${id}`, { method: 'DELETE' })).status, 204, `delete ${i}`);
      }
    } finally {
      busy.kill('SIGKILL');
    }
    const row = `tr[data-experiment-id="${id}"]`;
    await page.locator(`${row} button[data-action=delete]`).click();
    await page.locator(`${row} button[data-action=confirm-delete]`).click();
    await page.waitForSelector(row, { state: 'detached', timeout: 20_000 });
    assertEq((await api(base, `/api/experiments/${id}`)).status, 404, 'API status of the deleted experiment');
  });

  // Progress patches the row: the same <tr> and Cancel element before and after an event.
  await suite.check('the list keeps its row elements while progress arrives', async () => {
    const posted = await api(base, '/api/experiments', {
      method: 'POST',
      body: JSON.stringify({ name: 'e2e-in-place', seed: 9, maps: [{ kind: 'maze', count: 100, params: smallMaze }], frontends: ['jps'], backends, budget_ms: 200 }),
    });
    const id = posted.body.id;
    await openPage(page, base, '#/experiments', 'experiments');
    const row = `tr[data-experiment-id="${id}"]`;
    await page.waitForSelector(`${row} td.status[data-status=running]`, { timeout: 60_000 });
    const marked = await page.$eval(row, (tr) => {
      tr.dataset.mark = 'first';
      tr.querySelector('button[data-action=cancel]').dataset.mark = 'first';
      return Number(tr.querySelector('td.progress').dataset.done);
    });
    // Wait for the progress shown to move (a state, not a time).
    await page.waitForFunction(({ row, marked }) => {
      const cell = document.querySelector(`${row} td.progress`);
      return cell && Number(cell.dataset.done) > marked;
    }, { row, marked }, { timeout: 60_000 });
    assertEq(await page.$eval(row, (tr) => [tr.dataset.mark, tr.querySelector('button[data-action=cancel]')?.dataset.mark]),
      ['first', 'first'], 'row and Cancel button after progress');
    await api(base, `/api/experiments/${id}/cancel`, { method: 'POST' });
    await api(base, `/api/experiments/${id}`, { method: 'DELETE' });
  });

  await suite.check('no uncaught errors in the pages', async () => {
    assertEq(pageErrors, [], 'page errors');
  });
  await page.close();
}

// Stored maps (kind db): a small maze generated through the API is picked in the form's list
// and run on with an iteration budget (a few trials, seconds); its trials must link to that
// row. Then the map page's link, and a map imported from result lines (no voxels) that cannot
// be picked.
async function storedMapChecks({ suite, page, base, api, artifacts, fillForm, backends, binary, work, db }) {
  const posted = await api(base, '/api/maps', {
    method: 'POST', body: JSON.stringify({ kind: 'maze', seed: 11, params: smallMaze, resolution: 0.1, name: 'e2e-stored' }),
  });
  const stored = posted.body;
  const set = page.locator('#submit-form [data-mapset="0"]');
  const posts = [];
  page.on('request', (r) => { if (r.url().endsWith('/api/experiments') && r.method() === 'POST') posts.push(r); });

  // The first map set as "stored maps", its list loaded; budget in iterations.
  async function storedForm(name) {
    await openPage(page, base, '#/experiments', 'experiments');
    await page.waitForSelector('#submit-form');
    await fillForm(name);
    await set.locator('select[name=kind]').selectOption('db');
    await page.waitForSelector('#submit-form [data-mapset="0"][data-kind=db] [data-testid=stored-maps] :is(table, .empty)');
    await page.locator('#submit-form select[name=budgetMode]').selectOption('iters');
    await page.locator('#submit-form input[name=budget]').fill('20000');
  }
  // The list row of a map, paging on when it is not on the first page.
  async function storedRow(id) {
    const row = set.locator(`[data-testid=stored-maps] tr[data-map-id="${id}"]`);
    for (let i = 0; i < 100 && !(await row.count()); i++) {
      const next = set.locator('button[data-action=next]');
      assert(!(await next.isDisabled()), `map ${id} is not in the stored list`);
      const before = await set.locator('.pager').textContent();
      await next.click();
      await page.waitForFunction((t) => document.querySelector('#submit-form [data-mapset="0"] .pager')?.textContent !== t, before);
    }
    return row;
  }

  await suite.check('form: stored maps — none chosen is caught before sending, an unknown id shows the server\'s message', async () => {
    assertEq(posted.status, 201, `POST /api/maps (${JSON.stringify(posted.body)})`);
    await storedForm('e2e-stored-invalid');
    const sent = posts.length;
    await page.locator('#submit-form button[type=submit]').click();
    await page.waitForSelector('[data-testid=form-errors] li[data-field="maps[0].ids"]');
    await page.waitForTimeout(300);
    assertEq(posts.length, sent, 'POSTs sent with no stored map chosen');
    await set.locator('input[name=stored-ids]').fill('999999');
    await set.locator('button[data-action=add-ids]').click();
    await set.locator('[data-testid=selected-maps] .chip.fail[data-map-id="999999"]').waitFor({ timeout: 10_000 });
    const [request] = await Promise.all([
      page.waitForRequest((r) => r.url().endsWith('/api/experiments') && r.method() === 'POST'),
      page.locator('#submit-form button[type=submit]').click(),
    ]);
    assertEq(request.postDataJSON().maps, [{ kind: 'db', ids: [999999] }], 'maps sent');
    const shown = await page.locator('[data-testid=server-error]').textContent({ timeout: 20_000 });
    const direct = await api(base, '/api/experiments', { method: 'POST', body: request.postData() });
    assertEq(direct.status, 422, 'status of a spec with an unknown map id');
    const message = direct.body?.error?.message;
    assert(message && shown.includes(message) && /999999/.test(message), `page shows "${shown}", server says "${message}"`);
  });

  await suite.check('form: a stored map ticked in the list runs, and its trials link to that map', async () => {
    await storedForm('e2e-stored');
    await set.locator('select[name=stored-kind]').selectOption('maze');
    // Newest first: the maze generated for this check heads the first page of mazes.
    await page.waitForFunction((id) => document.querySelector('#submit-form [data-mapset="0"] [data-testid=stored-maps] tbody tr')?.dataset.mapId === String(id),
      stored.id, { timeout: 10_000 });
    const row = await storedRow(stored.id);
    await row.locator('input[name=stored-map]').check();
    await set.locator('[data-testid=selected-maps] .chip[data-map-id="' + stored.id + '"]').waitFor();
    assertEq(await page.locator('[data-testid=trial-count]').textContent(), `${backends.length} ${backends.length === 1 ? 'trial' : 'trials'}`, 'trial count before sending');
    const mapsBefore = (await api(base, '/api/maps?limit=1')).body.total;
    const [request] = await Promise.all([
      page.waitForRequest((r) => r.url().endsWith('/api/experiments') && r.method() === 'POST'),
      page.locator('#submit-form button[type=submit]').click(),
    ]);
    assertEq(request.postDataJSON().maps, [{ kind: 'db', ids: [stored.id] }], 'maps sent');
    await page.waitForFunction(() => /#\d+/.test(document.querySelector('[data-testid=form-status]')?.textContent ?? ''), null, { timeout: 20_000 });
    const id = Number(/#(\d+)/.exec(await page.locator('[data-testid=form-status]').textContent())[1]);
    await page.waitForSelector(`tr[data-experiment-id="${id}"] td.status[data-status=done]`, { timeout: 120_000 });
    const { trials, total } = (await api(base, `/api/experiments/${id}/trials?limit=100`)).body;
    assertEq(total, backends.length, 'trials');
    assertEq(trials.map((t) => [t.map_id, t.map_uid]), trials.map(() => [stored.id, stored.uid]), 'map of each trial');
    assertEq((await api(base, '/api/maps?limit=1')).body.total, mapsBefore, 'maps after the run (linked, not copied)');
    await shot(page, artifacts, 'experiments-stored');
  });

  await suite.check('map page: "Run an experiment on this map" opens the form with that map chosen', async () => {
    await openPage(page, base, `#/maps/${stored.id}`, 'map');
    await page.locator('[data-testid=run-on-map]').click();
    await page.waitForFunction((h) => location.hash === h, `#/experiments?map=${stored.id}`, { timeout: 10_000 });
    await page.waitForSelector('#submit-form [data-mapset="0"][data-kind=db] [data-testid=stored-maps] table');
    assertEq(await set.locator('select[name=kind]').inputValue(), 'db', 'map set kind');
    assertEq(await set.locator('[data-testid=selected-maps] .chip').evaluateAll((els) => els.map((e) => Number(e.dataset.mapId))), [stored.id], 'chosen maps');
    await set.locator(`.chip[data-map-id="${stored.id}"]`).filter({ hasText: 'e2e-stored' }).waitFor({ timeout: 10_000 });
    // The form's default planners: the first front-end and back-end, one problem.
    assertEq(await page.locator('[data-testid=trial-count]').textContent(), '1 trial', 'trial count of the pre-filled form');
    await shot(page, artifacts, 'experiments-from-map');
  });

  await suite.check('stored maps without voxels (imported result lines) cannot be picked or run from their page', async () => {
    const lines = join(work, 'e2e-imported.jsonl');
    await writeResultLines(lines, { maps: 1, name: 'e2e-imported' });
    execFileSync(binary, ['import', lines, '--db', db], { stdio: 'pipe' });
    const { maps } = (await api(base, '/api/maps?kind=maze&limit=10000')).body;
    const bare = maps.find((m) => m.has_voxels === false);
    assert(bare, 'the imported map is not listed');
    await openPage(page, base, `#/maps/${bare.id}`, 'map');
    await page.waitForSelector('[data-testid=no-run]');
    assertEq(await page.locator('[data-testid=run-on-map]').count(), 0, 'run links on a map without voxels');
    await storedForm('e2e-stored-bare');
    await set.locator('select[name=stored-kind]').selectOption('maze');
    const row = await storedRow(bare.id);
    assert(await row.locator('input[name=stored-map]').isDisabled(), 'a map without voxels can be ticked');
  });
}

// A small scan as an XYZ file (one "x y z" line per point): a floor of 4 m x 3 m and a wall
// across it at x = 2 m, 1.5 m high, with a 1 m gap; about 1,600 points, 30 kB.
function smallCloud() {
  const lines = [];
  for (let x = 0.05; x < 4; x += 0.1) for (let y = 0.05; y < 3; y += 0.1) lines.push(`${x.toFixed(2)} ${y.toFixed(2)} 0.05`);
  for (let y = 0.05; y < 2; y += 0.1) for (let z = 0.05; z < 1.5; z += 0.1) lines.push(`2.05 ${y.toFixed(2)} ${z.toFixed(2)}`);
  return Buffer.from(lines.join('\n') + '\n');
}

// The maps page: a point cloud uploaded through the file input lands on its map page as a
// "real" map with its name; a cloud the server cannot read, or one above its body limit, shows
// the server's message and keeps the form; a bad crop is caught before sending; a maze
// generated through the form opens its page; the list is GET /api/maps a page at a time.
async function mapsPageChecks({ suite, page, base, api, artifacts, binary, work, startServer, servers }) {
  const upload = page.locator('#upload-form');
  const uploads = [];
  const onRequest = (r) => { if (r.url().includes('/api/maps/upload') && r.method() === 'POST') uploads.push(r); };
  page.on('request', onRequest);
  let uploaded = null;
  // The map page after a form sent us there: the URL is the new map's, and its page drew.
  async function landedOnMap() {
    await page.waitForFunction(() => /^#\/maps\/\d+$/.test(location.hash), null, { timeout: 60_000 });
    await page.waitForFunction(() => document.body.dataset.drawn === 'map', null, { timeout: 60_000 });
    return Number(/^#\/maps\/(\d+)$/.exec(await page.evaluate(() => location.hash))[1]);
  }
  // The same bytes and query straight to the API, to compare the page's message with. (The
  // page sends the File itself, whose bytes the browser streams and Playwright does not see.)
  const direct = (r, bytes) => fetch(r.url(), { method: 'POST', body: bytes, headers: { 'content-type': 'application/octet-stream' } })
    .then(async (res) => ({ status: res.status, body: await res.json() }));

  await suite.check('maps page: a point cloud uploaded through the file input opens its map page', async () => {
    await openPage(page, base, '#/maps', 'maps');
    assert(await page.locator('header nav a[data-nav=maps].active').count() === 1, 'Maps is not the active navigation entry');
    const cloud = smallCloud();
    await upload.locator('input[name=file]').setInputFiles({ name: 'e2e-lab.xyz', mimeType: 'text/plain', buffer: cloud });
    assertEq(await upload.locator('select[name=format] option[value=""]').textContent(), 'from the file name (xyz)', 'format read off the name');
    await upload.locator('input[name=crop]').fill('0,0,0,4,3,2');
    await upload.locator('input[name=name]').fill('e2e-lab');
    const [request] = await Promise.all([
      page.waitForRequest((r) => r.url().includes('/api/maps/upload') && r.method() === 'POST'),
      upload.locator('button[type=submit]').click(),
    ]);
    // The file's bytes are the body (no multipart: the server counts the cloud's points below),
    // the options the query.
    assertEq(request.headers()['content-type'], 'application/octet-stream', 'content type');
    assertEq(Object.fromEntries(new URL(request.url()).searchParams), { format: 'xyz', resolution: '0.1', crop: '0,0,0,4,3,2', name: 'e2e-lab' }, 'query');
    const id = await landedOnMap();
    const { maps } = (await api(base, '/api/maps?kind=real&limit=10000')).body;
    uploaded = maps.find((m) => m.id === id);
    assert(uploaded, `map ${id} is not in GET /api/maps?kind=real`);
    assertEq([uploaded.kind, uploaded.name, uploaded.has_voxels], ['real', 'e2e-lab', true], 'kind, name, voxels of the upload');
    assertEq(uploaded.params?.points, cloud.toString().trim().split('\n').length, 'points the server read');
    await page.waitForSelector('[data-testid=viewer][data-ready="1"]');
    const voxels = await page.locator('[data-testid=voxel-count]').textContent();
    assert(/^\d+ occupied voxels/.test(voxels) && !voxels.startsWith('0 '), `voxel count: ${voxels}`);
    await page.locator('[data-testid=run-on-map]').waitFor();
    await page.locator('[data-testid=recommendation]').waitFor();
    await shot(page, artifacts, 'maps-uploaded');
  });

  await suite.check('maps page: a real-map set of the uploaded scan is submitted as crops of it', async () => {
    assert(uploaded, 'the upload check did not store a map');
    await openPage(page, base, '#/maps', 'maps');
    const form = page.locator('#real-set-form');
    await form.waitFor({ timeout: 20_000 });
    // Mistakes are listed and nothing is sent.
    await form.locator('input[name=size]').fill('1,1');
    await form.locator('button[type=submit]').click();
    await page.waitForSelector('[data-testid=real-set-errors] li[data-field=source]');
    assertEq(await page.locator('[data-testid=real-set-errors] li[data-field=size]').count(), 1, 'size error');
    await form.locator('input[name=source]').fill(String(uploaded.id));
    await form.locator('input[name=count]').fill('1');
    await form.locator('input[name=size]').fill('1,1,1');
    await form.locator('input[name=minDensity]').fill('0');
    const [response] = await Promise.all([
      page.waitForResponse((r) => r.url().endsWith('/api/experiments') && r.request().method() === 'POST'),
      form.locator('button[type=submit]').click(),
    ]);
    assertEq(response.status(), 202, 'submit status');
    const { id } = await response.json();
    await page.waitForFunction((n) => location.hash.startsWith(`#/experiments/${n}`), id, { timeout: 20_000 });
    const experiment = (await api(base, `/api/experiments/${id}`)).body;
    const set = experiment.spec.maps[0];
    assertEq(set.kind, 'real', 'map set kind');
    assertEq(set.source, uploaded.id, 'crops of the uploaded scan');
    assertEq(JSON.stringify(set.size), '[1,1,1]', 'crop size');
  });

  await suite.check('maps page: a bad crop is caught before sending', async () => {
    await openPage(page, base, '#/maps', 'maps');
    await upload.locator('input[name=file]').setInputFiles({ name: 'e2e-lab.xyz', mimeType: 'text/plain', buffer: smallCloud() });
    await upload.locator('input[name=crop]').fill('0,0,0,4,3');
    const sent = uploads.length;
    await upload.locator('button[type=submit]').click();
    await page.waitForSelector('[data-testid=upload-errors] li[data-field=crop]');
    await page.waitForTimeout(300);
    assertEq(uploads.length, sent, 'uploads sent with a bad crop');
  });

  await suite.check('maps page: a cloud the server cannot read shows its 422 message and keeps the form', async () => {
    await openPage(page, base, '#/maps', 'maps');
    const junk = Buffer.from('this is not a point cloud at all\n');
    await upload.locator('input[name=file]').setInputFiles({ name: 'junk.pcd', mimeType: 'application/octet-stream', buffer: junk });
    await upload.locator('input[name=resolution]').fill('0.2');
    await upload.locator('input[name=name]').fill('e2e-junk');
    const [request] = await Promise.all([
      page.waitForRequest((r) => r.url().includes('/api/maps/upload') && r.method() === 'POST'),
      upload.locator('button[type=submit]').click(),
    ]);
    const shown = await page.locator('[data-testid=upload-error]').textContent({ timeout: 20_000 });
    const answer = await direct(request, junk);
    assertEq(answer.status, 422, 'status of a garbage cloud');
    const message = answer.body?.error?.message;
    assert(message && shown.includes(message), `page shows "${shown}", server says "${message}"`);
    assertEq(await page.evaluate(() => location.hash), '#/maps', 'URL after a refused upload');
    assertEq([await upload.locator('input[name=resolution]').inputValue(), await upload.locator('input[name=name]').inputValue(),
      await upload.locator('input[name=file]').evaluate((el) => el.files[0]?.name)], ['0.2', 'e2e-junk', 'junk.pcd'], 'form after a refused upload');
    const { maps } = (await api(base, '/api/maps?limit=10000')).body;
    assert(!maps.some((m) => m.name === 'e2e-junk'), 'a refused cloud was stored');
    await shot(page, artifacts, 'maps-refused');
  });

  await suite.check('maps page: a cloud above the server\'s body limit shows its 413 message', async () => {
    const small = await startServer({ binary, db: join(work, 'e2e-small-body.db'), log: join(artifacts, 'e2e-small-body-server.log'), extraArgs: ['--max-body-mb', '1'] });
    servers.push(small);
    try {
      await openPage(page, small.url, '#/maps', 'maps');
      const big = Buffer.alloc(1_500_000, '1 2 3\n');
      await upload.locator('input[name=file]').setInputFiles({ name: 'big.xyz', mimeType: 'text/plain', buffer: big });
      const [request] = await Promise.all([
        page.waitForRequest((r) => r.url().includes('/api/maps/upload') && r.method() === 'POST'),
        upload.locator('button[type=submit]').click(),
      ]);
      const shown = await page.locator('[data-testid=upload-error]').textContent({ timeout: 30_000 });
      const answer = await direct(request, big);
      assertEq(answer.status, 413, 'status of an oversized cloud');
      const message = answer.body?.error?.message;
      assert(message && shown.includes(message), `page shows "${shown}", server says "${message}"`);
    } finally {
      await small.stop();
    }
  });

  await suite.check('maps page: a maze generated through the form opens its map page', async () => {
    await openPage(page, base, '#/maps', 'maps');
    const form = page.locator('#generate-form');
    await form.locator('select[name=kind]').selectOption('maze');
    await form.locator('input[name=seed]').fill('21');
    for (const [key, value] of Object.entries(smallMaze)) await form.locator(`input[name="param-${key}"]`).fill(String(value));
    await form.locator('input[name=name]').fill('e2e-generated');
    const [request] = await Promise.all([
      page.waitForRequest((r) => r.url().endsWith('/api/maps') && r.method() === 'POST'),
      form.locator('button[type=submit]').click(),
    ]);
    assertEq(request.postDataJSON(), { kind: 'maze', seed: 21, params: smallMaze, resolution: 0.1, name: 'e2e-generated' }, 'body sent');
    const id = await landedOnMap();
    const m = (await api(base, `/api/maps/${id}`)).body;
    assertEq([m.kind, m.seed, m.name, m.has_voxels], ['maze', 21, 'e2e-generated', true], 'the generated map');
    for (const [key, value] of Object.entries(smallMaze)) assertEq(m.params[key], value, `param ${key}`);
    await page.waitForSelector('[data-testid=viewer][data-ready="1"]');
  });

  await suite.check('maps page: the stored list is GET /api/maps a page at a time, newest first, filtered by kind, linking to each map', async () => {
    await openPage(page, base, '#/maps', 'maps');
    const list = '[data-testid=maps-list]';
    const rowIds = () => page.$$eval(`${list} tbody tr`, (trs) => trs.map((tr) => Number(tr.dataset.mapId)));
    const all = (await api(base, '/api/maps?limit=25&offset=0&order=newest')).body;
    assertEq(await rowIds(), all.maps.map((m) => m.id), 'rows of the first page');
    // Newest first: the maze generated just above heads the list, whatever the database holds.
    const newest = Math.max(...(await api(base, '/api/maps?limit=10000')).body.maps.map((m) => m.id));
    assertEq((await rowIds())[0], newest, 'first row (the newest map)');
    const pager = await page.locator('.panel .pager').textContent();
    assert(pager.includes(`of ${all.total}`), `pager: ${pager}`);
    await page.locator('select[name=maps-kind]').selectOption('real');
    await page.waitForFunction(() => location.hash === '#/maps?kind=real');
    await page.waitForSelector(`${list}[data-kind=real]`);
    const real = (await api(base, '/api/maps?kind=real&limit=25&offset=0&order=newest')).body;
    assertEq(await rowIds(), real.maps.map((m) => m.id), 'rows of the real maps');
    assert(uploaded, 'no uploaded map to find (see the upload check)');
    const row = page.locator(`${list} tr[data-map-id="${uploaded.id}"]`);
    assertEq(await row.locator('.stored-name').textContent(), 'e2e-lab', 'name in the row');
    await shot(page, artifacts, 'maps-list');
    await row.locator('a').first().click();
    await page.waitForFunction((h) => location.hash === h, `#/maps/${uploaded.id}`);
  });

  page.off('request', onRequest);
}

// Servers run with --token-file (docs/server.md, "Security"): a second server whose writes need
// the token, then a third with --private whose reads need it too. The token is typed into the
// header's control; it must reach the server as `Authorization: Bearer` (and `?token=` on the
// event stream) and never the URL.
async function tokenChecks({ suite, page, api, artifacts, fillForm, binary, work, startServer, servers, pageErrors }) {
  const secret = `e2e-${randomBytes(12).toString('hex')}`;
  const tokenFile = join(work, 'e2e-tokens');
  writeFileSync(tokenFile, `# e2e tokens\n${secret}\n`);
  const bearer = { authorization: `Bearer ${secret}` };
  const control = page.locator('[data-testid=token-control]');
  const controlState = () => control.evaluate((el) => el.dataset.state);
  const postOf = (path) => (r) => new URL(r.url()).pathname === path && r.method() === 'POST';
  async function setTokenInControl(value) {
    if (await page.locator('[data-testid=token-form]').isHidden()) await page.locator('[data-testid=token-button]').click();
    await page.locator('[data-testid=token-form] input[name=token]').fill(value);
    await page.locator('[data-testid=token-form] button[data-action=save-token]').click();
  }
  async function noTokenInUrl() {
    assert(!page.url().includes(secret), `the token is in the URL: ${page.url()}`);
    assert(!(await page.evaluate(() => location.href)).includes(secret), 'the token is in the page\'s URL');
  }

  const guarded = await startServer({ binary, db: join(work, 'e2e-token.db'), log: join(artifacts, 'e2e-token-server.log'), extraArgs: ['--token-file', tokenFile] });
  servers.push(guarded);
  const notice = page.locator('#submit-form [data-testid=token-needed]');
  try {
    await suite.check('token: without a token a submission shows that the server needs one, and the form is kept', async () => {
      await openPage(page, guarded.url, '#/experiments', 'experiments');
      await page.waitForSelector('#submit-form');
      assertEq(await controlState(), 'none', 'token control before any request');
      await fillForm('e2e-token');
      const [request] = await Promise.all([
        page.waitForRequest(postOf('/api/experiments')),
        page.locator('#submit-form button[type=submit]').click(),
      ]);
      assertEq(request.headers().authorization, undefined, 'Authorization header without a token');
      const shown = await notice.textContent({ timeout: 20_000 });
      const direct = await api(guarded.url, '/api/experiments', { method: 'POST', body: request.postData() });
      assertEq(direct.status, 401, 'status of a submission without a token');
      const message = direct.body?.error?.message;
      assert(message && shown.includes(message) && /needs an access token/.test(shown), `page shows "${shown}", server says "${message}"`);
      assertEq(await controlState(), 'needed', 'token control after the 401');
      assertEq(await page.locator('#submit-form input[name=name]').inputValue(), 'e2e-token', 'name after the 401');
      await shot(page, artifacts, 'token-needed');
    });

    await suite.check('token: set through the control the notice offers, the same submission succeeds; the token stays out of the URL', async () => {
      await notice.locator('button[data-action=open-token]').click();
      await page.locator('[data-testid=token-form] input[name=token]').waitFor();
      assert(await page.locator('[data-testid=token-form] input[name=token]').evaluate((el) => el === document.activeElement), 'the token input is not focused');
      await shot(page, artifacts, 'token-control');
      await setTokenInControl(secret);
      assertEq(await controlState(), 'set', 'token control after saving');
      assertEq(await page.evaluate(() => localStorage.getItem('mpbench.token')), secret, 'stored token');
      assertEq(await page.locator('#submit-form input[name=name]').inputValue(), 'e2e-token', 'name after setting the token');
      const [request] = await Promise.all([
        page.waitForRequest(postOf('/api/experiments')),
        page.locator('#submit-form button[type=submit]').click(),
      ]);
      assertEq(request.headers().authorization, `Bearer ${secret}`, 'Authorization header');
      await page.waitForFunction(() => /#\d+/.test(document.querySelector('[data-testid=form-status]')?.textContent ?? ''), null, { timeout: 20_000 });
      const id = Number(/#(\d+)/.exec(await page.locator('[data-testid=form-status]').textContent())[1]);
      const e = await api(guarded.url, `/api/experiments/${id}`);
      assertEq([e.status, e.body?.name], [200, 'e2e-token'], 'the submitted experiment');
      await noTokenInUrl();
      // A reload keeps the token (localStorage), and writes from the maps page carry it too.
      await openPage(page, guarded.url, '#/maps', 'maps');
      assertEq(await controlState(), 'set', 'token control after a reload');
      const form = page.locator('#generate-form');
      await form.waitFor();
      await form.locator('select[name=kind]').selectOption('maze');
      for (const [key, value] of Object.entries(smallMaze)) await form.locator(`input[name="param-${key}"]`).fill(String(value));
      const [generate] = await Promise.all([
        page.waitForRequest(postOf('/api/maps')),
        form.locator('button[type=submit]').click(),
      ]);
      assertEq(generate.headers().authorization, `Bearer ${secret}`, 'Authorization header of POST /api/maps');
      await page.waitForFunction(() => /^#\/maps\/\d+$/.test(location.hash), null, { timeout: 60_000 });
      await noTokenInUrl();
    });

    await suite.check('token: cleared in the control, a generated map is refused with the 401 message', async () => {
      await openPage(page, guarded.url, '#/maps', 'maps');
      await page.locator('[data-testid=token-button]').click();
      await page.locator('[data-testid=token-form] button[data-action=clear-token]').click();
      assertEq(await controlState(), 'none', 'token control after clearing');
      assertEq(await page.evaluate(() => localStorage.getItem('mpbench.token')), null, 'stored token after clearing');
      const form = page.locator('#generate-form');
      await form.locator('input[name=seed]').fill('77');
      const [request] = await Promise.all([
        page.waitForRequest(postOf('/api/maps')),
        form.locator('button[type=submit]').click(),
      ]);
      assertEq(request.headers().authorization, undefined, 'Authorization header after clearing');
      const shown = await form.locator('[data-testid=token-needed]').textContent({ timeout: 20_000 });
      assert(/needs an access token/.test(shown) && shown.includes('POST /api/maps'), `generate form shows "${shown}"`);
      assertEq(await form.locator('input[name=seed]').inputValue(), '77', 'seed after the 401');
    });
  } finally {
    await guarded.stop();
  }

  const closed = await startServer({ binary, db: join(work, 'e2e-private.db'), log: join(artifacts, 'e2e-private-server.log'), extraArgs: ['--token-file', tokenFile, '--private'] });
  servers.push(closed);
  let privateRun = null; // {id, total}: the experiment run on the --private server
  // Without the token the event stream is refused with a JSON 401, which Chromium logs
  // ("EventSource's response has a MIME type …"): expected on this server, and only here.
  const dropStreamErrors = (from) => {
    const expected = (m) => /EventSource's response has a MIME type/.test(m);
    pageErrors.splice(from, pageErrors.length - from, ...pageErrors.slice(from).filter((m) => !expected(m)));
  };
  try {
    await suite.check('token (--private): pages load only once the token is set, and live progress (SSE) still arrives', async () => {
      const streams = [];
      const onRequest = (r) => { if (new URL(r.url()).pathname === '/api/events') streams.push(r.url()); };
      page.on('request', onRequest);
      const errorsBefore = pageErrors.length;
      try {
        await openPage(page, closed.url, '#/experiments', 'experiments');
        await page.waitForSelector('[data-testid=token-needed]');
        await page.waitForSelector('[data-testid=planners-token-needed]');
        assertEq(await page.locator('#submit-form').count(), 0, 'submission forms without a token');
        assertEq(await page.locator('tr[data-experiment-id]').count(), 0, 'experiment rows without a token');
        assertEq(await controlState(), 'needed', 'token control on a --private server');
        await shot(page, artifacts, 'token-private-refused');
        await page.evaluate(() => { window.__e2eNoReload = true; });
        await setTokenInControl(secret);
        // The page mounts again with the token: the list and the form load, a new stream opens.
        await page.waitForSelector('#submit-form', { timeout: 20_000 });
        await page.waitForSelector('[data-testid=experiment-list] .empty');
        assertEq(await page.locator('[data-testid=token-needed]').count(), 0, 'token notices once the token is set');
        await fillForm('e2e-private');
        await page.locator('#submit-form button[type=submit]').click();
        await page.waitForFunction(() => /#\d+/.test(document.querySelector('[data-testid=form-status]')?.textContent ?? ''), null, { timeout: 20_000 });
        const id = Number(/#(\d+)/.exec(await page.locator('[data-testid=form-status]').textContent())[1]);
        await page.waitForSelector(`tr[data-experiment-id="${id}"] td.status[data-status=done]`, { timeout: 240_000 });
        assert(await page.evaluate(() => window.__e2eNoReload === true), 'the page reloaded');
        const events = Number(await page.locator('[data-testid=experiment-list]').getAttribute('data-events'));
        assert(events > 0, `no server-sent event reached the list (data-events ${events})`);
        assert(streams.length >= 2 && !new URL(streams[0]).searchParams.has('token'), `event streams: ${streams.join(' ')}`);
        assertEq(new URL(streams.at(-1)).searchParams.get('token'), secret, 'token of the last event stream');
        const e = (await api(closed.url, `/api/experiments/${id}`, { headers: bearer })).body;
        const { done, total } = await page.$eval(`tr[data-experiment-id="${id}"] td.progress`, (td) => ({ done: Number(td.dataset.done), total: Number(td.dataset.total) }));
        assertEq({ done, total }, e.progress, 'progress in the row vs the API');
        privateRun = { id, total };
        assertEq((await api(closed.url, `/api/experiments/${id}`)).status, 401, 'the API without the token');
        await noTokenInUrl();
        // Other pages load with the stored token, straight from their URL.
        await openPage(page, closed.url, `#/experiments/${id}`, 'experiment');
        await page.waitForSelector('[data-testid=success-table]');
        await shot(page, artifacts, 'token-private-loaded');
        // The CSV link (a link sends no header): with the token it is fetched with it and saved.
        const [download] = await Promise.all([page.waitForEvent('download'), page.locator('[data-testid=csv-link]').click()]);
        const csv = readFileSync(await download.path(), 'utf8').trim().split('\n');
        assertEq([download.suggestedFilename(), csv.length - 1], [`experiment-${id}.csv`, total], 'downloaded CSV (name, rows)');
      } finally {
        page.off('request', onRequest);
        dropStreamErrors(errorsBefore);
      }
    });

    // Opened straight from their URL without the token, the ECS, experiment and map pages say a
    // token is needed where their data would be (the server's message and the button, never its
    // raw text); saved through that button, each loads in place, without a reload.
    if (!privateRun) {
      suite.skip('token (--private): the ECS, experiment and map pages', 'no experiment ran on the --private server');
    } else {
      await suite.check('token (--private): the ECS, experiment and map pages show the notice until the token is set, then load in place', async () => {
        const errorsBefore = pageErrors.length;
        const { id, total } = privateRun;
        const authed = async (path) => {
          const r = await api(closed.url, path, { headers: bearer });
          assertEq(r.status, 200, `GET ${path} with the token`);
          return r.body;
        };
        const ecs = (await authed('/api/ecs')).maps;
        const { trials } = await authed(`/api/experiments/${id}/trials?limit=100`);
        const mapId = trials[0].map_id;
        const onMap = trials.filter((t) => t.map_id === mapId).length;
        // What the server says to a read without the token (the notice must show exactly it).
        const refusal = async (path) => {
          const r = await api(closed.url, path);
          assertEq(r.status, 401, `GET ${path} without the token`);
          return r.body?.error?.message;
        };
        const cases = [
          {
            name: 'ecs', hash: '#/ecs', drawn: 'ecs',
            notices: { 'token-needed': '/api/ecs' },
            async loaded() {
              await page.waitForFunction((n) => document.querySelector('[data-testid=ecs-plot]')?.dataset.points === n, String(ecs.length), { timeout: 30_000 });
              assertEq(await page.locator('[data-testid=ecs-plot] .main-svg').count() > 0, true, 'the scatter is drawn');
            },
          },
          {
            name: 'experiment', hash: `#/experiments/${id}`, drawn: 'experiment',
            notices: { 'token-needed': `/api/experiments/${id}` },
            async loaded() {
              await page.waitForSelector('[data-testid=success-table] table [data-key]', { timeout: 30_000 });
              await page.waitForSelector('[data-testid=performance-table] table');
              assertEq(await page.locator('[data-testid=success-table]').getAttribute('data-trials'), String(total), 'trials in Table I');
              await page.waitForFunction((n) => document.querySelectorAll('[data-testid=trials] tr[data-trial-id]').length === n, total, { timeout: 30_000 });
              assertEq(await page.locator('[data-testid=status]').textContent(), 'done', 'status');
            },
          },
          {
            name: 'map', hash: `#/maps/${mapId}?experiment=${id}`, drawn: 'map',
            notices: { 'token-needed': `/api/maps/${mapId}`, 'recommendation-token-needed': `/api/recommend?map_id=${mapId}&k=20` },
            async loaded() {
              await page.waitForFunction(() => /occupied voxels/.test(document.querySelector('[data-testid=voxel-count]')?.textContent ?? ''), null, { timeout: 30_000 });
              await page.waitForSelector('[data-testid=viewer][data-ready="1"] canvas');
              await page.waitForFunction((n) => document.querySelectorAll('[data-testid=trial-list] tr[data-trial-id]').length === n, onMap, { timeout: 30_000 });
              await settledRecommendation(page, 20);
              assert(await page.locator('[data-testid=recommendation-table] table tbody tr').count() > 0, 'no ranked pairs');
            },
          },
        ];
        try {
          for (const c of cases) {
            await page.evaluate(() => localStorage.removeItem('mpbench.token'));
            await openPage(page, closed.url, c.hash, c.drawn);
            for (const [testid, path] of Object.entries(c.notices)) {
              const notice = page.locator(`[data-testid=${testid}]`);
              const shown = await notice.textContent({ timeout: 20_000 });
              const message = await refusal(path);
              assert(message && shown.includes(message) && /needs an access token/.test(shown), `${c.name} page, ${testid}: shows "${shown}", server says "${message}"`);
              assertEq(await notice.locator('button[data-action=open-token]').textContent(), 'Set a token', `${c.name} page, ${testid}: button`);
            }
            assertEq(await page.locator('.token-needed').count(), Object.keys(c.notices).length, `${c.name} page: notices`);
            // The server's words appear only inside a notice, never as raw error text.
            const raw = await page.evaluate(() => {
              const out = [];
              const walk = document.createTreeWalker(document.getElementById('app'), NodeFilter.SHOW_TEXT);
              for (let n = walk.nextNode(); n; n = walk.nextNode()) {
                if (/needs 'Authorization/.test(n.textContent) && !n.parentElement.closest('.token-needed')) out.push(n.textContent);
              }
              return out;
            });
            assertEq(raw, [], `${c.name} page: the server's 401 text outside a notice`);
            assertEq(await controlState(), 'needed', `${c.name} page: token control`);
            await shot(page, artifacts, `token-private-${c.name}-refused`);
            await page.evaluate(() => { window.__e2eNoReload = true; });
            await page.locator('[data-testid=token-needed] button[data-action=open-token]').click();
            await setTokenInControl(secret);
            await c.loaded();
            assertEq(await page.locator('.token-needed').count(), 0, `${c.name} page: notices once the token is set`);
            assert(await page.evaluate(() => window.__e2eNoReload === true), `${c.name} page: the page reloaded`);
            assertEq(await controlState(), 'set', `${c.name} page: token control once set`);
            await noTokenInUrl();
            await shot(page, artifacts, `token-private-${c.name}-loaded`);
          }
        } finally {
          dropStreamErrors(errorsBefore);
        }
      });
    }
  } finally {
    await closed.stop();
  }
}

async function compareSummary(page, summary) {
  const cells = await keyedCells(page, '[data-testid=success-table]');
  let n = 0;
  for (const row of summary.success) {
    const k = `success/${row.map_kind}/${row.frontend}`;
    const expect = (key, text, value) => {
      const c = cells[key];
      assert(c, `no cell ${key}`);
      assertEq(c.text, text, key);
      if (value !== undefined) assertEq(c.value, value === null ? 'null' : String(value), `${key} data-value`);
      n++;
    };
    expect(`${k}/frontend_success`, formatPercent(row.frontend_success), row.frontend_success);
    expect(`${k}/runs`, String(row.runs), row.runs);
    for (const [b, v] of Object.entries(row.total_success)) expect(`${k}/total/${b}`, formatPercent(v), v);
  }
  assertEq(Object.keys(cells).filter((k) => !k.endsWith('/method')).length, n, 'Table I cells');

  const perf = await keyedCells(page, '[data-testid=performance-table]');
  const fmt = { total_ms: formatMs, duration_s: formatSeconds, jerk_integral: formatJerk, tracking_error_m: formatCm, rotor_cubed_integral: formatRpm3, rpm3_mean: formatRpm3 };
  let m = 0;
  for (const row of summary.performance) {
    const k = `perf/${row.frontend}`;
    assertEq(perf[`${k}/frontend_ms`]?.text, formatMs(row.frontend_ms), `${k}/frontend_ms`);
    m++;
    for (const [b, stats] of Object.entries(row.backends)) {
      for (const [metric, f] of Object.entries(fmt)) {
        const key = `${k}/${b}/${metric}`;
        assertEq(perf[key]?.text, f(stats?.[metric] ?? null), key);
        m++;
      }
    }
  }
  assertEq(Object.keys(perf).filter((k) => !k.endsWith('/method')).length, m, 'Table II cells');
  return { success: n, performance: m };
}

async function experimentPageChecks({ suite, page, base, api, artifacts, experimentId }) {
  await suite.check('experiment page: Table I and Table II show the numbers the API returns', async () => {
    await openPage(page, base, `#/experiments/${experimentId}`, 'experiment');
    const summary = (await api(base, `/api/experiments/${experimentId}/summary`)).body;
    assert(summary.success.length > 0, 'summary has no success rows');
    const counted = await compareSummary(page, summary);
    assert(counted.success > 0 && counted.performance > 0, `compared ${JSON.stringify(counted)}`);
    // Best per column: at least one highlighted cell in each table with numbers.
    assert(await page.locator('[data-testid=success-table] td.best').count() > 0, 'no best cell in Table I');
    await shot(page, artifacts, 'experiment');
  });

  await suite.check('experiment page: failure reasons match the summary', async () => {
    const summary = (await api(base, `/api/experiments/${experimentId}/summary`)).body;
    const cells = await keyedCells(page, '[data-testid=failures-table]');
    for (const f of summary.failures) {
      const key = `fail/${f.stage}/${f.frontend}/${f.backend}/${f.reason}/count`;
      assertEq(cells[key]?.text, String(f.count), key);
    }
    assertEq(Object.keys(cells).length, summary.failures.length, 'failure rows');
  });

  await suite.check('experiment page: filters narrow the tables and are kept in the URL', async () => {
    await page.locator('[data-testid=filters] select[name=backend]').selectOption('gcopter');
    await page.waitForFunction(() => location.hash.includes('backend=gcopter'));
    const summary = (await api(base, `/api/experiments/${experimentId}/summary?backend=gcopter`)).body;
    await page.waitForFunction((n) => document.querySelectorAll('[data-testid=success-table] [data-key$="/total/altro"]').length === n,
      summary.success.filter((r) => 'altro' in r.total_success).length, { timeout: 20_000 });
    await compareSummary(page, summary);
    // The URL alone reopens the filtered view.
    const hash = await page.evaluate(() => location.hash);
    await openPage(page, base, hash, 'experiment');
    assertEq(await page.locator('[data-testid=filters] select[name=backend]').inputValue(), 'gcopter', 'filter after reload');
    await compareSummary(page, summary);
    await shot(page, artifacts, 'experiment-filtered');
  });

  await suite.check('experiment page: the CSV link downloads the results', async () => {
    const href = await page.locator('[data-testid=csv-link]').getAttribute('href');
    const res = await fetch(new URL(href, base));
    assertEq(res.status, 200, 'CSV status');
    const lines = (await res.text()).trim().split('\n');
    const trials = (await api(base, `/api/experiments/${experimentId}/trials?limit=1`)).body.total;
    assertEq(lines.length - 1, trials, 'CSV rows');
    assert(lines[0].includes('frontend') && lines[0].includes('backend'), `CSV header: ${lines[0]}`);
  });

  await suite.check('experiment page: beside the paper shows the comparison the API returns', async () => {
    await openPage(page, base, `#/experiments/${experimentId}`, 'experiment');
    const comparison = (await api(base, `/api/experiments/${experimentId}/paper`)).body;
    assertEq(comparison.success.length, 15, 'paper Table I rows');
    await page.locator('[data-testid=paper-details] > summary').click();
    await page.waitForSelector('[data-testid=paper-comparison] table', { timeout: 20_000 });
    const cells = await keyedCells(page, '[data-testid=paper-comparison]');
    let compared = 0;
    for (const row of comparison.success) {
      for (const cell of row.cells) {
        const k = `paper/${row.map_kind}/${row.frontend}/${cell.column}`;
        assertEq(cells[`${k}/paper`]?.text, formatPercent(cell.paper), `${k}/paper`);
        const ours = cells[`${k}/ours`];
        assert(ours, `no cell ${k}/ours`);
        if (cell.ours === null) assertEq(ours.text, '–', `${k}/ours`);
        else assert(ours.text.startsWith(`${formatPercent(cell.ours)} [`), `${k}/ours: ${ours.text}`);
        if (cell.mark === 'below') assert(ours.text.endsWith('▼'), `${k} is below the paper: ${ours.text}`);
        compared++;
      }
    }
    assertEq(compared, 45, 'Table I cells beside the paper');
    const caption = await page.locator('[data-testid=paper-marks]').textContent();
    assert(caption.includes(`${comparison.marks.below} below`), `caption: ${caption}`);
    await shot(page, artifacts, 'experiment-paper');
  });
}

async function ecsChecks({ suite, page, base, api, artifacts, experimentId }) {
  const tracePoints = () => page.$eval('[data-testid=ecs-plot]', (gd) => gd.data.reduce((n, t) => n + t.x.length, 0));
  await suite.check('ECS page: the scatter has one point per map', async () => {
    await openPage(page, base, '#/ecs', 'ecs');
    const total = (await api(base, '/api/maps?limit=1')).body.total;
    const ecs = (await api(base, '/api/ecs')).body.maps;
    assertEq(ecs.length, total, '/api/ecs maps vs /api/maps total');
    assertEq(await tracePoints(), total, 'points in the scatter');
    const ids = await page.$eval('[data-testid=ecs-plot]', (gd) => gd.data.flatMap((t) => t.customdata.map((c) => c[0])).sort((a, b) => a - b));
    assertEq(ids, ecs.map((m) => m.id).sort((a, b) => a - b), 'map ids in the scatter');
    await shot(page, artifacts, 'ecs');
  });

  await suite.check('ECS page: colour by pairs, 3-D view, per-experiment, all in the URL', async () => {
    await page.locator('input[name=colour][value=pairs]').check();
    await page.waitForFunction(() => location.hash.includes('colour=pairs'));
    await page.locator('input[name=view][value="3d"]').check();
    await page.waitForFunction(() => document.querySelector('[data-testid=ecs-plot]').data?.[0]?.type === 'scatter3d', null, { timeout: 20_000 });
    const ecs = (await api(base, `/api/ecs?experiment_id=${experimentId}`)).body.maps;
    await openPage(page, base, `#/ecs?experiment=${experimentId}&colour=pairs&view=3d`, 'ecs');
    assertEq(await tracePoints(), ecs.length, 'points for the experiment');
    const colours = await page.$eval('[data-testid=ecs-plot]', (gd) => gd.data[0].marker.color);
    assertEq(colours.slice().sort(), ecs.map((m) => m.pairs_succeeded).sort(), 'colour = pairs succeeded');
    await shot(page, artifacts, 'ecs-3d');
  });

  await suite.check('ECS page: binned (binned=1, as above 5,000 maps) draws the server\'s cells', async () => {
    await openPage(page, base, '#/ecs?binned=1', 'ecs');
    const answer = (await api(base, '/api/ecs?view=bins')).body;
    assertEq(answer.binned, true, 'view=bins answers cells');
    assertEq(await page.$eval('[data-testid=ecs-plot]', (el) => el.dataset.binned), '1', 'the page drew cells');
    // Per kind, one marker per cell at the cell's means, carrying its smallest id and its count.
    const drawn = await page.$eval('[data-testid=ecs-plot]', (gd) => gd.data.map((t) => ({ name: t.name, x: t.x, y: t.y, rows: t.customdata.map((r) => [r[0], r[7]]) })));
    const kinds = Object.keys(answer.kinds).sort();
    assertEq(drawn.map((t) => t.name), kinds, 'one trace per kind');
    for (const t of drawn) {
      const cells = answer.cells.filter((c) => c.kind === t.name);
      assertEq(t.x, cells.map((c) => c.density), `${t.name}: x = the cells' mean density`);
      assertEq(t.y, cells.map((c) => c.clutter), `${t.name}: y = the cells' mean clutter`);
      assertEq(t.rows, cells.map((c) => [c.id, c.count]), `${t.name}: ids and counts`);
    }
    const total = drawn.reduce((n, t) => n + t.rows.reduce((k, r) => k + r[1], 0), 0);
    assertEq(total, answer.maps_total - answer.unplaced, 'every placed map counted once');
    assert((await page.locator('[data-testid=map-count]').textContent()).includes('cells of the density × clutter grid'), 'the count names the grid');
    await page.locator('input[name=view][value="3d"]').check();
    await page.waitForFunction(() => document.querySelector('[data-testid=ecs-plot]').data?.[0]?.type === 'scatter3d', null, { timeout: 20_000 });
    const three = (await api(base, '/api/ecs?view=bins&axes=density,clutter,structure')).body;
    const z = await page.$eval('[data-testid=ecs-plot]', (gd) => gd.data.flatMap((t) => t.z));
    assertEq(z, Object.keys(three.kinds).sort().flatMap((k) => three.cells.filter((c) => c.kind === k).map((c) => c.structure)), '3-D: z = the 3-D cells\' mean structure');
    await shot(page, artifacts, 'ecs-binned');
  });

  await suite.check('ECS page: hovering shows a map\'s id; a click opens that map', async () => {
    await openPage(page, base, '#/ecs', 'ecs');
    // Screen position of the first point, from the plot's own axes.
    const target = await page.$eval('[data-testid=ecs-plot]', (gd) => {
      const t = gd.data[0];
      const { xaxis, yaxis } = gd._fullLayout;
      const r = gd.getBoundingClientRect();
      return { x: r.left + xaxis._offset + xaxis.l2p(t.x[0]), y: r.top + yaxis._offset + yaxis.l2p(t.y[0]), id: t.customdata[0][0] };
    });
    await page.mouse.move(target.x, target.y);
    await page.waitForSelector('.hovertext', { timeout: 10_000 });
    const hover = await page.locator('.hovertext').first().textContent();
    assert(/map \d+/.test(hover), `hover text: ${hover}`);
    await page.mouse.click(target.x, target.y);
    await page.waitForFunction(() => location.hash.startsWith('#/maps/'), null, { timeout: 10_000 });
    const hash = await page.evaluate(() => location.hash);
    const opened = Number(/#\/maps\/(\d+)/.exec(hash)[1]);
    assert(hover.includes(`map ${opened} `), `clicked map ${opened}, hover said "${hover}"`);
  });
}

async function viewerChecks({ suite, page, base, api, artifacts, experimentId }) {
  await suite.check('viewer: a trial opens as a non-blank WebGL canvas with the chosen trajectories', async () => {
    const { trials } = (await api(base, `/api/experiments/${experimentId}/trials?limit=100&success=true`)).body;
    assert(trials.length > 0, 'no successful trial to view');
    // Two pairs on one map (JPS + each back-end) when there are; else one.
    const first = trials[0];
    const chosen = [first, ...trials.filter((t) => t.map_id === first.map_id && t.id !== first.id && t.problem_index === first.problem_index).slice(0, 1)];
    const ids = chosen.map((t) => t.id);
    const mapHash = `#/maps/${first.map_id}?experiment=${experimentId}`;
    const canvas = '[data-testid=viewer] canvas';

    await openPage(page, base, mapHash, 'map');
    const before = await analysePng(page, await page.locator(canvas).screenshot(), ids.map((_, i) => pairColour(i)));
    assert(before.distinctColours > 20, `map alone: the canvas is blank (${before.distinctColours} colours)`);

    const hash = `${mapHash}&trials=${ids.join(',')}&selected=${ids[0]}`;
    await openPage(page, base, hash, 'map');
    assertEq(await page.$eval('[data-testid=viewer]', (el) => Number(el.dataset.trajectories)), ids.length, 'trajectories drawn');
    const png = await page.locator(canvas).screenshot({ path: `${artifacts}/viewer-canvas.png` });
    const after = await analysePng(page, png, ids.map((_, i) => pairColour(i)));
    assert(after.distinctColours > 20, `canvas looks uniform (${after.distinctColours} colours)`);
    after.near.forEach((n, i) => {
      assert(n >= before.near[i] + 30, `pair ${i} colour ${pairColour(i)}: ${n} pixels with trajectories vs ${before.near[i]} without`);
    });
    const legend = await page.locator('[data-testid=legend] .legend-item').count();
    assertEq(legend, ids.length, 'legend entries');
    const plotted = await page.$eval('[data-testid=speed-plot]', (gd) => gd.data?.[0]?.x?.length ?? 0);
    const trial = (await api(base, `/api/trials/${ids[0]}`)).body;
    assertEq(plotted, trial.artifacts.trajectory.length, 'speed plot samples');
    await shot(page, artifacts, 'viewer');
  });

  await suite.check('viewer: corridors and speed colouring toggle through the URL', async () => {
    const renders = () => page.$eval('[data-testid=viewer]', (el) => Number(el.dataset.renders));
    const r0 = await renders();
    await page.locator('input[name=corridors]').check();
    await page.waitForFunction(() => location.hash.includes('corridors=1'));
    await page.locator('input[name=speed]').check();
    await page.waitForFunction((r) => Number(document.querySelector('[data-testid=viewer]').dataset.renders) >= r + 2, r0, { timeout: 20_000 });
    assert((await page.evaluate(() => location.hash)).includes('speed=1'), 'speed not in the URL');
    const png = await page.locator('[data-testid=viewer] canvas').screenshot();
    const a = await analysePng(page, png);
    assert(a.distinctColours > 20, 'canvas blank after toggles');
    await shot(page, artifacts, 'viewer-corridors-speed');
  });
}

// The recommendation section of a map page once it has settled (data-state is not loading and
// data-k is the k asked for); an error or empty state fails with what the section says when
// `want` is 'ready'.
async function settledRecommendation(page, k, want = 'ready') {
  const section = '[data-testid=recommendation]';
  await page.waitForFunction(({ sel, k }) => {
    const el = document.querySelector(sel);
    return el && el.dataset.k === String(k) && el.dataset.state && el.dataset.state !== 'loading';
  }, { sel: section, k }, { timeout: 30_000 });
  const state = await page.$eval(section, (el) => el.dataset.state);
  if (state !== want) {
    throw new Error(`recommendation is ${state}, not ${want}: ${await page.locator(section).textContent()}`);
  }
  return section;
}

// Every row of the recommendation table, in order, against the endpoint's pairs, formatted the
// same way (tables/recommendation-table.js); the caption too.
async function compareRecommendation(page, rec) {
  const rows = await page.$$eval('[data-testid=recommendation-table] tbody tr', (trs) => trs.map((tr) =>
    Object.fromEntries([...tr.querySelectorAll('[data-key]')].map((c) => [c.dataset.key.split('/').pop(), { text: c.textContent, value: c.dataset.value ?? null }]))));
  assertEq(rows.length, rec.pairs.length, 'recommendation rows');
  rec.pairs.forEach((p, i) => {
    const row = rows[i];
    const at = `row ${i + 1} (${p.frontend} + ${p.backend})`;
    assertEq(row.rank.text, String(i + 1), `${at} rank`);
    assertEq(row.method.text, `${displayName(p.frontend)} + ${displayName(p.backend)}`, `${at} pair`);
    assertEq(row.success.text, formatSuccess(p.success_rate, p.success_lower), `${at} success`);
    assertEq(row.success.value, String(p.success_rate), `${at} success data-value`);
    for (const [field, , format] of recommendationColumns) {
      const v = p[field] ?? null;
      assertEq(row[field].text, v === null ? '–' : format(v), `${at} ${field}`);
    }
  });
  assertEq(await page.locator('[data-testid=recommendation-caption]').textContent(), recommendationCaption(rec), 'caption');
}

async function recommendationEmptyCheck({ suite, page, base, api, artifacts }) {
  await suite.check('map page: with no trials in the database the recommendation says so', async () => {
    const posted = await api(base, '/api/maps', {
      method: 'POST', body: JSON.stringify({ kind: 'maze', seed: 13, params: smallMaze, resolution: 0.1, name: 'e2e-rec-empty' }),
    });
    assertEq(posted.status, 201, `POST /api/maps (${JSON.stringify(posted.body)})`);
    const rec = await api(base, `/api/recommend?map_id=${posted.body.id}`);
    assertEq(rec.status, 200, `GET /api/recommend (${JSON.stringify(rec.body)})`);
    assertEq([rec.body.neighbours, rec.body.pairs], [[], []], 'neighbours and pairs of an empty database');
    await openPage(page, base, `#/maps/${posted.body.id}`, 'map');
    const section = await settledRecommendation(page, 20, 'empty');
    const text = await page.locator(section).textContent();
    assert(/no trials in the database yet/i.test(text), `empty note: ${text}`);
    assertEq(await page.locator(`${section} table`).count(), 0, 'tables in an empty recommendation');
    await shot(page, artifacts, 'recommendation-empty', section);
  });
}

async function recommendationChecks({ suite, page, base, api, artifacts, experimentId }) {
  const { trials } = (await api(base, `/api/experiments/${experimentId}/trials?limit=1`)).body;
  const mapId = trials[0]?.map_id;

  await suite.check('map page: "Which pair to fly here?" shows the pairs and rates GET /api/recommend returns', async () => {
    assert(mapId, 'no trial to take a map from');
    await openPage(page, base, `#/maps/${mapId}`, 'map');
    await settledRecommendation(page, 20);
    const rec = await api(base, `/api/recommend?map_id=${mapId}`);
    assertEq(rec.status, 200, `GET /api/recommend (${JSON.stringify(rec.body)})`);
    assert(rec.body.pairs.length > 0, 'the endpoint ranks no pair for a map with trials');
    assert(rec.body.neighbours.some((n) => n.map_id === mapId), `map ${mapId} is not among its own neighbours`);
    await compareRecommendation(page, rec.body);
    await shot(page, artifacts, 'recommendation', '[data-testid=recommendation]');
  });

  await suite.check('map page: the k selector asks for k nearest maps, in the URL, without redrawing the scene', async () => {
    const renders = await page.$eval('[data-testid=viewer]', (el) => Number(el.dataset.renders));
    const [request] = await Promise.all([
      page.waitForRequest((r) => r.url().includes('/api/recommend?')),
      page.locator('[data-testid=recommendation] select[name=k]').selectOption('5'),
    ]);
    const sent = new URL(request.url()).searchParams;
    assertEq([sent.get('map_id'), sent.get('k')], [String(mapId), '5'], 'map_id and k sent');
    await page.waitForFunction(() => /[?&]k=5\b/.test(location.hash));
    await settledRecommendation(page, 5);
    await compareRecommendation(page, (await api(base, `/api/recommend?map_id=${mapId}&k=5`)).body);
    assertEq(await page.$eval('[data-testid=viewer]', (el) => Number(el.dataset.renders)), renders, 'scene renders after changing k');
    // The URL alone reopens it with k = 5.
    await openPage(page, base, `#/maps/${mapId}?k=5`, 'map');
    await settledRecommendation(page, 5);
    assertEq(await page.locator('[data-testid=recommendation] select[name=k]').inputValue(), '5', 'k after reload');
  });

  await suite.check('map page: a recommendation the server refuses shows the server\'s message', async () => {
    const missing = 999999;
    const direct = await api(base, `/api/recommend?map_id=${missing}`);
    assertEq(direct.status, 404, 'status for an unknown map');
    await openPage(page, base, `#/maps/${missing}`, 'map');
    await settledRecommendation(page, 20, 'error');
    const shown = await page.locator('[data-testid=recommendation-error]').textContent();
    const message = direct.body?.error?.message;
    assert(message && shown.includes(message), `page shows "${shown}", server says "${message}"`);
  });
}
