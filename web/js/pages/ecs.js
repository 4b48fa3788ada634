// ECS page: every map's Environment Complexity Signature as a scatter (density vs clutter; or
// 3-D with structure), coloured by map kind, by pairs succeeded or by structure; hover names
// the map, a click opens it in the viewer. Above 5,000 maps the server answers cells of a grid
// instead of maps (plots/ecs-bins.js). One request (GET /api/ecs) draws the page; the
// experiment choices load after the plot is up. With an experiment chosen, its success against
// complexity is drawn below (pages/success-ecs-section.js). A read refused with 401 (a --private server)
// shows the token notice; the router mounts the page again once a token is saved.
import { h, replaceChildren } from '../dom.js';
import { getEcs, isUnauthorized, listExperiments } from '../api.js';
import { unauthorizedNotice } from '../token-control.js';
import { formatHash, mapLink, withParams } from '../state.js';
import { clickedMapId, colourOptions, ecsQuery, ecsScatterFigure, mapCount, pointCount } from '../plots/ecs-scatter.js';
import { purge, react } from '../plotly.js';
import { markDrawn } from '../perf.js';
import { successEcsSection } from './success-ecs-section.js';

const colourLabels = { kind: 'map kind', pairs: 'pairs succeeded', structure: 'structure' };

export function mount(root, initialView) {
  let view = initialView;
  let answer = null; // GET /api/ecs's body
  let loadedFor = null; // the query it answered (JSON)
  let drawnOnce = false;

  const plotEl = h('div', { class: 'plot ecs-plot', 'data-testid': 'ecs-plot' });
  const countEl = h('span', { class: 'count', 'data-testid': 'map-count' });
  const controlsEl = h('div', { class: 'controls' });
  const errorEl = h('div', { class: 'error', role: 'alert' });
  const experimentSelect = h('select', { name: 'experiment', onchange: (e) => go({ experiment: e.target.value ? Number(e.target.value) : null }) },
    h('option', { value: '' }, 'all maps'));

  root.append(h('section', { class: 'panel' },
    h('h2', {}, 'Environment Complexity Signature ', countEl),
    controlsEl, errorEl, plotEl));

  const go = (changes) => { location.hash = formatHash(withParams(view, changes)); };

  // The paper's main figure for the chosen experiment: success against each ECS component.
  let success = null; // {id, section}
  const successEl = h('div', { 'data-testid': 'ecs-success' });
  root.append(successEl);
  function drawSuccess() {
    const id = view.params.experiment;
    if (success?.id !== id) {
      success?.section.unmount();
      success = null;
      successEl.replaceChildren();
      if (id === null || id === undefined) return Promise.resolve();
      const section = successEcsSection({
        id, go, filters: () => ({}), fileParts: () => [],
        errorNode: (err) => (isUnauthorized(err) ? unauthorizedNotice(err, { then: 'the plot loads' }) : null),
      });
      successEl.append(section.el);
      success = { id, section };
    }
    return success.section.load(view);
  }

  function renderControls() {
    const radio = (name, value, label, current) =>
      h('label', {}, h('input', { type: 'radio', name, value, checked: value === current, onchange: () => go({ [name]: value }) }), ` ${label} `);
    replaceChildren(controlsEl,
      h('label', {}, 'experiment ', experimentSelect),
      h('span', { class: 'group' }, 'colour by: ', colourOptions.map((c) => radio('colour', c, colourLabels[c], view.params.colour))),
      h('span', { class: 'group' }, 'view: ', radio('view', '2d', '2-D', view.params.view), radio('view', '3d', '3-D', view.params.view)));
    experimentSelect.value = view.params.experiment ?? '';
  }

  async function draw() {
    try {
      const query = ecsQuery(view.params);
      // One point per map serves both views; cells are of one view's grid.
      const reusable = answer && !answer.binned && !query.view && JSON.parse(loadedFor).experimentId === query.experimentId;
      if (!reusable && loadedFor !== JSON.stringify(query)) {
        loadedFor = JSON.stringify(query);
        answer = await getEcs(query);
      }
      const figure = ecsScatterFigure(answer, { colourBy: view.params.colour, view: view.params.view });
      const points = pointCount(figure);
      const grid = answer.binned ? answer.grid.axes.join(' × ') : '';
      countEl.textContent = `— ${answer.binned ? answer.maps_total : answer.maps.length} maps${answer.binned ? ` (in ${points} cells of the ${grid} grid)` : ''}`;
      plotEl.dataset.points = String(points);
      plotEl.dataset.maps = String(mapCount(figure));
      plotEl.dataset.binned = figure.binned ? '1' : '0';
      await react(plotEl, figure);
      if (!drawnOnce) {
        drawnOnce = true;
        plotEl.on('plotly_click', (ev) => {
          const mapId = clickedMapId(ev);
          if (mapId !== null) location.hash = mapLink(mapId, { experiment: view.params.experiment });
        });
      }
      errorEl.textContent = '';
    } catch (err) {
      if (isUnauthorized(err)) replaceChildren(errorEl, unauthorizedNotice(err, { then: 'the scatter loads' }));
      else errorEl.textContent = err.message;
    }
  }

  renderControls();
  draw().then(() => {
    markDrawn('ecs');
    drawSuccess();
    listExperiments()
      .then((list) => {
        experimentSelect.append(...list.map((e) => h('option', { value: e.id }, `#${e.id} ${e.name ?? ''}`)));
        experimentSelect.value = view.params.experiment ?? '';
      })
      .catch(() => {});
  });

  return {
    update(next) {
      view = next;
      renderControls();
      draw().then(drawSuccess);
    },
    unmount() {
      purge(plotEl);
      success?.section.unmount();
    },
  };
}
