// The study page's figures (web/js/pages/studies-figures.js) from a study as the API sends it,
// and the state routes of the studies pages.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  bestPreset, heldOutFigure, heldOutRows, historyFigure, historyRows, importanceFigure, tunedOwner,
} from '../../../web/js/pages/studies-figures.js';
import { formatHash, parseHash, studyLink } from '../../../web/js/state.js';

const history = [
  { number: 0, params: { range: 0.1 }, value: 0, best_value: 0, trials: 2, successes: 0, cost: null, state: 'done', experiment_id: 1 },
  { number: 1, params: { range: 2 }, value: 1.2, best_value: 1.2, trials: 2, successes: 2, cost: 5, state: 'done', experiment_id: 2 },
  { number: 2, params: { range: 0.3 }, value: null, best_value: 1.2, trials: 0, successes: 0, cost: null, state: 'running', experiment_id: 3 },
];

test('the history draws finished trials and the best so far as a step line', () => {
  const { data } = historyFigure(history);
  assert.deepEqual(data[0].x, [0, 1]);
  assert.deepEqual(data[0].y, [0, 1.2]);
  assert.deepEqual(data[1].y, [0, 1.2]);
  assert.equal(data[1].line.shape, 'hv');
  const rows = historyRows(history);
  assert.equal(rows.length, 3);
  assert.equal(rows[1].param_range, 2);
});

test('importances are bars, largest on top', () => {
  const { data } = importanceFigure({ range: 0.7, goal_bias: 0.3 });
  assert.deepEqual(data[0].y, ['goal_bias', 'range']);
  assert.deepEqual(data[0].x, [0.3, 0.7]);
});

test('the held-out bars carry the Wilson interval as asymmetric error bars', () => {
  const held = {
    start: { params: { range: 0.1 }, trials: 10, successes: 2, rate: 0.2, wilson95: [0.057, 0.51], cost: null, experiment_id: 4 },
    tuned: { params: { range: 2 }, trials: 10, successes: 9, rate: 0.9, wilson95: [0.596, 0.982], cost: 5, experiment_id: 5 },
  };
  const [bars] = heldOutFigure(held).data;
  assert.deepEqual(bars.x, ['start', 'tuned']);
  assert.deepEqual(bars.y, [0.2, 0.9]);
  bars.error_y.array.forEach((up, i) => assert.ok(Math.abs(up + bars.y[i] - [0.51, 0.982][i]) < 1e-12));
  bars.error_y.arrayminus.forEach((down, i) => assert.ok(Math.abs(bars.y[i] - down - [0.057, 0.596][i]) < 1e-12));
  assert.equal(heldOutRows(null).length, 0);
});

test('use the best parameters: the study\'s front-end with its best values as frontend_params', () => {
  const preset = bestPreset({ id: 4, name: 's', request: { frontend: 'rrtstar', backend: null }, best: { params: { range: 2 } } });
  assert.deepEqual(preset.frontends, ['rrtstar']);
  assert.deepEqual(preset.backends, []);
  assert.deepEqual(JSON.parse(preset.extra), { frontend_params: { rrtstar: { range: 2 } } });
});

test('use the best parameters of a two-planner study fills each planner its own', () => {
  const request = { frontend: 'rrtstar', backend: 'gcopter' };
  const best = { params: { range: 2, 'gcopter.rho': 50, 'rrtstar.goal_bias': 0.2 } };
  const preset = bestPreset({ id: 5, name: 'pair', request, best });
  assert.deepEqual(preset.frontends, ['rrtstar']);
  assert.deepEqual(preset.backends, ['gcopter']);
  assert.deepEqual(JSON.parse(preset.extra), {
    frontend_params: { rrtstar: { range: 2, goal_bias: 0.2 } },
    backend_params: { gcopter: { rho: 50 } },
  });
  // A dot that names no planner of the pair stays the front-end's parameter name.
  assert.deepEqual(tunedOwner('a.b', request), { group: 'frontend_params', planner: 'rrtstar', param: 'a.b' });
});

test('studies routes round-trip through the URL', () => {
  assert.equal(studyLink(4), '#/studies/4');
  assert.deepEqual(parseHash('#/studies/4'), { page: 'study', id: 4, params: {} });
  assert.equal(formatHash(parseHash('#/studies')), '#/studies');
});
