// "Success against complexity": each pair's (or front-end's) success rate against an ECS
// component in the server's bins, with 95 % Wilson bands, one panel per map kind. On the
// experiment page and on the ECS page for the chosen experiment. The response holds every
// component, so switching component or pairs/front-ends redraws without a request.
import { h, replaceChildren } from '../dom.js';
import { getSuccessByEcs } from '../api.js';
import { byOptions, componentOptions, successEcsFigure, successEcsRows } from '../plots/success-ecs.js';
import { exportFileName } from '../plots/export.js';
import { latestFetch, plotPanel } from './plot-panel.js';

const byLabels = { pair: 'planner pairs', frontend: 'front-ends alone' };

// ctx: {id, go(changes), filters(view), fileParts(view)}.
export function successEcsSection(ctx) {
  const controlsEl = h('div', { class: 'controls', 'data-testid': 'success-ecs-controls' });
  const panel = plotPanel({ testid: 'success-ecs', className: 'success-ecs-plot' });
  const el = h('section', { class: 'panel', 'data-testid': 'success-vs-ecs' },
    h('h3', {}, 'Success against complexity'),
    h('p', { class: 'meta' }, 'Maps of each kind in bins of equal map counts along the component; the band is the 95 % Wilson interval of each bin\'s rate.'),
    controlsEl, panel.el);
  const fetchSuccess = latestFetch((query) => getSuccessByEcs(ctx.id, query));
  let data = null;

  function renderControls(view) {
    const p = view.params;
    const radio = (name, value, label) =>
      h('label', {}, h('input', { type: 'radio', name: `ecs-${name}`, value, checked: value === p[name], onchange: () => ctx.go({ [name]: value }) }), ` ${label} `);
    replaceChildren(controlsEl,
      h('span', { class: 'group' }, 'against: ', componentOptions.map((c) => radio('component', c, c))),
      h('span', { class: 'group' }, 'of: ', byOptions.map((b) => radio('by', b, byLabels[b]))));
  }

  async function load(view, { force = false } = {}) {
    const query = ctx.filters(view);
    const key = JSON.stringify(query);
    data = await fetchSuccess(query, { force });
    renderControls(view);
    const { component, by } = view.params;
    const figure = successEcsFigure(data, { component, by });
    figure.layout.uirevision = `${component}|${by}|${key}`;
    const without = data.without_ecs ? ` ${data.without_ecs} trials on maps without an ECS are not shown.` : '';
    await panel.draw(figure, {
      name: (ext) => exportFileName(ctx.id, 'success-vs-ecs', [['component', component], ['by', by], ...ctx.fileParts(view)], ext),
      rows: () => successEcsRows(data, { component, by }),
      empty: 'No trials with an ECS yet.',
      message: without.trim(),
    });
    el.dataset.component = component;
  }

  return {
    el,
    prefetch: (view) => fetchSuccess(ctx.filters(view)).catch(() => {}),
    async load(view, options) {
      try {
        await load(view, options);
      } catch (err) {
        panel.fail(err, ctx.errorNode?.(err));
      }
    },
    unmount: () => panel.unmount(),
  };
}
