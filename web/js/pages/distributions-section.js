// "Distributions" of the experiment page: one metric per planner pair as box plots or violins
// (successful trials, failed ones in red beside them) and as ECDFs over every attempted trial.
// One request per metric and filter, cached by the server until the experiment gets a trial.
import { h, replaceChildren } from '../dom.js';
import { getDistributions } from '../api.js';
import { boxRows, distributionFigure, ecdfFigure, ecdfRows, scaleOptions, styleOptions } from '../plots/distributions.js';
import { exportFileName } from '../plots/export.js';
import { metricLabel } from '../plots/labels.js';
import { latestFetch, plotPanel } from './plot-panel.js';

const styleLabels = { box: 'box', violin: 'violin' };
const scaleLabels = { auto: 'auto', log: 'log', linear: 'linear' };

// ctx: {id, go(changes), filters(view), fileParts(view)}.
export function distributionsSection(ctx) {
  const controlsEl = h('div', { class: 'controls', 'data-testid': 'distribution-controls' });
  const box = plotPanel({ testid: 'distribution', className: 'distribution-plot' });
  const ecdf = plotPanel({ testid: 'ecdf', className: 'ecdf-plot' });
  const el = h('section', { class: 'panel', 'data-testid': 'distributions' },
    h('h3', {}, 'Distributions per pair'),
    controlsEl,
    h('div', { class: 'plot-pair' }, box.el, ecdf.el));
  const fetchDistributions = latestFetch((query) => getDistributions(ctx.id, query));
  const queryOf = (view) => ({ metric: view.params.metric, ...ctx.filters(view) });
  let data = null;

  function renderControls(view, metrics) {
    const p = view.params;
    const radio = (name, value, label) =>
      h('label', {}, h('input', { type: 'radio', name, value, checked: value === p[name], onchange: () => ctx.go({ [name]: value }) }), ` ${label} `);
    replaceChildren(controlsEl,
      h('label', {}, 'metric ', h('select', { name: 'metric', onchange: (e) => ctx.go({ metric: e.target.value }) },
        metrics.map((m) => h('option', { value: m.name, selected: m.name === p.metric, title: m.description }, metricLabel(m.name, m.unit))))),
      h('span', { class: 'group' }, 'plot: ', styleOptions.map((s) => radio('dist', s, styleLabels[s]))),
      h('span', { class: 'group' }, 'scale: ', scaleOptions.map((s) => radio('scale', s, scaleLabels[s]))));
  }

  async function load(view, { force = false } = {}) {
    const query = queryOf(view);
    const key = JSON.stringify(query);
    data = await fetchDistributions(query, { force });
    renderControls(view, data.metrics ?? [{ name: data.metric, unit: data.unit }]);
    const p = view.params;
    const parts = [['metric', p.metric], ...ctx.fileParts(view)];
    const uirevision = `${p.metric}|${p.dist}|${p.scale}|${key}`; // zoom survives live updates
    const boxFigure = distributionFigure(data, { style: p.dist, scale: p.scale });
    boxFigure.layout.uirevision = uirevision;
    const ecdfFig = ecdfFigure(data, { scale: p.scale });
    ecdfFig.layout.uirevision = uirevision;
    const empty = 'No trial has this metric yet.';
    await Promise.all([
      box.draw(boxFigure, { name: (ext) => exportFileName(ctx.id, p.dist, [...parts, ['scale', p.scale]], ext), rows: () => boxRows(data), empty }),
      ecdf.draw(ecdfFig, { name: (ext) => exportFileName(ctx.id, 'ecdf', [...parts, ['scale', p.scale]], ext), rows: () => ecdfRows(data), empty }),
    ]);
    el.dataset.metric = data.metric;
    el.dataset.trials = String((data.groups ?? []).reduce((n, g) => n + g.trials, 0)); // drawn with these
  }

  return {
    el,
    prefetch: (view) => fetchDistributions(queryOf(view)).catch(() => {}),
    async load(view, options) {
      try {
        await load(view, options);
      } catch (err) {
        box.fail(err, ctx.errorNode?.(err));
        ecdf.fail(err);
      }
    },
    unmount() {
      box.unmount();
      ecdf.unmount();
    },
  };
}
