// What is drawn over the voxels: start/goal markers, front-end paths, optimised trajectories
// (one colour per planner pair, or coloured by speed) and corridor polytopes. Lines are
// three's Line2 (screen-space width in pixels; WebGL's own lines are always 1 px wide).
import * as THREE from 'three';
import { Line2 } from 'three/examples/jsm/lines/Line2.js';
import { LineGeometry } from 'three/examples/jsm/lines/LineGeometry.js';
import { LineMaterial } from 'three/examples/jsm/lines/LineMaterial.js';
import { ConvexGeometry } from 'three/examples/jsm/geometries/ConvexGeometry.js';
import { polytopeVertices } from './polytope.js';
import { hexToRgb, viridisRgb } from '../plots/palette.js';

// points: [[x, y, z], ...]; colours: one hex for the whole line, or [[r, g, b] 0..255] per point.
export function polyline(points, { colour = '#ffffff', colours = null, width = 3, dashed = false, resolution }) {
  const geometry = new LineGeometry();
  geometry.setPositions(points.flat());
  const perPoint = colours ?? points.map(() => hexToRgb(colour));
  // Vertex colours are linear in three's colour management; the palette is sRGB.
  const c = new THREE.Color();
  geometry.setColors(perPoint.flatMap(([r, g, b]) => {
    c.setRGB(r / 255, g / 255, b / 255, THREE.SRGBColorSpace);
    return [c.r, c.g, c.b];
  }));
  const material = new LineMaterial({
    vertexColors: true,
    linewidth: width,
    dashed,
    dashSize: 0.3,
    gapSize: 0.2,
    worldUnits: false,
  });
  if (resolution) material.resolution.copy(resolution);
  const line = new Line2(geometry, material);
  if (dashed) line.computeLineDistances();
  return line;
}

// Per-sample colours of a trajectory by speed |v| / vMax (viridis).
export function speedColours(trajectory, vMax) {
  return trajectory.map((r) => viridisRgb(Math.hypot(r[4], r[5], r[6]) / vMax));
}

export function marker(position, colour, radius) {
  const mesh = new THREE.Mesh(
    new THREE.SphereGeometry(radius, 20, 14),
    new THREE.MeshBasicMaterial({ color: colour }),
  );
  mesh.position.set(...position);
  return mesh;
}

// One corridor polytope as a translucent convex mesh with its edges; null when the H-rep is
// degenerate (fewer than four vertices, e.g. unbounded or flat).
export function polytopeMesh(poly, colour) {
  const vertices = polytopeVertices(poly);
  if (vertices.length < 4) return null;
  let geometry;
  try {
    geometry = new ConvexGeometry(vertices.map((v) => new THREE.Vector3(...v)));
  } catch {
    return null; // coplanar points: ConvexHull gives up
  }
  const group = new THREE.Group();
  group.add(
    new THREE.Mesh(
      geometry,
      new THREE.MeshBasicMaterial({ color: colour, transparent: true, opacity: 0.12, depthWrite: false, side: THREE.DoubleSide }),
    ),
  );
  group.add(
    new THREE.LineSegments(
      new THREE.EdgesGeometry(geometry, 1),
      new THREE.LineBasicMaterial({ color: colour, transparent: true, opacity: 0.5 }),
    ),
  );
  return group;
}

// Dispose every geometry and material under obj (overlays are rebuilt when the choice changes).
export function disposeTree(obj) {
  obj.traverse((o) => {
    o.geometry?.dispose?.();
    const m = o.material;
    if (Array.isArray(m)) m.forEach((x) => x.dispose());
    else m?.dispose?.();
  });
}
