// Figure builders: data -> {data, layout}, no DOM.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { clickedMapId, ecsScatterFigure, mapCount, pointCount } from '../../../web/js/plots/ecs-scatter.js';
import { binMaps, ecsGrid } from '../../../web/js/plots/ecs-bins.js';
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

test('ECS bins: each map in exactly one cell, cells at their maps\' means, the smallest id kept', () => {
  // A 2 x 2 grid over density [0, 1] and clutter [0, 1]: hand-placed maps.
  const ms = [
    { id: 9, kind: 'maze', density: 0, clutter: 0, structure: 0.2, pairs_total: 2, pairs_succeeded: 2 },
    { id: 4, kind: 'maze', density: 0.4, clutter: 0.2, structure: 0.4, pairs_total: 2, pairs_succeeded: 0 },
    { id: 7, kind: 'obstacle', density: 0.1, clutter: 0.3, structure: 0.6, pairs_total: 2, pairs_succeeded: 1 },
    { id: 5, kind: 'obstacle', density: 1, clutter: 1, structure: 0.9, pairs_total: 2, pairs_succeeded: 1 },
    { id: 6, kind: 'maze', density: 0.6, clutter: 0.1, structure: 0.5, pairs_total: 2, pairs_succeeded: 2 },
    { id: 8, kind: 'maze', density: Number.NaN, clutter: 0.1, structure: 0.5 }, // no place: left out
  ];
  const grid = ecsGrid(ms, { nx: 2, ny: 2 });
  assert.deepEqual([grid.x, grid.y], [[0, 1], [0, 1]]);
  const cells = binMaps(ms, grid);
  assert.deepEqual(cells.map((c) => [c.id, c.count, c.kind]), [[4, 3, 'maze'], [6, 1, 'maze'], [5, 1, 'obstacle']]);
  const low = cells[0];
  assert.ok(Math.abs(low.density - 0.5 / 3) < 1e-12 && Math.abs(low.clutter - 0.5 / 3) < 1e-12);
  assert.ok(Math.abs(low.pairs_succeeded - 1) < 1e-12 && Math.abs(low.structure - 0.4) < 1e-12);
  assert.deepEqual(low.kinds, { maze: 2, obstacle: 1 });
  assert.equal(cells.reduce((n, c) => n + c.count, 0), 5);
});

test('ECS above the limit: binned SVG markers that account for every map', () => {
  const many = [];
  for (let i = 0; i < 3000; i++) {
    const u = (i * 7919) % 3000 / 3000, v = (i * 104729) % 3001 / 3001;
    many.push({ id: i + 1, kind: i % 3 ? 'maze' : 'obstacle', density: 0.02 + 0.3 * u, clutter: 0.5 * v, structure: v, pairs_total: 10, pairs_succeeded: i % 11 });
  }
  const f = ecsScatterFigure(many, { binAbove: 1000 });
  assert.equal(f.binned, true);
  assert.ok(f.data.every((t) => t.type === 'scatter'));
  assert.equal(mapCount(f), 3000);
  assert.ok(pointCount(f) <= 2 * 24 * 12 && pointCount(f) < 3000);
  const sizes = f.data.flatMap((t) => t.marker.size);
  assert.ok(Math.max(...sizes) <= 14 && Math.min(...sizes) >= 4);
  // A click on a cell opens a map of that cell and kind.
  const cell = f.data[0].customdata[0];
  const map = many.find((m) => m.id === clickedMapId({ points: [{ customdata: cell }] }));
  assert.equal(map.kind, f.data[0].name);
  const byPairs = ecsScatterFigure(many, { binAbove: 1000, colourBy: 'pairs' });
  assert.equal(byPairs.data.length, 1);
  assert.equal(mapCount(byPairs), 3000);
  assert.equal(ecsScatterFigure(many, { binAbove: 1000, view: '3d' }).binned, false); // 3-D: every map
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
