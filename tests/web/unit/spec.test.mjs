// The form -> spec builder: what passes goes to the server as the runner's spec; what fails
// names the form field.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { buildSpec, defaultForm, defaultMapSet, parseIdList, trialCount } from '../../../web/js/spec.js';

const planners = {
  frontends: [{ name: 'jps', params: [] }, { name: 'rrtstar', params: [] }],
  backends: [{ name: 'gcopter', params: [] }, { name: 'altro', params: [] }],
  generators: [
    { kind: 'maze', params: [
      { name: 'p', default: 0.3, min: 0, max: 1, integer: false },
      { name: 'cells_x', default: 10, min: 2, max: 100, integer: true },
    ] },
    { kind: 'obstacle', params: [{ name: 'cylinders', default: 10, min: 0, max: 200, integer: true }] },
  ],
};

const form = (changes = {}) => ({
  ...defaultForm(),
  mapSets: [{ kind: 'maze', count: '2', params: { p: { lo: '0.1', hi: '0.5' }, cells_x: { lo: '8', hi: '' } } }],
  frontends: ['jps'],
  backends: ['gcopter', 'altro'],
  ...changes,
});

test('a good form becomes the runner spec', () => {
  const { spec, errors } = buildSpec(form({ name: 'smoke', seed: '7', problemsPerMap: '3' }), planners);
  assert.deepEqual(errors, []);
  assert.deepEqual(spec, {
    name: 'smoke', seed: 7,
    maps: [{ kind: 'maze', count: 2, params: { p: [0.1, 0.5], cells_x: 8 } }],
    problems_per_map: 3, frontends: ['jps'], backends: ['gcopter', 'altro'],
    budget_ms: 200,
  });
  assert.equal(trialCount(spec), 2 * 3 * 1 * 2);
});

test('iteration budgets, equal range ends and the extra JSON', () => {
  const { spec } = buildSpec(form({
    budgetMode: 'iters', budget: '5000',
    mapSets: [{ kind: 'maze', count: '1', params: { p: { lo: '0.2', hi: '0.2' } } }],
    extra: '{"threads": 2, "frontend_params": {"jps": {}}}',
  }), planners);
  assert.equal(spec.budget_iters, 5000);
  assert.equal(spec.budget_ms, undefined);
  assert.deepEqual(spec.maps[0].params, { p: 0.2 });
  assert.equal(spec.threads, 2);
  assert.deepEqual(spec.frontend_params, { jps: {} });
});

test('bad values name their field', () => {
  const fields = (f) => buildSpec(f, planners).errors.map((e) => e.field);
  assert.deepEqual(fields(form({ seed: '-1' })), ['seed']);
  assert.deepEqual(fields(form({ seed: '1.5' })), ['seed']);
  assert.deepEqual(fields(form({ frontends: [] })), ['frontends']);
  assert.deepEqual(fields(form({ backends: ['nope'] })), ['backends']);
  assert.deepEqual(fields(form({ mapSets: [] })), ['maps']);
  assert.deepEqual(fields(form({ mapSets: [{ kind: 'maze', count: '0', params: {} }] })), ['maps[0].count']);
  assert.deepEqual(fields(form({ mapSets: [{ kind: 'maze', count: '1', params: { p: { lo: '2', hi: '' } } }] })), ['maps[0].params.p']);
  assert.deepEqual(fields(form({ mapSets: [{ kind: 'maze', count: '1', params: { p: { lo: '0.5', hi: '0.1' } } }] })), ['maps[0].params.p']);
  assert.deepEqual(fields(form({ mapSets: [{ kind: 'maze', count: '1', params: { cells_x: { lo: '3.5', hi: '' } } }] })), ['maps[0].params.cells_x']);
  assert.deepEqual(fields(form({ mapSets: [{ kind: 'lava', count: '1', params: {} }] })), ['maps[0].kind']);
  assert.deepEqual(fields(form({ extra: '{oops' })), ['extra']);
  assert.deepEqual(fields(form({ extra: '[1]' })), ['extra']);
  assert.deepEqual(fields(form({ budget: '' })), ['budget']);
  assert.equal(buildSpec(form({ seed: 'x' }), planners).spec, null);
});

// Stored maps (kind db): the ids of the database rows, no count or params.
const stored = (ids, more = []) => form({ mapSets: [{ kind: 'db', count: '1', params: {}, ids }, ...more] });

test('a stored map set becomes {"kind":"db","ids":[...]}', () => {
  const { spec, errors } = buildSpec(stored([12, 13, 12]), planners);
  assert.deepEqual(errors, []);
  assert.deepEqual(spec.maps, [{ kind: 'db', ids: [12, 13] }]); // a repeated id runs once
  // 2 maps x 1 problem x 1 front-end x 2 back-ends; the ids count, not the untouched count field.
  assert.equal(trialCount(spec), 2 * 1 * 1 * 2);
  assert.equal(trialCount({ ...spec, problems_per_map: 3 }), 2 * 3 * 1 * 2);
});

test('stored and generated sets together; the count adds both', () => {
  const { spec, errors } = buildSpec(stored([5], [{ kind: 'obstacle', count: '3', params: {} }]), planners);
  assert.deepEqual(errors, []);
  assert.deepEqual(spec.maps, [{ kind: 'db', ids: [5] }, { kind: 'obstacle', count: 3 }]);
  assert.equal(trialCount(spec), (1 + 3) * 2);
  // The server's canonical spec carries both count and ids for a db set: counted once.
  assert.equal(trialCount({ ...spec, maps: [{ kind: 'db', count: 1, ids: [5] }] }), 2);
});

test('a stored set with no map chosen is an error naming it', () => {
  for (const ids of [[], undefined]) {
    const { spec, errors } = buildSpec(stored(ids), planners);
    assert.equal(spec, null);
    assert.deepEqual(errors.map((e) => e.field), ['maps[0].ids']);
    assert.match(errors[0].message, /map set 1: choose at least one stored map/);
  }
  const second = buildSpec(form({ mapSets: [{ kind: 'maze', count: '1', params: {} }, defaultMapSet('db')] }), planners);
  assert.deepEqual(second.errors.map((e) => e.field), ['maps[1].ids']);
  assert.deepEqual(buildSpec(stored([0, 2.5]), planners).errors.map((e) => e.field), ['maps[0].ids']);
});

test('the URL\'s map ids open a stored set', () => {
  const set = defaultMapSet('db', [7]);
  assert.deepEqual(buildSpec(form({ mapSets: [set] }), planners).spec.maps, [{ kind: 'db', ids: [7] }]);
});

test('typed ids: lists, ranges and mistakes', () => {
  assert.deepEqual(parseIdList('12, 40-42 7 12'), { ids: [12, 40, 41, 42, 7] });
  assert.deepEqual(parseIdList('  '), { ids: [] });
  for (const bad of ['x', '0', '5-3', '-4', '1.5']) assert.ok(parseIdList(bad).error, bad);
  assert.match(parseIdList('1-1000000000').error, /more than/);
});
