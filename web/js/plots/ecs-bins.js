// Many maps on the ECS scatter: binned on a grid over (density, clutter), one marker per occupied
// cell at the mean of its maps, so the 2-D scatter stays SVG whatever the number of maps. Pure.
//
// Why not WebGL (scattergl, which drew more than 5,000 maps before): under software WebGL
// (SwiftShader: our headless tests, a lab server without a GPU) the ECS page of the 20,000-map
// fixture cost Chromium's renderer 0.74-0.93 s and its GPU process 1.7-2.6 s of CPU per load; with
// this grid, 0.55-0.94 s and 0.59-0.99 s (load 14-23, docs/benchmarks.md). SVG markers cost the
// renderer about 0.4 ms each (a 48 x 24 grid, 2,300 markers: 1.3-1.7 s), hence a coarse grid.
// Each cell keeps its smallest map id, so hover names a map and a click opens it.

// The grid's columns and rows: at most 24 x 12 = 288 markers per trace.
export const binGrid = { nx: 24, ny: 12 };

const finite = (v) => typeof v === 'number' && Number.isFinite(v);

// [lo, hi] of finite values, widened when all are equal so every value falls in a cell.
function range(values) {
  let lo = Infinity, hi = -Infinity;
  for (const v of values) if (finite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  if (lo === Infinity) return [0, 1];
  return hi > lo ? [lo, hi] : [lo - 0.5, lo + 0.5];
}

// Cell index of v in [lo, hi] split in n: 0..n-1 (hi in the last cell).
const cellOf = (v, [lo, hi], n) => Math.min(n - 1, Math.floor(((v - lo) / (hi - lo)) * n));

// The grid over all maps' density and clutter (so every kind's cells line up).
export function ecsGrid(maps, { nx = binGrid.nx, ny = binGrid.ny } = {}) {
  return { nx, ny, x: range(maps.map((m) => m.density)), y: range(maps.map((m) => m.clutter)) };
}

// Maps in cells: [{id (smallest), kind (of the most maps), count, density, clutter, structure,
// pairs_succeeded, pairs_total (means over the cell), kinds: {kind: count}}], in cell order.
// Maps without a finite density or clutter are left out (they have no place on the axes).
export function binMaps(maps, grid = ecsGrid(maps)) {
  const cells = new Map();
  for (const m of maps) {
    if (!finite(m.density) || !finite(m.clutter)) continue;
    const key = cellOf(m.density, grid.x, grid.nx) * grid.ny + cellOf(m.clutter, grid.y, grid.ny);
    let c = cells.get(key);
    if (!c) cells.set(key, (c = { key, id: m.id, count: 0, density: 0, clutter: 0, structure: 0, pairs_succeeded: 0, pairs_total: 0, kinds: {} }));
    c.id = Math.min(c.id, m.id);
    c.count += 1;
    c.density += m.density;
    c.clutter += m.clutter;
    c.structure += finite(m.structure) ? m.structure : 0;
    c.pairs_succeeded += m.pairs_succeeded ?? 0;
    c.pairs_total += m.pairs_total ?? 0;
    c.kinds[m.kind] = (c.kinds[m.kind] ?? 0) + 1;
  }
  return [...cells.values()].sort((a, b) => a.key - b.key).map(({ key, kinds, ...c }) => ({
    ...c,
    kind: Object.entries(kinds).sort((a, b) => b[1] - a[1] || (a[0] < b[0] ? -1 : 1))[0][0],
    kinds,
    density: c.density / c.count,
    clutter: c.clutter / c.count,
    structure: c.structure / c.count,
    pairs_succeeded: c.pairs_succeeded / c.count,
    pairs_total: c.pairs_total / c.count,
  }));
}
