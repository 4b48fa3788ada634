// Experiment page: the paper's Table I (success) and Table II (performance) for one
// experiment, filters by map kind and planner pair (kept in the URL), failure reasons, the CSV
// download and a paged list of trials that open in the viewer. Tables and failures come from
// one summary request (aggregated by the server), so the page is fast whatever the number of
// trials; it refreshes while the experiment runs. A read refused with 401 (a --private server)
// shows the token notice; the router mounts the page again once a token is saved.
import { h, replaceChildren } from '../dom.js';
import {
  getExperiment, getPaperComparison, getResultsCsv, getSummary, hasToken, isUnauthorized, listTrials, resultsCsvUrl, subscribeEvents,
} from '../api.js';
import { unauthorizedNotice } from '../token-control.js';
import { ecsLink, formatHash, mapLink, withParams } from '../state.js';
import { displayName, formatDate, formatProgress, formatSeconds } from '../format.js';
import { successTableModel } from '../tables/success-table.js';
import { performanceTableModel } from '../tables/performance-table.js';
import { failuresTableModel } from '../tables/failures-table.js';
import { paperMarksCaption, paperPerformanceModel, paperSuccessModel } from '../tables/paper-table.js';
import { renderTable } from '../tables/render.js';
import { failuresFigure } from '../plots/failures.js';
import { purge, react } from '../plotly.js';
import { markDrawn } from '../perf.js';
import { experimentPlots } from './experiment-plots.js';

const pageSize = 50;

