// The paper-beside-ours tables (from GET /api/experiments/{id}/paper) and the maps page's
// real-map set (crops of a stored scan as an experiment spec).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { paperMarksCaption, paperPerformanceModel, paperSuccessModel } from '../../../web/js/tables/paper-table.js';
import { buildRealSetSpec } from '../../../web/js/real-set.js';

const cell = (column, ours, lower, upper, paper, mark, successes = 5, trials = 10) =>
  ({ column, ours, lower, upper, paper, mark, successes, trials });

const comparison = {
  citation: 'Shao et al., Tables I and II',
  marks: { below: 1, consistent: 4, above: 1, no_data: 3 },
  success: [
    { map_kind: 'maze', frontend: 'jps', cells: [
      cell('frontend', 1, 0.7225, 1, 1, 'consistent', 10), cell('gcopter', 0.5, 0.2366, 0.7634, 0.871, 'below'),
      cell('altro', 0.9, 0.5958, 0.9821, 0.752, 'consistent', 9)] },
    { map_kind: 'maze', frontend: 'mpl', cells: [
      cell('frontend', 0.6, 0.5, 0.7, 0.187, 'above', 60, 100), cell('gcopter', 0.5, 0.2, 0.8, 0.187, 'consistent'),
      cell('altro', 0.5, 0.2, 0.8, 0.187, 'consistent')] },
    { map_kind: 'real', frontend: 'jps', cells: [
      cell('frontend', null, null, null, 1, 'no_data', 0, 0), cell('gcopter', null, null, null, 0.8, 'no_data', 0, 0),
      cell('altro', null, null, null, 0.916, 'no_data', 0, 0)] },
  ],
  performance: [
    { frontend: 'jps', metrics: [
      { metric: 'frontend_ms', backend: '', ours: 12.4, paper: 77, runs: 0 },
      { metric: 'total_ms', backend: 'gcopter', ours: 100, paper: 815, runs: 7 },
      { metric: 'duration_s', backend: 'gcopter', ours: 9.123, paper: 8.6, runs: 7 },
      { metric: 'jerk', backend: 'gcopter', ours: null, paper: 4.55, runs: 7 },
      { metric: 'tracking_cm', backend: 'gcopter', ours: 2.14, paper: 2.1, runs: 7 },
      { metric: 'rpm3_1e10', backend: 'gcopter', ours: 7.5, paper: 7.79, runs: 7 },
      { metric: 'total_ms', backend: 'altro', ours: null, paper: 115, runs: 0 },
    ] },
  ],
};

test('Table I beside the paper: intervals, marks and the paper column per cell', () => {
  const model = paperSuccessModel(comparison);
  assert.equal(model.rows.length, 3);
  const [jps] = model.rows;
  assert.deepEqual(jps.lead, { text: 'Maze', rowspan: 2 });
  const byKey = Object.fromEntries(model.rows.flatMap((r) => r.cells).filter((c) => c.key).map((c) => [c.key, c]));
  assert.equal(byKey['paper/maze/jps/gcopter/ours'].text, '50.0% [23.7, 76.3] ▼');
  assert.equal(byKey['paper/maze/jps/gcopter/ours'].mark, 'below');
  assert.equal(byKey['paper/maze/jps/gcopter/paper'].text, '87.1%');
  assert.equal(byKey['paper/maze/mpl/frontend/ours'].text, '60.0% [50.0, 70.0] ▲');
  assert.equal(byKey['paper/maze/mpl/frontend/ours'].best, true);
  assert.equal(byKey['paper/maze/jps/altro/ours'].text, '90.0% [59.6, 98.2]');
  assert.equal(byKey['paper/real/jps/frontend/ours'].text, '–');
  assert.match(byKey['paper/maze/jps/gcopter/ours'].title, /^5 of 10: significantly below/);
  assert.equal(model.rows[2].lead.text, 'Real');
});

test('Table II beside the paper: ours / paper in the paper units', () => {
  const model = paperPerformanceModel(comparison);
  assert.equal(model.rows.length, 2); // gcopter and altro rows of jps
  const byKey = Object.fromEntries(model.rows.flatMap((r) => r.cells).filter((c) => c.key).map((c) => [c.key, c]));
  assert.equal(byKey['paper/jps/gcopter/frontend_ms'].text, '12 / 77');
  assert.equal(byKey['paper/jps/gcopter/duration_s'].text, '9.12 / 8.60');
  assert.equal(byKey['paper/jps/gcopter/jerk'].text, '– / 4.55');
  assert.equal(byKey['paper/jps/gcopter/tracking_cm'].text, '2.1 / 2.1');
  assert.equal(byKey['paper/jps/gcopter/runs'].value, 7);
  assert.equal(byKey['paper/jps/altro/total_ms'].text, '– / 115');
  assert.equal(paperMarksCaption(comparison), '1 below · 4 consistent · 1 above · 3 without data');
  // The headers name the definition each column shows (docs/simulator.md).
  const headers = model.header[0].map((h) => h.text);
  assert.ok(headers.includes('Jerk² ∫‖j‖²dt'));
  assert.ok(headers.includes('Track. cm, time mean'));
  assert.ok(headers.includes('RPM³ ∫Σω³dt, rad/s, ×1e10'));
});

test('a real-map set from a stored scan becomes an experiment spec', () => {
  const form = { source: '12', count: '50', size: '20, 10, 5', yaw: true, minDensity: '0.02', seed: '3',
    frontends: ['jps', 'rrtstar'], backends: ['gcopter'] };
  const { spec, errors } = buildRealSetSpec(form);
  assert.deepEqual(errors, []);
  assert.deepEqual(spec.maps, [{ kind: 'real', source: 12, count: 50, size: [20, 10, 5], yaw: true, min_density: 0.02 }]);
  assert.equal(spec.seed, 3);
  assert.deepEqual(spec.frontends, ['jps', 'rrtstar']);
  const bad = buildRealSetSpec({ ...form, source: '', count: '0', size: '20,10', minDensity: '2', frontends: [] });
  assert.equal(bad.spec, null);
  assert.deepEqual(bad.errors.map((e) => e.field).sort(), ['count', 'frontends', 'minDensity', 'size', 'source']);
});
