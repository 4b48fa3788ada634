// The statistics behind the plots (web/js/plots/stats.js) against hand-computed values.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  axisType, binomialTwoSided, boxStats, ecdfSteps, mcnemarExact, quantile, signTest, spansDecades, wilson,
} from '../../../web/js/plots/stats.js';

const close = (a, b, eps = 1e-9, what = '') => assert.ok(Math.abs(a - b) <= eps, `${what} ${a} != ${b}`);

test('type-7 quantiles of 1..4 and of one value', () => {
  const x = [1, 2, 3, 4];
  assert.equal(quantile(x, 0), 1);
  assert.equal(quantile(x, 0.25), 1.75); // h = 3 * 0.25 = 0.75
  assert.equal(quantile(x, 0.5), 2.5);
  assert.equal(quantile(x, 0.75), 3.25);
  assert.equal(quantile(x, 1), 4);
  assert.equal(quantile([7], 0.9), 7);
  assert.equal(quantile([], 0.5), null);
});

test('box: quartiles, Tukey whiskers and outliers of an exact sample', () => {
  // 1..9 and 30: q1 = 3.25, median = 5.5, q3 = 7.75, IQR 4.5, fences -3.5 .. 14.5.
  const b = boxStats({ n: 10, mean: 7.5, exact: true, values: [1, 2, 3, 4, 5, 6, 7, 8, 9, 30] });
  assert.equal(b.q1, 3.25);
  assert.equal(b.median, 5.5);
  assert.equal(b.q3, 7.75);
  assert.equal(b.lowerfence, 1);
  assert.equal(b.upperfence, 9); // the largest value within 14.5
  assert.deepEqual(b.outliers, [30]);
  assert.equal(b.mean, 7.5);
  assert.equal(boxStats({ n: 0, values: [] }), null);
});

test('box of a sketch: its grid quartiles exactly, no outliers', () => {
  // The sketch of 0..1000 at p = i/200 is 0, 5, 10, ..., 1000.
  const values = Array.from({ length: 201 }, (_, i) => 5 * i);
  const b = boxStats({ n: 1001, mean: 500, exact: false, values });
  assert.equal(b.q1, 250);
  assert.equal(b.median, 500);
  assert.equal(b.q3, 750);
  assert.equal(b.lowerfence, 0);
  assert.equal(b.upperfence, 1000);
  assert.deepEqual(b.outliers, []);
  // Between grid points it interpolates the quantile function: p = 0.0025 -> 2.5.
  assert.equal(quantile(values, 0.0025), 2.5);
});

test('ECDF steps of an exact sample over every attempted trial', () => {
  // 3 successes (1, 2, 2) of 5 trials: steps to 1/5 at 1, 3/5 at 2; it ends at the success rate.
  const e = ecdfSteps({ n: 3, exact: true, values: [1, 2, 2] }, 5);
  assert.deepEqual(e.x, [1, 1, 2]);
  assert.deepEqual(e.y, [0, 0.2, 0.6]);
  assert.equal(e.shape, 'hv');
  assert.deepEqual(ecdfSteps({ n: 2, exact: true, values: [4, 9] }).y, [0, 0.5, 1]);
  assert.deepEqual(ecdfSteps({ n: 0, values: [] }, 4), { x: [], y: [], shape: 'hv' });
});

test('ECDF of a sketch: its grid points scaled to the attempted trials', () => {
  const e = ecdfSteps({ n: 800, exact: false, values: [0, 10, 20] }, 1000);
  assert.deepEqual(e.x, [0, 10, 20]);
  assert.deepEqual(e.y, [0, 0.4, 0.8]);
  assert.equal(e.shape, 'linear');
});

test('Wilson 95 % interval: hand-computed cases', () => {
  // 8 of 10: centre (0.8 + 1.92/10) / 1.384, half 1.96/1.384 * sqrt(0.016 + 0.0096) (z = 1.96).
  const w = wilson(8, 10);
  close(w.rate, 0.8);
  close(w.lower, 0.4901625, 1e-6, 'lower');
  close(w.upper, 0.9433178, 1e-6, 'upper');
  // 0 of 10: lower 0, upper z^2 / (n + z^2) = 3.8415 / 13.8415.
  const none = wilson(0, 10);
  assert.equal(none.lower, 0);
  close(none.upper, 0.2775328, 1e-6, 'upper of 0/10');
  close(wilson(10, 10).lower, 1 - 0.2775328, 1e-6, 'lower of 10/10');
  assert.equal(wilson(0, 0), null);
});

test('exact sign test and McNemar: known p-values', () => {
  // 9 wins, 1 loss: 2 * (1 + 10) / 1024.
  close(signTest(9, 1), 22 / 1024, 1e-15, '9:1');
  // 5:5 is as even as can be.
  assert.equal(signTest(5, 5), 1);
  // 0 wins, 6 losses: 2 / 64.
  close(signTest(0, 6), 2 / 64, 1e-15, '0:6');
  // n = 20, k = 5: 2 * (1 + 20 + 190 + 1140 + 4845 + 15504) / 2^20 = 0.041389...
  close(binomialTwoSided(5, 20), (2 * 21700) / 1048576, 1e-15, '5 of 20');
  close(mcnemarExact(2, 10), signTest(2, 10), 0, 'McNemar is the sign test on the discordant pairs');
  assert.equal(signTest(0, 0), 1);
  // Large n stays finite: 500,000 vs 501,000 (z ~ 1.0), p ~ 0.32.
  const p = signTest(500000, 501000);
  assert.ok(p > 0.3 && p < 0.34, `p = ${p}`);
  // 0:2000 is 2^-1999, below the smallest double: 0, never NaN.
  assert.equal(signTest(0, 2000), 0);
  // 0:1000 is 2^-999 = 1.87e-301, still representable.
  close(signTest(0, 1000) / (2 * 2 ** -1000), 1, 1e-9, '0:1000 relative to 2^-999');
});

test('log axis when positive values span two decades', () => {
  assert.equal(spansDecades([1, 50]), false);
  assert.equal(spansDecades([1, 100]), true);
  assert.equal(spansDecades([0, 1000]), false); // a zero cannot go on a log axis
  assert.equal(axisType('auto', [0.5, 400]), 'log');
  assert.equal(axisType('auto', [3, 4]), 'linear');
  assert.equal(axisType('linear', [0.5, 400]), 'linear');
  assert.equal(axisType('log', [3, 4]), 'log');
});
