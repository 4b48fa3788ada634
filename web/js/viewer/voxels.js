// Occupied voxels as ONE InstancedMesh: one box geometry, one draw call, a matrix and colour
// per instance, so 10^5+ voxels stay interactive. The server sends linear indices
// k = x + nx*(y + ny*z) in ascending order, i.e. sorted by z; so a height cut-away is just
// mesh.count = the number of voxels below the cut, with no re-upload.
import * as THREE from 'three';

// Decode linear indices into cell coordinates; pure (exported for tests).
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

// Index of the first voxel whose cell z >= zCell (the cut-away count); cells sorted by z.
export function countBelow(cells, zCell) {
  let lo = 0;
  let hi = cells.length / 3;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (cells[3 * mid + 2] < zCell) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

export function buildVoxelMesh(voxels, { opacity = 1 } = {}) {
  const { origin, resolution: res, dims } = voxels;
  const sorted = { dims, occupied: Uint32Array.from(voxels.occupied).sort() };
  const cells = voxelCells(sorted);
  const n = cells.length / 3;
  const geometry = new THREE.BoxGeometry(res, res, res);
  const material = new THREE.MeshLambertMaterial({
    color: 0xffffff,
    transparent: opacity < 1,
    opacity,
    depthWrite: opacity >= 1,
  });
  const mesh = new THREE.InstancedMesh(geometry, material, Math.max(n, 1));
  mesh.count = n;
  const m = new THREE.Matrix4();
  const colour = new THREE.Color();
  const nz = Math.max(1, dims[2] - 1);
  for (let i = 0; i < n; i++) {
    const x = origin[0] + (cells[3 * i] + 0.5) * res;
    const y = origin[1] + (cells[3 * i + 1] + 0.5) * res;
    const z = origin[2] + (cells[3 * i + 2] + 0.5) * res;
    m.makeTranslation(x, y, z);
    mesh.setMatrixAt(i, m);
    // Height shading: grey-blue low to light at the top, so walls read as 3-D.
    colour.setHSL(0.6, 0.15, 0.35 + 0.45 * (cells[3 * i + 2] / nz));
    mesh.setColorAt(i, colour);
  }
  mesh.instanceMatrix.needsUpdate = true;
  if (mesh.instanceColor) mesh.instanceColor.needsUpdate = true;
  mesh.computeBoundingSphere();
  mesh.frustumCulled = false;
  mesh.userData = { cells, total: n, origin, res };
  return mesh;
}

// Show only voxels with centre below height z (world units).
export function setVoxelCut(mesh, z) {
  const { cells, total, origin, res } = mesh.userData;
  mesh.count = z === Infinity ? total : countBelow(cells, Math.ceil((z - origin[2]) / res - 0.5));
}

export function setVoxelOpacity(mesh, opacity) {
  mesh.material.opacity = opacity;
  mesh.material.transparent = opacity < 1;
  mesh.material.depthWrite = opacity >= 1;
  mesh.material.needsUpdate = true;
}
