// The figure builders for distributions, success against complexity and paired comparisons,
// and the export names and CSV, on hand-made API answers.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { boxRows, distributionFigure, ecdfFigure, ecdfRows, groupLabel } from '../../../web/js/plots/distributions.js';
import { successEcsFigure, successEcsRows } from '../../../web/js/plots/success-ecs.js';
import { clickedPair, pairedFigure, pairedModel, pairedRows } from '../../../web/js/plots/paired.js';
import { exportFileName, toCsv } from '../../../web/js/plots/export.js';
import { metricLabel, pairKey, parsePairKey } from '../../../web/js/plots/labels.js';

const close = (a, b, eps = 1e-6) => assert.ok(Math.abs(a - b) <= eps, `${a} != ${b}`);

// Two pairs; JPS + GCOPTER: 4 of 5 succeeded (values 1, 2, 3, 100), 1 failed at 7 ms.
const dist = {
  metric: 'total_ms', unit: 'ms', sketch_size: 201,
  groups: [
    { frontend: 'jps', backend: 'gcopter', trials: 5, successes: 4, ok: { n: 4, mean: 26.5, exact: true, values: [1, 2, 3, 100] }, failed: { n: 1, mean: 7, exact: true, values: [7] } },
    { frontend: 'rrtstar', backend: 'gcopter', trials: 2, successes: 2, ok: { n: 2, mean: 5, exact: true, values: [4, 6] }, failed: { n: 0, mean: null, exact: true, values: [] } },
  ],
};

test('box plot: one trace of successful trials, one of failed ones, from the quartiles', () => {
  const f = distributionFigure(dist, { style: 'box' });
  const [ok, , failed] = f.data; // ok, its outliers, failed
  assert.equal(ok.type, 'box');
  assert.deepEqual(ok.x, [groupLabel(dist.groups[0]), groupLabel(dist.groups[1])]);
  // 1, 2, 3, 100: q1 = 1.75, median = 2.5, q3 = 27.25; IQR 25.5, so the whisker ends at 3
  // (the largest value within 27.25 + 38.25) and 100 is an outlier.
  assert.deepEqual(ok.q1, [1.75, 4.5]);
  assert.deepEqual(ok.median, [2.5, 5]);
  assert.deepEqual(ok.q3, [27.25, 5.5]);
  assert.deepEqual(ok.upperfence, [3, 6]);
  assert.deepEqual(ok.lowerfence, [1, 4]);
  assert.deepEqual(ok.mean, [26.5, 5]);
  assert.deepEqual([f.data[1].type, f.data[1].y], ['scatter', [100]]); // the outlier
  assert.equal(failed.type, 'box');
  assert.deepEqual(failed.x, [groupLabel(dist.groups[0])]); // rrtstar had no failures
  assert.equal(failed.marker.color, '#d62728');
  assert.equal(groupLabel(dist.groups[0]), 'JPS + GCOPTER<br>4 ok · 1 failed');
  // 1 .. 100 spans two decades: log axis on auto; linear when asked.
  assert.equal(f.layout.yaxis.type, 'log');
  assert.equal(distributionFigure(dist, { scale: 'linear' }).layout.yaxis.type, 'linear');
  assert.equal(f.layout.yaxis.title.text, 'total compute time (ms)');
});

test('box outliers are drawn for exact samples', () => {
  const d = { metric: 'x', groups: [{ frontend: 'a', backend: 'b', trials: 10, successes: 10, ok: { n: 10, exact: true, values: [1, 2, 3, 4, 5, 6, 7, 8, 9, 30] }, failed: { n: 0, values: [] } }] };
  const f = distributionFigure(d);
  assert.equal(f.data.length, 2);
  assert.deepEqual(f.data[1].y, [30]);
});

test('violins: successful trials on one side, failed on the other', () => {
  const f = distributionFigure(dist, { style: 'violin' });
  assert.deepEqual(f.data.map((t) => [t.type, t.side, t.y.length]), [['violin', 'positive', 4], ['violin', 'negative', 1], ['violin', 'positive', 2]]);
  assert.deepEqual(f.data.map((t) => t.showlegend), [true, true, false]);
});

