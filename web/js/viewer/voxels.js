// Occupied voxels as ONE InstancedMesh: one unit-box geometry, one draw call, a matrix (position
// and scale) and a colour per instance.
//
// Instances are not single voxels but boxes of occupied voxels: greedy maximal rectangles
// within each z layer (extend along x, then y), stacked into one box where the same rectangle
// repeats in the layers above. A 20 m wall becomes one instance instead of thousands of cubes,
// so a map with 10^5+ occupied voxels is drawn with hundreds of instances and no hidden
// internal faces (which also keeps translucent walls from darkening where cubes overlap). The
// height cut-away is a clipping plane on the material: no rebuild, no re-upload.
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

// Greedy boxes: -> Int32Array [x, y, z, w, h, d, ...] (w along x, h along y, d along z).
// Every occupied cell is covered exactly once. O(nx*ny*nz). Pure.
export function mergeVoxelBoxes({ dims, occupied }) {
  const [nx, ny, nz] = dims;
  const layer = nx * ny;
  const grid = new Uint8Array(layer * nz);
  for (const k of occupied) if (k >= 0 && k < grid.length) grid[k] = 1;
  const boxes = [];
  let below = new Map(); // "x,y,w,h" -> index of the box ending in the layer below
  for (let z = 0; z < nz; z++) {
    const base = z * layer;
    const here = new Map();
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
        const key = `${x},${y},${w},${h}`;
        let index = below.get(key);
        if (index !== undefined) {
          boxes[6 * index + 5]++;
        } else {
          index = boxes.length / 6;
          boxes.push(x, y, z, w, h, 1);
        }
        here.set(key, index);
      }
    }
    below = here;
  }
  return Int32Array.from(boxes);
}

export function buildVoxelMesh(voxels, { opacity = 1 } = {}) {
  const { origin, resolution: res, dims } = voxels;
  const boxes = mergeVoxelBoxes(voxels);
  const n = boxes.length / 6;
  const material = new THREE.MeshLambertMaterial({
    color: 0xffffff,
    transparent: opacity < 1,
    opacity,
    depthWrite: opacity >= 1,
    clipShadows: false,
  });
  const mesh = new THREE.InstancedMesh(new THREE.BoxGeometry(1, 1, 1), material, Math.max(n, 1));
  mesh.count = n;
  const m = new THREE.Matrix4();
  const colour = new THREE.Color();
  const top = Math.max(1, dims[2]);
  for (let i = 0; i < n; i++) {
    const [x, y, z, w, h, d] = boxes.subarray(6 * i, 6 * i + 6);
    m.makeScale(w * res, h * res, d * res);
    m.setPosition(origin[0] + (x + w / 2) * res, origin[1] + (y + h / 2) * res, origin[2] + (z + d / 2) * res);
    mesh.setMatrixAt(i, m);
    // Shade by the box's top height, so walls and low obstacles read apart.
    colour.setHSL(0.6, 0.15, 0.35 + 0.45 * ((z + d) / top));
    mesh.setColorAt(i, colour);
  }
  mesh.instanceMatrix.needsUpdate = true;
  if (mesh.instanceColor) mesh.instanceColor.needsUpdate = true;
  mesh.frustumCulled = false;
  mesh.userData = { boxes: n, voxels: voxels.occupied.length };
  return mesh;
}

// Hide everything above height z (world units); Infinity shows all. Needs the renderer's
// localClippingEnabled (viewer/scene.js sets it).
export function setVoxelCut(mesh, z) {
  const cut = z !== Infinity;
  mesh.material.clippingPlanes = cut ? [new THREE.Plane(new THREE.Vector3(0, 0, -1), z)] : [];
  // A clipped box is open at the cut: draw its inside faces too so walls keep their thickness.
  mesh.material.side = cut ? THREE.DoubleSide : THREE.FrontSide;
  mesh.material.needsUpdate = true;
}

export function setVoxelOpacity(mesh, opacity) {
  mesh.material.opacity = opacity;
  mesh.material.transparent = opacity < 1;
  mesh.material.depthWrite = opacity >= 1;
  mesh.material.needsUpdate = true;
}
