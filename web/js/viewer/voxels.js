// Occupied voxels as ONE InstancedMesh: one unit-box geometry, one draw call, a matrix (position
// and scale) and a colour per instance.
//
// Instances are not single voxels but maximal rectangles of occupied voxels within each z
// layer (greedy merge: extend along x, then along y). A wall 20 m long becomes one box per
// layer instead of hundreds of cubes, so a map with 10^5+ occupied voxels is drawn with a few
// thousand instances and no hidden internal faces (which also keeps translucent walls from
// darkening where cubes overlap). Layers stay separate and are emitted bottom-up, so the
// height cut-away is just mesh.count = the number of boxes below the cut, with no re-upload.
import * as THREE from 'three';

// Linear indices k = x + nx*(y + ny*z) -> cells [x, y, z, ...]; pure (used by the tests).
export function voxelCells({ dims, occupied }) {
  const [nx, ny] = dims;
  const cells = new Int32Array(occupied.length * 3);
  for (let i = 0; i < occupied.length; i++) {
    const k = occupied[i];
    const x = k % nx;
    const r = (k - x) / nx;
    const y = r % ny;
    cells[3 * i] = x;
    cells[3 * i + 1] = y;
    cells[3 * i + 2] = (r - y) / ny;
  }
  return cells;
}

// Greedy rectangles per z layer: -> Int32Array [x, y, z, w, h, ...] (w along x, h along y),
// ordered by z. Every occupied cell is covered exactly once. O(nx*ny*nz). Pure.
export function mergeVoxelBoxes({ dims, occupied }) {
  const [nx, ny, nz] = dims;
  const layer = nx * ny;
  const grid = new Uint8Array(layer * nz);
  for (const k of occupied) if (k >= 0 && k < grid.length) grid[k] = 1;
  const boxes = [];
  for (let z = 0; z < nz; z++) {
    const base = z * layer;
    for (let y = 0; y < ny; y++) {
      for (let x = 0; x < nx; x++) {
        if (grid[base + x + nx * y] !== 1) continue;
        let w = 1;
        while (x + w < nx && grid[base + x + w + nx * y] === 1) w++;
        let h = 1;
        grow: while (y + h < ny) {
          const row = base + nx * (y + h);
          for (let i = x; i < x + w; i++) if (grid[row + i] !== 1) break grow;
          h++;
        }
        for (let j = y; j < y + h; j++) grid.fill(2, base + x + nx * j, base + x + w + nx * j);
        boxes.push(x, y, z, w, h);
      }
    }
  }
  return Int32Array.from(boxes);
}

// Number of boxes whose layer z < zCell; boxes are ordered by z (stride 5).
export function countBelow(boxes, zCell, stride = 5) {
  let lo = 0;
  let hi = boxes.length / stride;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (boxes[stride * mid + 2] < zCell) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

export function buildVoxelMesh(voxels, { opacity = 1 } = {}) {
  const { origin, resolution: res, dims } = voxels;
  const boxes = mergeVoxelBoxes(voxels);
  const n = boxes.length / 5;
  const material = new THREE.MeshLambertMaterial({
    color: 0xffffff,
    transparent: opacity < 1,
    opacity,
    depthWrite: opacity >= 1,
  });
  const mesh = new THREE.InstancedMesh(new THREE.BoxGeometry(1, 1, 1), material, Math.max(n, 1));
  mesh.count = n;
  const m = new THREE.Matrix4();
  const colour = new THREE.Color();
  const nz = Math.max(1, dims[2] - 1);
  for (let i = 0; i < n; i++) {
    const [x, y, z, w, h] = boxes.subarray(5 * i, 5 * i + 5);
    m.makeScale(w * res, h * res, res);
    m.setPosition(origin[0] + (x + w / 2) * res, origin[1] + (y + h / 2) * res, origin[2] + (z + 0.5) * res);
    mesh.setMatrixAt(i, m);
    // Height shading: dark low to light at the top, so walls read as 3-D.
    colour.setHSL(0.6, 0.15, 0.35 + 0.45 * (z / nz));
    mesh.setColorAt(i, colour);
  }
  mesh.instanceMatrix.needsUpdate = true;
  if (mesh.instanceColor) mesh.instanceColor.needsUpdate = true;
  mesh.frustumCulled = false;
  mesh.userData = { boxes, total: n, voxels: voxels.occupied.length, origin, res };
  return mesh;
}

// Show only layers whose centre is below height z (world units).
export function setVoxelCut(mesh, z) {
  const { boxes, total, origin, res } = mesh.userData;
  mesh.count = z === Infinity ? total : countBelow(boxes, Math.ceil((z - origin[2]) / res - 0.5));
}

export function setVoxelOpacity(mesh, opacity) {
  mesh.material.opacity = opacity;
  mesh.material.transparent = opacity < 1;
  mesh.material.depthWrite = opacity >= 1;
  mesh.material.needsUpdate = true;
}