test('box rows are the CSV of the box plot', () => {
  const rows = boxRows(dist);
  assert.deepEqual(rows.map((r) => [r.frontend, r.outcome, r.n, r.median]), [['jps', 'ok', 4, 2.5], ['jps', 'failed', 1, 7], ['rrtstar', 'ok', 2, 5]]);
});

test('ECDF: one curve per pair ending at its success rate', () => {
  const f = ecdfFigure(dist);
  assert.equal(f.data.length, 2);
  assert.deepEqual(f.data[0].x, [1, 1, 2, 3, 100]);
  assert.deepEqual(f.data[0].y, [0, 0.2, 0.4, 0.6, 0.8]); // 4 of 5 trials
  assert.equal(f.data[0].line.shape, 'hv');
  assert.equal(f.data[0].name, 'JPS + GCOPTER (4/5)');
  assert.deepEqual(f.data[1].y, [0, 0.5, 1]);
  assert.equal(f.layout.xaxis.type, 'log');
  assert.equal(ecdfRows(dist).length, 8);
});

// Two maze bins of clutter; JPS + GCOPTER 9/10 then 2/10; JPS alone 10/10 then 5/10.
const ecs = {
  bins: 2, components: ['density', 'clutter', 'structure'],
  kinds: [{
    map_kind: 'maze', maps: 20,
    components: {
      clutter: {
        edges: [0.1, 0.2, 0.4], maps: [10, 10], x: [0.15, 0.3],
        pairs: [{ frontend: 'jps', backend: 'gcopter', trials: [10, 10], successes: [9, 2] }],
        frontends: [{ frontend: 'jps', tasks: [10, 10], successes: [10, 5] }],
      },
    },
  }, {
    map_kind: 'obstacle', maps: 3,
    components: { clutter: { edges: [0.05, 0.05], maps: [3], x: [0.05], pairs: [{ frontend: 'jps', backend: 'gcopter', trials: [0], successes: [0] }], frontends: [] } },
  }],
};

test('success against clutter: rate and Wilson band per bin, one panel per map kind', () => {
  const f = successEcsFigure(ecs, { component: 'clutter' });
  // Per series and kind: the band (upper bounds out, lower bounds back), the rate line.
  assert.equal(f.data.length, 4);
  const [band, line] = f.data;
  assert.deepEqual(line.x, [0.15, 0.3]);
  assert.deepEqual(line.y, [0.9, 0.2]);
  assert.deepEqual(band.x, [0.15, 0.3, 0.3, 0.15]);
  close(band.y[0], 0.9821238); // Wilson 9/10, upper
  close(band.y[1], 0.5098375); // Wilson 2/10, upper
  close(band.y[2], 0.0566821); // Wilson 2/10, lower
  close(band.y[3], 0.5958499); // Wilson 9/10, lower
  assert.equal(band.fill, 'toself');
  assert.equal(line.showlegend, true);
  assert.equal(f.data[3].showlegend, false); // the same pair in the second panel
  assert.equal(f.data[3].xaxis, 'x2');
  assert.deepEqual(f.data[3].y, [null]); // a bin without trials has no rate
  assert.deepEqual(f.data[2].x, []); // nor a band
  assert.deepEqual(f.layout.annotations.map((a) => a.text), ['Maze (20 maps)', 'Obstacle (3 maps)']);
  assert.equal(f.layout.xaxis2.title.text, 'clutter');
  const fe = successEcsFigure(ecs, { component: 'clutter', by: 'frontend' });
  assert.deepEqual(fe.data[1].y, [1, 0.5]);
  assert.equal(fe.data[1].name, 'JPS (front-end)');
  assert.equal(successEcsFigure(ecs, { component: 'density' }).data.length, 0);
});

