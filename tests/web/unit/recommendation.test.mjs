// "Which pair to fly here?": the table model of a GET /api/recommend answer, its formatting
// (success with its Wilson lower bound, means that are null when nothing succeeded), the
// caption, and the request the client sends.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  formatLowerBound, formatRate, formatSuccess, isEmptyRecommendation, recommendationCaption,
  recommendationTableModel,
} from '../../../web/js/tables/recommendation-table.js';
import { getRecommendation } from '../../../web/js/api.js';

const rec = {
  target: { density: 0.12, clutter: 0.3, structure: 0.5 },
  k: 20,
  neighbours: Array.from({ length: 20 }, (_, i) => ({ map_id: i + 1, kind: 'maze', distance: i / 50 })),
  radius: 0.38,
  pairs: [
    { frontend: 'jps', backend: 'gcopter', trials: 40, successes: 38, success_rate: 0.95, success_lower: 0.8348,
      collisions: 1, maps: 20, mean_compute_ms: 12.3, mean_duration_s: 9.1, mean_jerk: 45.0 },
    { frontend: 'rrtstar', backend: 'altro', trials: 40, successes: 30, success_rate: 0.75, success_lower: 0.5980,
      collisions: 0, maps: 20, mean_compute_ms: 310.4, mean_duration_s: 10.456, mean_jerk: 12.345 },
    { frontend: 'sst', backend: 'altro', trials: 3, successes: 0, success_rate: 0, success_lower: 0,
      collisions: 2, maps: 3, mean_compute_ms: null, mean_duration_s: null, mean_jerk: null },
  ],
};

const cell = (model, key) => model.rows.flatMap((r) => r.cells).find((c) => c.key === key);

test('one row per pair in the server\'s order, ranked from 1, display names', () => {
  const m = recommendationTableModel(rec);
  assert.equal(m.rows.length, 3);
  assert.deepEqual(m.rows.map((r) => r.cells[1].text), ['JPS + GCOPTER', 'RRT* + ALTRO', 'SST + ALTRO']);
  assert.deepEqual(m.rows.map((r) => r.cells[0].text), ['1', '2', '3']);
  assert.equal(cell(m, 'rec/jps/gcopter/rank').value, 1);
  assert.equal(m.header[0].length, m.rows[0].cells.length);
});

test('success rate with its lower bound; counts and means in the tables\' units', () => {
  const m = recommendationTableModel(rec);
  assert.equal(cell(m, 'rec/jps/gcopter/success').text, '95 % (≥ 83 %)');
  assert.equal(cell(m, 'rec/jps/gcopter/success').value, 0.95);
  assert.match(cell(m, 'rec/jps/gcopter/success').title, /38 of 40 trials/);
  assert.equal(cell(m, 'rec/rrtstar/altro/success').text, '75 % (≥ 59 %)');
  assert.equal(cell(m, 'rec/jps/gcopter/trials').text, '40');
  assert.equal(cell(m, 'rec/jps/gcopter/maps').text, '20');
  assert.equal(cell(m, 'rec/jps/gcopter/collisions').text, '1');
  assert.equal(cell(m, 'rec/jps/gcopter/mean_compute_ms').text, '12');
  assert.equal(cell(m, 'rec/rrtstar/altro/mean_duration_s').text, '10.46');
  assert.equal(cell(m, 'rec/rrtstar/altro/mean_jerk').text, '12.35');
});

test('a pair that never succeeded: 0 %, dashes for its means', () => {
  const m = recommendationTableModel(rec);
  assert.equal(cell(m, 'rec/sst/altro/success').text, '0 % (≥ 0 %)');
  for (const f of ['mean_compute_ms', 'mean_duration_s', 'mean_jerk']) {
    assert.equal(cell(m, `rec/sst/altro/${f}`).text, '–', f);
    assert.equal(cell(m, `rec/sst/altro/${f}`).value, null, f);
  }
  assert.equal(cell(m, 'rec/sst/altro/collisions').text, '2');
});

test('rates: 100 % only when all succeeded, the bound rounded down', () => {
  assert.equal(formatRate(1), '100 %');
  assert.equal(formatRate(0.996), '99 %');
  assert.equal(formatRate(0.003), '1 %');
  assert.equal(formatRate(0), '0 %');
  assert.equal(formatRate(null), '–');
  assert.equal(formatLowerBound(0.839), '83 %');
  assert.equal(formatLowerBound(0.9962), '99 %');
  assert.equal(formatLowerBound(0.83), '83 %'); // 0.83 * 100 is 82.99999…
  assert.equal(formatSuccess(0.5, null), '50 %');
});

test('caption: the neighbours found, the radius, the scope', () => {
  assert.equal(recommendationCaption(rec),
    'Based on the 20 nearest maps by ECS (radius 0.380) across all experiments in the database.');
  assert.equal(recommendationCaption({ ...rec, neighbours: rec.neighbours.slice(0, 1), radius: 0 }),
    'Based on the nearest map by ECS (radius 0.000) across all experiments in the database.');
  assert.equal(recommendationCaption(rec, { experimentId: 3 }),
    'Based on the 20 nearest maps by ECS (radius 0.380) in experiment #3.');
});

test('an empty database: no rows, the empty case', () => {
  const empty = { target: rec.target, k: 20, neighbours: [], radius: 0, pairs: [] };
  assert.equal(isEmptyRecommendation(empty), true);
  assert.equal(isEmptyRecommendation(rec), false);
  assert.equal(recommendationTableModel(empty).rows.length, 0);
  assert.equal(recommendationTableModel(null).rows.length, 0);
});

test('getRecommendation: by map or by ECS point, empty parameters left out', async () => {
  const calls = [];
  globalThis.fetch = async (url) => {
    calls.push(url);
    return new Response(JSON.stringify(rec), { status: 200, headers: { 'content-type': 'application/json' } });
  };
  assert.equal((await getRecommendation({ mapId: 7 })).pairs.length, 3);
  await getRecommendation({ mapId: 7, k: 50, experimentId: 2 });
  await getRecommendation({ density: 0.12, clutter: 0.3, structure: 0.5, k: 5 });
  assert.deepEqual(calls, [
    '/api/recommend?map_id=7',
    '/api/recommend?map_id=7&k=50&experiment_id=2',
    '/api/recommend?density=0.12&clutter=0.3&structure=0.5&k=5',
  ]);
});

test('getRecommendation: the server\'s 404 / 422 arrive as ApiError with its message', async () => {
  globalThis.fetch = async () => new Response(JSON.stringify({ error: { code: 'unprocessable', message: 'map 4 has no ECS' } }),
    { status: 422, headers: { 'content-type': 'application/json' } });
  await assert.rejects(getRecommendation({ mapId: 4 }), (err) => err.status === 422 && err.message === 'map 4 has no ECS');
});
