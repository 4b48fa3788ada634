// Geometry without a GPU: H-rep -> vertices, and voxel index decoding.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { polytopeVertices } from '../../../web/js/viewer/polytope.js';
import { mergeVoxelBoxes, voxelCells } from '../../../web/js/viewer/voxels.js';

const box = (lo, hi) => ({
  A: [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]],
  b: [hi[0], -lo[0], hi[1], -lo[1], hi[2], -lo[2]],
});
const sortV = (vs) => vs.map((v) => v.map((x) => +x.toFixed(9))).sort((a, b) => a[0] - b[0] || a[1] - b[1] || a[2] - b[2]);

test('a box has its 8 corners', () => {
  const v = sortV(polytopeVertices(box([0, 0, 0], [2, 1, 3])));
  assert.equal(v.length, 8);
  assert.deepEqual(v[0], [0, 0, 0]);
  assert.deepEqual(v[7], [2, 1, 3]);
});

test('a redundant plane and a cut corner', () => {
  const p = box([0, 0, 0], [1, 1, 1]);
  p.A.push([1, 0, 0]); p.b.push(5); // redundant: changes nothing
  assert.equal(polytopeVertices(p).length, 8);
  p.A.push([1, 1, 1]); p.b.push(2.5); // cuts the (1,1,1) corner into a triangle
  const v = polytopeVertices(p);
  assert.equal(v.length, 10);
  for (const x of v) assert.ok(x[0] + x[1] + x[2] <= 2.5 + 1e-9);
});

test('a tetrahedron where four planes meet at the apex; empty and unbounded sets', () => {
  const tet = { A: [[-1, 0, 0], [0, -1, 0], [0, 0, -1], [1, 1, 1]], b: [0, 0, 0, 1] };
  assert.equal(polytopeVertices(tet).length, 4);
  assert.equal(polytopeVertices({ A: [[1, 0, 0], [-1, 0, 0]], b: [1, -2] }).length, 0);
  assert.equal(polytopeVertices({ A: [], b: [] }).length, 0);
});

test('voxel linear indices decode to cells', () => {
  const k = (x, y, z) => x + 4 * (y + 3 * z);
  const cells = voxelCells({ dims: [4, 3, 2], occupied: [k(0, 0, 0), k(3, 2, 0), k(1, 2, 1)] });
  assert.deepEqual([...cells], [0, 0, 0, 3, 2, 0, 1, 2, 1]);
});

test('voxels merge into boxes that cover each cell exactly once', () => {
  const dims = [5, 4, 3];
  const k = (x, y, z) => x + 5 * (y + 4 * z);
  // A 5x2 slab in layers 0 and 1 (one box, two high); an L in layer 2 (two boxes).
  const occupied = [];
  for (let z = 0; z < 2; z++) for (let y = 0; y < 2; y++) for (let x = 0; x < 5; x++) occupied.push(k(x, y, z));
  occupied.push(k(0, 3, 2), k(1, 3, 2), k(0, 2, 2));
  const boxes = [...mergeVoxelBoxes({ dims, occupied })];
  assert.deepEqual(boxes, [0, 0, 0, 5, 2, 2, /* */ 0, 2, 2, 1, 2, 1, /* */ 1, 3, 2, 1, 1, 1]);
  const covered = new Set();
  for (let i = 0; i < boxes.length; i += 6) {
    const [x, y, z, w, h, d] = boxes.slice(i, i + 6);
    for (let c = z; c < z + d; c++) for (let j = y; j < y + h; j++) for (let q = x; q < x + w; q++) {
      assert.ok(!covered.has(k(q, j, c)), 'covered twice');
      covered.add(k(q, j, c));
    }
  }
  assert.deepEqual([...covered].sort((a, b) => a - b), [...occupied].sort((a, b) => a - b));
});

test('random occupancy: boxes cover exactly the occupied cells', () => {
  const dims = [17, 11, 7];
  let seed = 7;
  const rand = () => ((seed = (seed * 16807) % 2147483647) / 2147483647);
  const occupied = [];
  for (let i = 0; i < 17 * 11 * 7; i++) if (rand() < 0.4) occupied.push(i);
  const boxes = mergeVoxelBoxes({ dims, occupied });
  const count = new Uint8Array(17 * 11 * 7);
  for (let i = 0; i < boxes.length; i += 6) {
    const [x, y, z, w, h, d] = boxes.slice(i, i + 6);
    for (let c = z; c < z + d; c++) for (let j = y; j < y + h; j++) for (let q = x; q < x + w; q++) count[q + 17 * (j + 11 * c)]++;
  }
  const set = new Set(occupied);
  for (let i = 0; i < count.length; i++) assert.equal(count[i], set.has(i) ? 1 : 0);
});