test('success rows are the CSV of the figure', () => {
  const rows = successEcsRows(ecs, { component: 'clutter' });
  assert.equal(rows.length, 3);
  assert.deepEqual(Object.keys(rows[0]), ['map_kind', 'component', 'series', 'bin', 'from', 'to', 'x', 'maps', 'trials', 'successes', 'rate', 'lower', 'upper']);
  assert.deepEqual([rows[1].from, rows[1].to, rows[1].trials, rows[1].successes, rows[1].rate], [0.2, 0.4, 10, 2, 0.2]);
  assert.equal(rows[2].rate, null);
});

const paired = {
  a: { frontend: 'jps', backend: 'gcopter' }, b: { frontend: 'rrtstar', backend: 'gcopter' },
  metric: 'total_ms', unit: 'ms', tie: 0.01, problems: 14,
  success: { both: 10, a_only: 3, b_only: 0, neither: 1 },
  compared: 10, a_better: 9, ties: 0, b_better: 1,
  points: { sampled: false, a: [1, 2, 5], b: [2, 2.01, 4], map_id: [7, 7, 8], a_trial: [1, 3, 5], b_trial: [2, 4, 6], outcome: ['a', 'tie', 'b'] },
};

test('paired scatter: one trace per outcome and the diagonal', () => {
  const f = pairedFigure(paired);
  assert.deepEqual(f.data.map((t) => t.name), ['JPS + GCOPTER better', 'tie', 'RRT* + GCOPTER better', 'y = x']);
  assert.deepEqual([f.data[0].x, f.data[0].y], [[1], [2]]);
  assert.deepEqual(f.data[3].x, [1, 5]);
  assert.deepEqual(f.data[3].y, [1, 5]);
  assert.equal(f.layout.xaxis.title.text, 'JPS + GCOPTER: total compute time (ms)');
  assert.deepEqual(clickedPair({ points: [{ customdata: [8, 5, 6] }] }), { mapId: 8, trials: [5, 6] });
});

test('paired model: exact sign test 9:1 and McNemar 3:0', () => {
  const m = pairedModel(paired);
  close(m.metric.p, 22 / 1024, 1e-12);
  close(m.success.p, 0.25, 1e-12); // 2 * (1/2)^3
  assert.equal(m.metric.text, '0.0215');
  assert.match(m.caption, /^14 problems attempted by both; on the 10 both solved, JPS \+ GCOPTER was better on 9/);
  assert.deepEqual(pairedRows(paired)[1], { map_id: 7, a_pair: 'jps/gcopter', a_trial: 3, a_value: 2, b_pair: 'rrtstar/gcopter', b_trial: 4, b_value: 2.01, better: 'tie' });
});

test('export names carry the filters; CSV quotes and defuses formulas', () => {
  assert.equal(exportFileName(3, 'distribution', [['metric', 'total_ms'], ['kind', 'maze'], ['frontend', ''], ['backend', 'gcopter']], 'png'),
    'experiment-3_distribution_metric-total_ms_kind-maze_backend-gcopter.png');
  assert.equal(exportFileName(3, 'paired', [['a', 'jps/gcopter']], 'csv'), 'experiment-3_paired_a-jps-gcopter.csv');
  assert.equal(toCsv([{ a: 1, b: 'x,y' }, { a: null, b: '=1+2', c: true }]), 'a,b,c\n1,"x,y",\n,\'=1+2,true\n');
  assert.equal(toCsv([{ v: -0.5 }]), 'v\n-0.5\n'); // numbers are never prefixed
});

test('labels and pair keys', () => {
  assert.equal(metricLabel('rpm3_mean', '(rad/s)^3'), 'energy (mean RPM³) ((rad/s)^3)');
  assert.equal(metricLabel('new_metric', 'm'), 'new_metric (m)');
  assert.equal(pairKey({ frontend: 'jps', backend: 'altro' }), 'jps/altro');
  assert.deepEqual(parsePairKey('jps/altro'), { frontend: 'jps', backend: 'altro' });
  assert.equal(parsePairKey('jps'), null);
  assert.equal(parsePairKey(''), null);
});
