// Figure builders: data -> {data, layout}, no DOM.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { clickedMapId, ecsScatterFigure, pointCount } from '../../../web/js/plots/ecs-scatter.js';
import { speedSeries, speedThrustFigure } from '../../../web/js/plots/speed-thrust.js';
import { failuresFigure } from '../../../web/js/plots/failures.js';
import { viridisRgb } from '../../../web/js/plots/palette.js';

const maps = [
  { id: 1, kind: 'maze', density: 0.2, clutter: 0.1, structure: 0.5, pairs_total: 4, pairs_succeeded: 3 },
  { id: 2, kind: 'obstacle', density: 0.05, clutter: 0.04, structure: 0.9, pairs_total: 4, pairs_succeeded: 4 },
  { id: 3, kind: 'maze', density: 0.3, clutter: 0.2, structure: 0.4, pairs_total: 4, pairs_succeeded: 0 },
];

test('ECS by kind: one trace per kind, one point per map; WebGL only for many points', () => {
  const f = ecsScatterFigure(maps, { colourBy: 'kind' });
  assert.deepEqual(f.data.map((t) => [t.type, t.name, t.x.length]), [['scatter', 'maze', 2], ['scatter', 'obstacle', 1]]);
  assert.equal(ecsScatterFigure(maps, { webglAbove: 2 }).data[0].type, 'scattergl');
  assert.equal(pointCount(f), 3);
  assert.deepEqual(f.data[0].customdata[1].slice(0, 2), [3, 'maze']);
  assert.equal(f.layout.xaxis.title.text, 'density');
});

test('ECS by pairs and in 3-D', () => {
  const f = ecsScatterFigure(maps, { colourBy: 'pairs', view: '3d' });
  assert.equal(f.data.length, 1);
  assert.equal(f.data[0].type, 'scatter3d');
  assert.deepEqual(f.data[0].z, [0.5, 0.9, 0.4]);
  assert.deepEqual(f.data[0].marker.color, [3, 4, 0]);
  assert.equal(f.data[0].marker.cmax, 4);
  assert.equal(f.layout.scene.zaxis.title.text, 'structure');
  assert.deepEqual(ecsScatterFigure(maps, { colourBy: 'structure' }).data[0].marker.color, [0.5, 0.9, 0.4]);
  assert.equal(clickedMapId({ points: [{ customdata: [2, 'obstacle'] }] }), 2);
  assert.equal(clickedMapId({}), null);
});

test('speed and thrust against time', () => {
  const traj = [[0, 0, 0, 0, 0, 0, 0, 14.7], [1, 1, 0, 0, 3, 4, 0, 20]];
  assert.deepEqual(speedSeries(traj), { t: [0, 1], speed: [0, 5], thrust: [14.7, 20] });
  const f = speedThrustFigure(traj, { vMax: 3, thrustMax: 31 });
  assert.equal(f.data.length, 4);
  assert.equal(f.data[1].yaxis, 'y2');
});

test('failures stack per pair; viridis ends', () => {
  const f = failuresFigure([
    { stage: 'backend', reason: 'infeasible', frontend: 'jps', backend: 'altro', count: 2 },
    { stage: 'backend', reason: 'infeasible', frontend: 'jps', backend: 'gcopter', count: 1 },
  ]);
  assert.equal(f.data.length, 2);
  assert.deepEqual(f.data[0].y, ['backend: infeasible']);
  assert.deepEqual(viridisRgb(0), [68, 1, 84]);
  assert.deepEqual(viridisRgb(1), [253, 231, 37]);
});
