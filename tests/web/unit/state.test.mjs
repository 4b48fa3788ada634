// URL state round trips: a shared link must reopen exactly the same view.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { formatHash, parseHash, mapLink, mapsLink, experimentLink, experimentsLink, withParams } from '../../../web/js/state.js';

test('parses each route with its defaults', () => {
  assert.deepEqual(parseHash('#/experiments'), { page: 'experiments', id: null, params: { map: [] } });
  assert.deepEqual(parseHash('#/experiments?map=7,8').params, { map: [7, 8] });
  assert.deepEqual(parseHash('#/experiments/3?kind=maze'), {
    page: 'experiment',
    id: 3,
    params: {
      kind: 'maze', frontend: '', backend: '',
      metric: 'total_ms', dist: 'box', scale: 'auto', component: 'clutter', by: 'pair', a: '', b: '', pmetric: 'total_ms',
    },
  });
  assert.deepEqual(parseHash('#/ecs'), {
    page: 'ecs', id: null, params: { experiment: null, colour: 'kind', view: '2d', component: 'clutter', by: 'pair', binned: false },
  });
  const map = parseHash('#/maps/7?trials=12,15&corridors=1');
  assert.equal(map.page, 'map');
  assert.equal(map.id, 7);
  assert.deepEqual(map.params.trials, [12, 15]);
  assert.equal(map.params.corridors, true);
  assert.equal(map.params.paths, true);
  assert.deepEqual(parseHash('#/maps'), { page: 'maps', id: null, params: { kind: '', offset: 0 } });
  assert.deepEqual(parseHash('#/maps?kind=real&offset=25').params, { kind: 'real', offset: 25 });
});

test('unknown routes, bad ids and unknown params fall back safely', () => {
  assert.equal(parseHash('').page, 'experiments');
  assert.equal(parseHash('#/nowhere/9').page, 'experiments');
  assert.equal(parseHash('#/maps/abc').page, 'experiments');
  assert.deepEqual(parseHash('#/ecs?bogus=1&experiment=x').params.experiment, null);
});

test('formatHash inverts parseHash and omits defaults', () => {
  for (const h of [
    '#/experiments',
    '#/experiments?map=7',
    '#/experiments?map=7,12',
    '#/experiments/3',
    '#/experiments/3?kind=maze&frontend=jps&backend=gcopter',
    '#/experiments/3?metric=backend_ms&dist=violin&scale=log&component=density&by=frontend&a=jps/gcopter&b=mpl/altro&pmetric=duration_s',
    '#/ecs?experiment=2&component=structure&by=frontend',
    '#/ecs?experiment=2&colour=pairs&view=3d',
    '#/ecs?experiment=2&colour=pairs&view=3d&binned=1',
    '#/maps/7?experiment=3&trials=12,15&selected=12&corridors=1&speed=1&paths=0',
    '#/maps/7?k=50',
    '#/maps',
    '#/maps?kind=real&offset=25',
  ]) {
    assert.equal(formatHash(parseHash(h)), h);
  }
  assert.equal(formatHash(parseHash('#/ecs?colour=kind&view=2d')), '#/ecs');
  assert.equal(formatHash(parseHash('#/maps/7?k=20')), '#/maps/7'); // the recommendation's default k
});

test('link helpers and withParams', () => {
  assert.equal(mapLink(5, { experiment: 2, trials: [1, 2] }), '#/maps/5?experiment=2&trials=1,2');
  assert.equal(experimentLink(4), '#/experiments/4');
  // The map page's "run an experiment on this map"; no map = the plain list.
  assert.equal(experimentsLink({ map: [7] }), '#/experiments?map=7');
  assert.equal(experimentsLink(), '#/experiments');
  assert.equal(mapsLink(), '#/maps');
  assert.equal(mapsLink({ kind: 'maze', offset: 0 }), '#/maps?kind=maze');
  const v = withParams(parseHash('#/experiments/4'), { kind: 'obstacle' });
  assert.equal(formatHash(v), '#/experiments/4?kind=obstacle');
});
