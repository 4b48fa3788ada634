// Tables I and II from a Summary: the numbers, their formatting and the best-per-column marks.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { successTableModel } from '../../../web/js/tables/success-table.js';
import { performanceTableModel } from '../../../web/js/tables/performance-table.js';
import { failuresTableModel } from '../../../web/js/tables/failures-table.js';
import { formatCm, formatMs, formatPercent, formatRpm3 } from '../../../web/js/format.js';

const summary = {
  experiment_id: 1, trials: 40,
  success: [
    { map_kind: 'maze', frontend: 'jps', frontend_success: 1.0, runs: 10, total_success: { gcopter: 0.871, altro: 0.752 } },
    { map_kind: 'maze', frontend: 'rrtstar', frontend_success: 0.998, runs: 10, total_success: { gcopter: 0.991, altro: 0.812 } },
    { map_kind: 'obstacle', frontend: 'jps', frontend_success: 1.0, runs: 10, total_success: { gcopter: 0.698, altro: 0.895 } },
    { map_kind: 'obstacle', frontend: 'rrtstar', frontend_success: 0.5, runs: 10, total_success: { gcopter: null, altro: 0.96 } },
  ],
  performance: [
    { frontend: 'jps', frontend_ms: 77, backends: {
      gcopter: { runs: 9, total_ms: 815, duration_s: 8.6, jerk_integral: 4.55, tracking_error_m: 0.021, rotor_cubed_integral: 7.79e10 },
      altro: { runs: 9, total_ms: 115, duration_s: 10.31, jerk_integral: 2.99, tracking_error_m: 0.013, rotor_cubed_integral: 11.13e10, rpm3_mean: 1.08e10 } } },
    { frontend: 'rrtstar', frontend_ms: 109, backends: {
      gcopter: { runs: 9, total_ms: 479, duration_s: 8.45, jerk_integral: 4.47, tracking_error_m: 0.021, rotor_cubed_integral: 5.4e10 },
      altro: null } },
  ],
  failures: [
    { stage: 'backend', reason: 'infeasible', frontend: 'jps', backend: 'altro', count: 2 },
    { stage: 'frontend', reason: 'timeout', frontend: 'rrtstar', backend: 'gcopter', count: 5 },
  ],
};

const cell = (model, key) => model.rows.flatMap((r) => r.cells).find((c) => c.key === key);

test('Table I: one row per (map kind, front-end), rates as percents', () => {
  const m = successTableModel(summary);
  assert.deepEqual(m.backends, ['gcopter', 'altro']);
  assert.equal(m.rows.length, 4);
  assert.equal(m.rows[0].lead.text, 'Maze');
  assert.equal(m.rows[0].lead.rowspan, 2);
  assert.equal(m.rows[1].lead, null);
  assert.equal(cell(m, 'success/maze/jps/total/gcopter').text, '87.1%');
  assert.equal(cell(m, 'success/obstacle/rrtstar/total/gcopter').text, '–');
  assert.equal(formatPercent(0.998), '99.8%');
});

test('Table I: best per column within each map kind', () => {
  const m = successTableModel(summary);
  assert.equal(cell(m, 'success/maze/rrtstar/total/gcopter').best, true);
  assert.equal(cell(m, 'success/maze/jps/total/gcopter').best, undefined);
  assert.equal(cell(m, 'success/maze/jps/frontend_success').best, true);
  assert.equal(cell(m, 'success/obstacle/jps/total/gcopter').best, true); // the other is null
  assert.equal(cell(m, 'success/obstacle/rrtstar/total/altro').best, true);
});

test('Table II: paper units, lowest per column best, missing back-ends as dashes', () => {
  const m = performanceTableModel(summary);
  // The headers say which definition each column shows.
  const headers = m.header[0].map((h) => h.text);
  assert.ok(headers.includes('Avg. RPM³ ∫Σω³dt, ω in rad/s (×10¹⁰)'));
  assert.ok(headers.includes('Avg. traj. jerk sq. ∫‖j‖²dt (m²/s⁵)'));
  assert.ok(headers.some((h) => h.startsWith('Avg. tracking error, time mean')));
  assert.equal(cell(m, 'perf/jps/frontend_ms').text, '77');
  assert.equal(cell(m, 'perf/jps/frontend_ms').best, true);
  assert.equal(cell(m, 'perf/jps/gcopter/tracking_error_m').text, '2.1');
  assert.equal(cell(m, 'perf/jps/altro/rotor_cubed_integral').text, '11.13');
  assert.ok(headers.some((h) => h.startsWith('Energy per flight second')));
  assert.equal(cell(m, 'perf/jps/altro/rpm3_mean').text, '1.08');
  assert.equal(cell(m, 'perf/jps/gcopter/rpm3_mean').text, '–'); // not in that row's stats
  assert.equal(cell(m, 'perf/rrtstar/gcopter/total_ms').best, true);
  assert.equal(cell(m, 'perf/rrtstar/altro/total_ms').text, '–');
  assert.equal(cell(m, 'perf/jps/altro/total_ms').best, true); // the only number in its column
  assert.equal(formatMs(3.14), '3.1');
  assert.equal(formatCm(0.0205), '2.1');
  assert.equal(formatRpm3(null), '–');
});

test('failures sorted by count with their share', () => {
  const m = failuresTableModel(summary);
  assert.equal(m.rows[0].cells[1].text, 'timeout');
  assert.equal(m.rows[0].cells[4].text, '12.5%');
});
