// Many maps on the ECS scatter: the server bins them (GET /api/ecs above 5,000 maps, or with
// view=bins; the grid is documented in docs/api.md, "ECS scatter") and answers one cell per map
// kind and occupied cell of a regular grid, at the mean of its maps, with its smallest map id so
// hover names a map and a click opens it. This module only regroups those cells for drawing. Pure.
//
// Why cells and not every map: SVG markers cost the renderer about 0.4 ms each, and `scattergl`
// under software WebGL (SwiftShader: our headless tests, a lab server without a GPU) cost the GPU
// process 1.7-2.6 s per load of the 20,000-map fixture; 24 x 12 cells per kind as SVG draw in a
// fraction of that, and the answer is ~110 KB instead of 3 MB (docs/benchmarks.md).

const byKind = (a, b) => (a < b ? -1 : a > b ? 1 : 0);

// The kinds of a binned answer, in the server's order (by name).
export const cellKinds = (answer) => Object.keys(answer.kinds ?? {}).sort(byKind);

// Maps a binned answer places on its grid.
export const placedMaps = (answer) => Object.values(answer.kinds ?? {}).reduce((n, k) => n + k, 0);

// Cells of every kind merged per grid index: counts added, means weighted by count, the smallest
// id, the kind of the most maps (ties: the first by name) and `kinds: {kind: count}`. In index
// order (the first axis slowest, as the server orders them).
export function mergeKinds(cells) {
  const merged = new Map();
  for (const c of cells) {
    const key = c.index.join(',');
    let m = merged.get(key);
    if (!m) merged.set(key, (m = { index: c.index, id: c.id, count: 0, density: 0, clutter: 0, structure: 0, pairs_succeeded: 0, pairs_total: 0, kinds: {} }));
    m.id = Math.min(m.id, c.id);
    m.count += c.count;
    for (const f of ['density', 'clutter', 'structure', 'pairs_succeeded', 'pairs_total']) m[f] += c[f] * c.count;
    m.kinds[c.kind] = (m.kinds[c.kind] ?? 0) + c.count;
  }
  const order = (a, b) => {
    for (let i = 0; i < a.index.length; i++) if (a.index[i] !== b.index[i]) return a.index[i] - b.index[i];
    return 0;
  };
  return [...merged.values()].sort(order).map((m) => {
    const out = { ...m, kind: Object.entries(m.kinds).sort((a, b) => b[1] - a[1] || byKind(a[0], b[0]))[0][0] };
    for (const f of ['density', 'clutter', 'structure', 'pairs_succeeded', 'pairs_total']) out[f] = m[f] / m.count;
    return out;
  });
}
