// Figure builders: data -> {data, layout}, no DOM.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { clickedMapId, ecsQuery, ecsScatterFigure, mapCount, pointCount } from '../../../web/js/plots/ecs-scatter.js';
import { cellKinds, mergeKinds, placedMaps } from '../../../web/js/plots/ecs-bins.js';
import { speedSeries, speedThrustFigure } from '../../../web/js/plots/speed-thrust.js';
import { failuresFigure } from '../../../web/js/plots/failures.js';
import { viridisRgb } from '../../../web/js/plots/palette.js';

const maps = [
  { id: 1, kind: 'maze', density: 0.2, clutter: 0.1, structure: 0.5, pairs_total: 4, pairs_succeeded: 3 },
  { id: 2, kind: 'obstacle', density: 0.05, clutter: 0.04, structure: 0.9, pairs_total: 4, pairs_succeeded: 4 },
  { id: 3, kind: 'maze', density: 0.3, clutter: 0.2, structure: 0.4, pairs_total: 4, pairs_succeeded: 0 },
];

test('ECS by kind: one trace per kind, one point per map, SVG', () => {
  const f = ecsScatterFigure(maps, { colourBy: 'kind' });
  assert.deepEqual(f.data.map((t) => [t.type, t.name, t.x.length]), [['scatter', 'maze', 2], ['scatter', 'obstacle', 1]]);
  assert.equal(f.binned, false);
  assert.equal(pointCount(f), 3);
  assert.equal(mapCount(f), 3);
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

// A binned answer as GET /api/ecs gives it (db/ecs_bins.hpp): two kinds on a 2 x 2 grid.
const binnedAnswer = {
  binned: true,
  maps_total: 7,
  unplaced: 1,
  kinds: { obstacle: 2, maze: 4 },
  grid: { axes: ['density', 'clutter'], bins: [2, 2], ranges: [[0, 1], [0, 1]] },
  cells: [
    { kind: 'maze', index: [0, 0], count: 3, id: 4, density: 0.2, clutter: 0.1, structure: 0.4, pairs_total: 2, pairs_succeeded: 1 },
    { kind: 'maze', index: [1, 0], count: 1, id: 6, density: 0.6, clutter: 0.1, structure: 0.5, pairs_total: 2, pairs_succeeded: 2 },
    { kind: 'obstacle', index: [0, 0], count: 1, id: 2, density: 0.1, clutter: 0.3, structure: 0.8, pairs_total: 2, pairs_succeeded: 0 },
    { kind: 'obstacle', index: [1, 1], count: 1, id: 5, density: 1, clutter: 1, structure: 0.9, pairs_total: 2, pairs_succeeded: 1 },
  ],
};

test('ECS bins: kinds merged per cell, means weighted by count, smallest id, majority kind', () => {
  assert.deepEqual(cellKinds(binnedAnswer), ['maze', 'obstacle']);
  assert.equal(placedMaps(binnedAnswer), 6);
  const merged = mergeKinds(binnedAnswer.cells);
  assert.deepEqual(merged.map((c) => [c.index, c.id, c.count, c.kind]), [[[0, 0], 2, 4, 'maze'], [[1, 0], 6, 1, 'maze'], [[1, 1], 5, 1, 'obstacle']]);
  const low = merged[0];
  assert.ok(Math.abs(low.density - (3 * 0.2 + 0.1) / 4) < 1e-12);
  assert.ok(Math.abs(low.structure - (3 * 0.4 + 0.8) / 4) < 1e-12);
  assert.ok(Math.abs(low.pairs_succeeded - 3 / 4) < 1e-12);
  assert.deepEqual(low.kinds, { maze: 3, obstacle: 1 });
  // A tie goes to the first kind by name.
  const tie = mergeKinds([{ ...binnedAnswer.cells[2], kind: 'real' }, { ...binnedAnswer.cells[2], kind: 'obstacle' }]);
  assert.equal(tie[0].kind, 'obstacle');
});

test('ECS binned answer: one SVG marker per cell and kind, sized by its maps, every placed map counted', () => {
  const f = ecsScatterFigure(binnedAnswer);
  assert.equal(f.binned, true);
  assert.deepEqual(f.data.map((t) => [t.type, t.name, t.x.length]), [['scatter', 'maze', 2], ['scatter', 'obstacle', 2]]);
  assert.deepEqual(f.data[0].x, [0.2, 0.6]);
  assert.equal(mapCount(f), 6);
  assert.equal(pointCount(f), 4);
  assert.deepEqual(f.data[0].marker.size, [14, 4 + 10 * Math.sqrt(1 / 3)]);
  assert.equal(clickedMapId({ points: [{ customdata: f.data[0].customdata[0] }] }), 4);
  assert.ok(f.data[0].hovertemplate.includes('maps'));
  const byPairs = ecsScatterFigure(binnedAnswer, { colourBy: 'pairs' });
  assert.equal(byPairs.data.length, 1);
  assert.equal(pointCount(byPairs), 3);
  assert.equal(mapCount(byPairs), 6);
  assert.deepEqual(byPairs.data[0].marker.color, [0.75, 2, 1]);
  assert.equal(byPairs.data[0].marker.cmax, 2);
  const threeD = ecsScatterFigure({ ...binnedAnswer, grid: { ...binnedAnswer.grid, axes: ['density', 'clutter', 'structure'] } }, { view: '3d' });
  assert.equal(threeD.data[0].type, 'scatter3d');
  assert.deepEqual(threeD.data[0].z, [0.4, 0.5]);
  assert.equal(mapCount(threeD), 6);
});

test('ECS query: the grid follows the view, binned=1 asks for cells', () => {
  assert.deepEqual(ecsQuery({ experiment: null, view: '2d', binned: false }), { experimentId: undefined, axes: undefined, view: undefined });
  assert.deepEqual(ecsQuery({ experiment: 3, view: '3d', binned: true }), { experimentId: 3, axes: 'density,clutter,structure', view: 'bins' });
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
