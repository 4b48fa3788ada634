// H-representation {A, b} (the polytope {x : A x <= b}) -> its vertices, for drawing corridor
// polytopes. Vertices are where three planes meet and every other half-space holds. m planes
// give C(m, 3) candidate triples; corridor polytopes have tens of planes, so this brute force
// is a few thousand 3x3 solves (microseconds) and needs no library. Pure: testable in Node.

const det3 = (a, b, c) =>
  a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);

// Cramer's rule for the planes a.x = ba, b.x = bb, c.x = bc; null when (near) parallel.
function intersect(a, b, c, ba, bb, bc) {
  const d = det3(a, b, c);
  const scale = Math.hypot(...a) * Math.hypot(...b) * Math.hypot(...c);
  if (Math.abs(d) <= 1e-12 * Math.max(scale, 1e-300)) return null;
  const x = det3([ba, a[1], a[2]], [bb, b[1], b[2]], [bc, c[1], c[2]]) / d;
  const y = det3([a[0], ba, a[2]], [b[0], bb, b[2]], [c[0], bc, c[2]]) / d;
  const z = det3([a[0], a[1], ba], [b[0], b[1], bb], [c[0], c[1], bc]) / d;
  return [x, y, z];
}

// -> [[x, y, z], ...] without duplicates (a vertex where more than three planes meet appears
// once). tol is in the units of b (metres for unit normals).
export function polytopeVertices({ A, b }, tol = 1e-7) {
  const m = Math.min(A?.length ?? 0, b?.length ?? 0);
  const vertices = [];
  const feasible = (p) => {
    for (let i = 0; i < m; i++) {
      const n = Math.hypot(...A[i]) || 1;
      if (A[i][0] * p[0] + A[i][1] * p[1] + A[i][2] * p[2] - b[i] > tol * n) return false;
    }
    return true;
  };
  const seen = (p) => vertices.some((q) => Math.abs(p[0] - q[0]) + Math.abs(p[1] - q[1]) + Math.abs(p[2] - q[2]) < 1e-6);
  for (let i = 0; i < m; i++) {
    for (let j = i + 1; j < m; j++) {
      for (let k = j + 1; k < m; k++) {
        const p = intersect(A[i], A[j], A[k], b[i], b[j], b[k]);
        if (p && feasible(p) && !seen(p)) vertices.push(p);
      }
    }
  }
  return vertices;
}
