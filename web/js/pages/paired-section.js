// "Paired comparison": two planner pairs on the problems both attempted: the success table with
// the exact McNemar test, win / tie / loss on a metric with the exact sign test, and the scatter
// of one pair's metric against the other's with the diagonal. A point opens its map in the
// viewer with both trials overlaid.
import { h, replaceChildren } from '../dom.js';
import { getPairedComparison } from '../api.js';
import { clickedPair, pairedFigure, pairedModel, pairedRows } from '../plots/paired.js';
import { exportFileName } from '../plots/export.js';
import { metricLabel, pairKey, pairLabel } from '../plots/labels.js';
import { mapLink } from '../state.js';
import { latestFetch, plotPanel } from './plot-panel.js';

// The pairs to compare: the URL's, else the first two of the experiment.
export function chosenPairs(view, pairs) {
  const keys = pairs.map(pairKey);
  const pick = (key, fallback) => (keys.includes(key) ? key : fallback);
  const a = pick(view.params.a, keys[0] ?? '');
  const b = pick(view.params.b, keys.find((k) => k !== a) ?? '');
  return { a, b };
}

// ctx: {id, go(changes), filters(view), fileParts(view), pairs()}.
export function pairedSection(ctx) {
  const controlsEl = h('div', { class: 'controls', 'data-testid': 'paired-controls' });
  const tableEl = h('div', { 'data-testid': 'paired-table' });
  const captionEl = h('p', { class: 'meta', 'data-testid': 'paired-caption' });
  const panel = plotPanel({ testid: 'paired', className: 'paired-plot' });
  const el = h('section', { class: 'panel', 'data-testid': 'paired-comparison' },
    h('h3', {}, 'Paired comparison on the same problems'),
    controlsEl, tableEl, captionEl, panel.el);
  const fetchPaired = latestFetch((query) => getPairedComparison(ctx.id, query));
  let data = null;
  let clickBound = false;
  let metrics = [{ name: 'total_ms', unit: 'ms' }];

  function renderControls(view, chosen) {
    const pairs = ctx.pairs();
    const select = (name, current) => h('select', { name: `paired-${name}`, onchange: (e) => ctx.go({ [name]: e.target.value }) },
      pairs.map((p) => h('option', { value: pairKey(p), selected: pairKey(p) === current }, pairLabel(p))));
    replaceChildren(controlsEl,
      h('label', {}, 'A ', select('a', chosen.a)),
      h('label', {}, 'B ', select('b', chosen.b)),
      h('label', {}, 'metric ', h('select', { name: 'pmetric', onchange: (e) => ctx.go({ pmetric: e.target.value }) },
        metrics.map((m) => h('option', { value: m.name, selected: m.name === view.params.pmetric, title: m.description }, metricLabel(m.name, m.unit))))));
  }

  function renderTable(model) {
    const cell = (key, value) => h('td', { 'data-key': key, 'data-value': String(value) }, String(value));
    replaceChildren(tableEl, h('table', { class: 'data' },
      h('thead', {}, h('tr', {}, ['', 'both', `${model.a} only`, `${model.b} only`, 'neither', 'exact McNemar p'].map((t) => h('th', {}, t)))),
      h('tbody', {},
        h('tr', {}, h('th', {}, 'success'), cell('success/both', model.success.both), cell('success/a_only', model.success.a_only),
          cell('success/b_only', model.success.b_only), cell('success/neither', model.success.neither), cell('success/p', model.success.text))),
      h('thead', {}, h('tr', {}, ['', 'compared', `${model.a} better`, 'ties', `${model.b} better`, 'exact sign test p'].map((t) => h('th', {}, t)))),
      h('tbody', {},
        h('tr', {}, h('th', {}, 'metric'), cell('metric/compared', model.metric.compared), cell('metric/a_better', model.metric.a_better),
          cell('metric/ties', model.metric.ties), cell('metric/b_better', model.metric.b_better), cell('metric/p', model.metric.text)))));
  }

  async function load(view, { force = false } = {}) {
    const chosen = chosenPairs(view, ctx.pairs());
    renderControls(view, chosen);
    if (!chosen.a || !chosen.b) {
      replaceChildren(tableEl);
      captionEl.textContent = 'A paired comparison needs two planner pairs in the experiment.';
      el.dataset.state = 'empty';
      panel.el.hidden = true;
      return;
    }
    panel.el.hidden = false;
    const query = { a: chosen.a, b: chosen.b, metric: view.params.pmetric, kind: ctx.filters(view).kind };
    const key = JSON.stringify(query);
    const answer = await fetchPaired(query, { force });
    if (answer !== data) {
      data = answer;
      metrics = data.metrics ?? metrics;
      renderControls(view, chosen);
    }
    const model = pairedModel(data);
    renderTable(model);
    captionEl.textContent = model.caption + (model.sampled ? ` The scatter shows ${data.points.a.length} of the ${data.compared} problems (a fixed sample).` : '');
    const figure = pairedFigure(data, { scale: view.params.scale });
    figure.layout.uirevision = key;
    await panel.draw(figure, {
      name: (ext) => exportFileName(ctx.id, 'paired', [['a', chosen.a], ['b', chosen.b], ['metric', view.params.pmetric], ['kind', query.kind]], ext),
      rows: () => pairedRows(data),
      empty: 'No problem was solved by both pairs yet.',
    });
    el.dataset.state = 'ready';
    el.dataset.pairs = `${chosen.a} ${chosen.b}`;
    if (!clickBound && panel.plotEl.on) {
      clickBound = true;
      panel.plotEl.on('plotly_click', (ev) => {
        const hit = clickedPair(ev);
        if (hit?.mapId) location.hash = mapLink(hit.mapId, { experiment: ctx.id, trials: hit.trials, selected: hit.trials[0] });
      });
    }
  }

  return {
    el,
    async load(view, options) {
      try {
        await load(view, options);
      } catch (err) {
        el.dataset.state = 'error';
        panel.fail(err, ctx.errorNode?.(err));
      }
    },
    unmount: () => panel.unmount(),
  };
}