export function mount(root, initialView) {
  let view = initialView;
  const id = view.id;
  let experiment = null;
  let refused = false; // the last load was refused with 401

  const headEl = h('div', { class: 'experiment-head' }, h('p', { class: 'loading' }, 'Loading…'));
  const filtersEl = h('div', { class: 'filters', 'data-testid': 'filters' });
  const successEl = h('div', { 'data-testid': 'success-table' });
  const perfEl = h('div', { 'data-testid': 'performance-table' });
  const failTableEl = h('div', { 'data-testid': 'failures-table' });
  const failPlotEl = h('div', { class: 'plot failures-plot' });
  const trialsEl = h('div', { 'data-testid': 'trials' });
  const errorEl = h('div', { class: 'error', role: 'alert' });
  // The paper's tables beside ours, fetched when the section is opened (and on each refresh
  // while it is open).
  const paperEl = h('div', { 'data-testid': 'paper-comparison' });
  const paperDetails = h('details', { 'data-testid': 'paper-details', ontoggle: () => { if (paperDetails.open) loadPaper(); } },
    h('summary', {}, "Beside the paper: its Tables I and II next to this experiment's"), paperEl);

  // Distributions, success against complexity, paired comparison (pages/experiment-plots.js).
  const plots = experimentPlots({
    id,
    go: (changes) => setFilter(changes),
    spec: () => experiment?.spec,
    errorNode: (err) => (isUnauthorized(err) ? unauthorizedNotice(err, { then: 'the plots load' }) : null),
  });

  root.append(
    h('section', { class: 'panel' }, headEl, errorEl, filtersEl),
    h('section', { class: 'panel' }, h('h3', {}, 'Table I — success rate by map kind'), successEl),
    h('section', { class: 'panel' }, h('h3', {}, 'Table II — performance over successful runs'), perfEl),
    h('section', { class: 'panel' }, paperDetails),
    h('section', { class: 'panel' }, h('h3', {}, 'Failure reasons'), failPlotEl, failTableEl),
    plots.el,
    h('section', { class: 'panel' }, h('h3', {}, 'Trials'), trialsEl),
  );

  const filters = () => ({ kind: view.params.kind, frontend: view.params.frontend, backend: view.params.backend });
  const setFilter = (changes) => { location.hash = formatHash(withParams(view, changes)); };

  function renderHead() {
    const e = experiment;
    replaceChildren(headEl,
      h('h2', {}, `#${e.id} ${e.name ?? ''} `, h('span', { class: `badge ${e.status}`, 'data-testid': 'status' }, e.status)),
      h('p', { class: 'meta' },
        `progress ${formatProgress(e.progress)} · created ${formatDate(e.created)} · finished ${formatDate(e.finished)} · `,
        h('a', { href: resultsCsvUrl(e.id), download: `experiment-${e.id}.csv`, 'data-testid': 'csv-link', onclick: (ev) => downloadCsv(ev, e.id) }, 'results.csv'),
        ' · ',
        h('a', { href: ecsLink({ experiment: e.id }) }, 'ECS scatter of its maps')),
      e.error ? h('p', { class: 'error' }, e.error) : null,
      h('details', {}, h('summary', {}, 'Spec'), h('pre', { class: 'spec' }, JSON.stringify(e.spec, null, 2))));
  }

  // With a token set the link alone would be refused on a --private server (a link sends no
  // header): fetch the CSV with it and save that instead. Without one the browser follows the link.
  async function downloadCsv(ev, id) {
    if (!hasToken()) return;
    ev.preventDefault();
    try {
      const href = URL.createObjectURL(new Blob([await getResultsCsv(id)], { type: 'text/csv' }));
      h('a', { href, download: `experiment-${id}.csv` }).click();
      setTimeout(() => URL.revokeObjectURL(href), 60_000);
    } catch (err) {
      if (isUnauthorized(err)) replaceChildren(errorEl, unauthorizedNotice(err, { then: 'download it again' }));
      else errorEl.textContent = `Cannot download results.csv: ${err.message}`;
    }
  }

  // Filter choices come from the spec, so they do not shrink when a filter is applied.
  function renderFilters() {
    const spec = experiment.spec ?? {};
    const kinds = [...new Set((spec.maps ?? []).map((m) => m.kind))];
    const select = (name, values, current) =>
      h('label', {}, `${name === 'kind' ? 'map kind' : name} `,
        h('select', { name, onchange: (e) => setFilter({ [name]: e.target.value }) },
          h('option', { value: '' }, 'all'),
          values.map((v) => h('option', { value: v, selected: v === current }, displayName(v)))));
    replaceChildren(filtersEl,
      select('kind', kinds, view.params.kind),
      select('frontend', spec.frontends ?? [], view.params.frontend),
      select('backend', spec.backends ?? [], view.params.backend));
  }

  // Tables now; the failures chart when Plotly is there (it loads after the tables are up).
  let shownSummary = '';
  function renderSummary(summary) {
    // While a job runs the page asks every few seconds; unchanged numbers (the server answers
    // 304 to the browser's revalidation) leave the tables as they are.
    const text = JSON.stringify(summary);
    if (text === shownSummary) return;
    shownSummary = text;
    replaceChildren(successEl, renderTable(successTableModel(summary), { empty: 'No trials yet.' }));
    replaceChildren(perfEl, renderTable(performanceTableModel(summary), { empty: 'No successful trials yet.' }));
    const failures = summary.failures ?? [];
    replaceChildren(failTableEl, renderTable(failuresTableModel(summary), { empty: 'No failures.' }));
    failPlotEl.hidden = failures.length === 0;
    successEl.dataset.trials = String(summary.trials ?? 0);
    const plotted = failures.length ? react(failPlotEl, failuresFigure(failures)) : Promise.resolve();
    plotted.catch((err) => { errorEl.textContent = err.message; });
  }

  async function loadPaper() {
    try {
      const comparison = await getPaperComparison(id, filters());
      replaceChildren(paperEl,
        h('p', { class: 'meta', 'data-testid': 'paper-marks' },
          `Table I cells: ${paperMarksCaption(comparison)}. ▼ / ▲: our 95 % Wilson interval lies wholly below / above the paper's rate.`),
        renderTable(paperSuccessModel(comparison), { className: 'data paper' }),
        renderTable(paperPerformanceModel(comparison), { className: 'data paper' }),
        h('p', { class: 'meta' }, `Paper: ${comparison.citation}.`));
    } catch (err) {
      replaceChildren(paperEl, isUnauthorized(err)
        ? unauthorizedNotice(err, { then: 'the comparison loads' })
        : h('p', { class: 'error' }, err.message));
    }
  }

  // Trials by keyset pages (GET .../trials?after=<last id>): any page costs the same, and while
  // the experiment runs only the trials after the last one shown are fetched and appended.
  // Rows are keyed by trial id; a row once drawn is not drawn again.
  const pageStarts = [0]; // the `after` of each page visited, for "prev"
  const trialRows = new Map(); // id -> <tr>
  const trialsBody = h('tbody', {});
  const pagerText = h('span', { class: 'pager-text' });
  const prevButton = h('button', { type: 'button', onclick: () => { if (pageStarts.length > 1) { pageStarts.pop(); showPage(); } } }, '‹ prev');
  const nextButton = h('button', { type: 'button', onclick: () => { const last = [...trialRows.keys()].pop(); if (last) { pageStarts.push(last); showPage(); } } }, 'next ›');
  let trialsTotal = 0;
  let trialsShell = false;

  function trialRow(t) {
    return h('tr', { 'data-trial-id': t.id },
      h('td', {}, String(t.id)),
      h('td', {}, h('a', { href: mapLink(t.map_id, { experiment: id }) }, `map ${t.map_id}`)),
      h('td', {}, displayName(t.map_kind)),
      h('td', {}, String(t.problem_index)),
      h('td', {}, `${displayName(t.frontend)} + ${displayName(t.backend)}`),
      h('td', { class: t.success ? 'ok' : 'fail' }, t.success ? 'success' : `${t.failure_stage}: ${t.failure_reason}`),
      h('td', {}, formatSeconds(t.duration_s)),
      h('td', {}, h('a', { href: mapLink(t.map_id, { experiment: id, trials: [t.id], selected: t.id }), 'data-action': 'view-trial' }, 'view')));
  }

  function renderPager() {
    const first = (pageStarts.length - 1) * pageSize;
    pagerText.textContent = ` ${trialRows.size ? first + 1 : 0}–${first + trialRows.size} of ${trialsTotal} `;
    prevButton.disabled = pageStarts.length <= 1;
    nextButton.disabled = trialRows.size < pageSize || first + trialRows.size >= trialsTotal;
    trialsEl.dataset.total = String(trialsTotal);
  }

  // Appends the trials after `after` (up to the page's free rows) to the shown page.
  async function fetchTrials(after, limit) {
    const { trials, total } = await listTrials(id, { ...filters(), limit, after });
    trialsTotal = total;
    if (!trialsShell) {
      trialsShell = true;
      replaceChildren(trialsEl, h('p', { class: 'pager' }, prevButton, pagerText, nextButton),
        h('table', { class: 'data trials' },
          h('thead', {}, h('tr', {}, ['Trial', 'Map', 'Kind', 'Problem', 'Pair', 'Result', 'Traj. time (s)', ''].map((t) => h('th', {}, t)))),
          trialsBody));
    }
    for (const t of trials) {
      if (trialRows.has(t.id)) continue;
      const tr = trialRow(t);
      trialRows.set(t.id, tr);
      trialsBody.append(tr);
    }
    renderPager();
  }

  async function guardedTrials(call) {
    try {
      await call();
    } catch (err) {
      trialsShell = false;
      replaceChildren(trialsEl, isUnauthorized(err)
        ? unauthorizedNotice(err, { then: 'the trials load', testid: 'trials-token-needed' })
        : h('p', { class: 'error' }, err.message));
    }
  }

  // The page that starts after pageStarts' last entry, drawn afresh.
  function showPage() {
    trialRows.clear();
    trialsBody.replaceChildren();
    return guardedTrials(() => fetchTrials(pageStarts[pageStarts.length - 1], pageSize));
  }

  // While it runs: only what is new, and only if the shown page has room for it.
  function moreTrials() {
    if (!trialsShell) return showPage();
    const room = pageSize - trialRows.size;
    if (room <= 0) return guardedTrials(async () => {
      const { total } = await listTrials(id, { ...filters(), limit: 1, after: [...trialRows.keys()].pop() });
      trialsTotal = total;
      renderPager();
    });
    const last = trialRows.size ? [...trialRows.keys()].pop() : pageStarts[pageStarts.length - 1];
    return guardedTrials(() => fetchTrials(last, room));
  }

  async function load({ withExperiment }) {
    try {
      const [e, summary] = await Promise.all([
        withExperiment ? getExperiment(id) : Promise.resolve(experiment),
        getSummary(id, filters()),
      ]);
      experiment = e;
      renderHead();
      renderFilters();
      renderSummary(summary);
      if (paperDetails.open) loadPaper();
      errorEl.textContent = '';
      refused = false;
      return true;
    } catch (err) {
      refused = isUnauthorized(err);
      if (refused) replaceChildren(errorEl, unauthorizedNotice(err, { then: 'the page loads' }));
      else errorEl.textContent = err.message;
      // Never loaded: the experiment's number rather than "Loading…" above the error.
      if (!experiment) replaceChildren(headEl, h('h2', {}, `#${id}`));
      return false;
    }
  }

  // Refused (no token on a --private server), the trials would be refused too: one notice.
  plots.prefetch(view); // the server aggregates while the tables are drawn
  load({ withExperiment: true }).then(() => {
    markDrawn('experiment');
    if (!refused) showPage();
    if (!refused) plots.load(view);
  });

  // While it runs, refresh at most every 2 s on progress, and once more when it finishes.
  let refreshTimer = null;
  const scheduleRefresh = (withExperiment) => {
    if (refreshTimer) return;
    refreshTimer = setTimeout(async () => {
      refreshTimer = null;
      await load({ withExperiment });
      moreTrials();
      // New trials: new aggregates, drawn in place (throttled by their cost; at once at the end).
      plots.refresh(view, { final: ['done', 'failed', 'cancelled'].includes(experiment?.status) });
    }, 2000);
  };
  const closeEvents = subscribeEvents({
    onProgress: (p) => {
      if (p.id !== id || !experiment) return;
      experiment = { ...experiment, status: p.status ?? experiment.status, progress: { done: p.done, total: p.total } };
      renderHead();
      scheduleRefresh(false);
    },
    onExperiment: (e) => {
      if (e.id !== id) return;
      experiment = e;
      renderHead();
      scheduleRefresh(true);
    },
  });

  return {
    update(next) {
      view = next;
      pageStarts.splice(1);
      load({ withExperiment: false }).then(() => {
        showPage();
        plots.load(view);
      });
    },
    unmount() {
      closeEvents();
      clearTimeout(refreshTimer);
      purge(failPlotEl);
      plots.unmount();
    },
  };
}
