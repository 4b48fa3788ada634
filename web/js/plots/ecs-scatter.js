// The ECS scatter (the paper's Fig. 3): every map's density vs clutter, coloured by map kind,
// by how many planner pairs succeeded on it, or by structure; or a 3-D scatter with structure
// as the third axis. Pure: an answer of GET /api/ecs -> {data, layout}.
//
// Small databases come as one point per map ({binned: false, maps}); above 5,000 maps the server
// bins them ({binned: true, cells}: plots/ecs-bins.js, docs/api.md), and each marker is a cell
// at the mean of its maps, sized by its number of maps: SVG in 2-D, WebGL (scatter3d) in 3-D.
import { kindColour } from './palette.js';
import { cellKinds, mergeKinds } from './ecs-bins.js';

export const colourOptions = ['kind', 'pairs', 'structure'];
export const viewOptions = ['2d', '3d'];

// What the ECS page asks GET /api/ecs for (api.js getEcs): the experiment, the grid of its view
// (density x clutter, or with structure in 3-D) and, with `binned`, cells whatever the count.
export const ecsQuery = (params) => ({
  experimentId: params.experiment ?? undefined,
  axes: params.view === '3d' ? 'density,clutter,structure' : undefined,
  view: params.binned ? 'bins' : undefined,
});

const hover =
  'map %{customdata[0]} (%{customdata[1]})<br>density %{customdata[2]:.4f}<br>clutter %{customdata[3]:.4f}' +
  '<br>structure %{customdata[4]:.4f}<br>pairs succeeded %{customdata[5]} / %{customdata[6]}<extra></extra>';
const binnedHover =
  '%{customdata[7]} maps (%{customdata[1]}) around<br>density %{customdata[2]:.4f}, clutter %{customdata[3]:.4f}' +
  '<br>mean structure %{customdata[4]:.4f}<br>mean pairs succeeded %{customdata[5]:.2f} / %{customdata[6]:.2f}' +
  '<br>click: map %{customdata[0]}<extra></extra>';

// Marker columns of maps, or of cells (the same fields plus `count`).
function columns(points, is3d) {
  const c = { x: [], y: [], customdata: [] };
  if (is3d) c.z = [];
  for (const m of points) {
    c.x.push(m.density);
    c.y.push(m.clutter);
    if (is3d) c.z.push(m.structure);
    const row = [m.id, m.kind, m.density, m.clutter, m.structure, m.pairs_succeeded ?? 0, m.pairs_total ?? 0];
    if (m.count !== undefined) row.push(m.count);
    c.customdata.push(row);
  }
  return c;
}

// answer: GET /api/ecs's body (a bare array of maps is taken as the points answer).
export function ecsScatterFigure(answer, { colourBy = 'kind', view = '2d' } = {}) {
  const { binned = false, maps = [], cells = [] } = Array.isArray(answer) ? { maps: answer } : answer;
  const is3d = view === '3d';
  let groups;
  if (colourBy === 'kind') {
    const kinds = binned ? cellKinds(answer) : [...new Set(maps.map((m) => m.kind))];
    groups = kinds.map((kind, i) => ({ kind, i, points: (binned ? cells : maps).filter((m) => m.kind === kind) }));
  } else {
    groups = [{ points: binned ? mergeKinds(cells) : maps }];
  }
  let maxCount = 1;
  for (const g of groups) for (const c of g.points) maxCount = Math.max(maxCount, c.count ?? 1);
  const size = (points) => (binned ? points.map((c) => 4 + 10 * Math.sqrt(c.count / maxCount)) : is3d ? 3 : 7);
  const base = { type: is3d ? 'scatter3d' : 'scatter', mode: 'markers', hovertemplate: binned ? binnedHover : hover };
  let data;
  if (colourBy === 'kind') {
    data = groups.map(({ kind, i, points: p }) => ({
      ...base,
      ...columns(p, is3d),
      name: kind,
      marker: { size: size(p), color: kindColour(kind, i), opacity: 0.8 },
    }));
  } else {
    const byPairs = colourBy === 'pairs';
    const p = groups[0].points;
    const maxPairs = Math.max(1, ...p.map((m) => m.pairs_total ?? 0));
    data = [
      {
        ...base,
        ...columns(p, is3d),
        name: 'maps',
        showlegend: false,
        marker: {
          size: size(p),
          opacity: 0.85,
          color: p.map((m) => (byPairs ? m.pairs_succeeded ?? 0 : m.structure)),
          colorscale: 'Viridis',
          cmin: 0,
          cmax: byPairs ? maxPairs : undefined,
          showscale: true,
          colorbar: { title: { text: byPairs ? 'pairs succeeded' : 'structure' } },
        },
      },
    ];
  }
  const axes = { x: { title: { text: 'density' } }, y: { title: { text: 'clutter' } } };
  const layout = {
    margin: { l: 60, r: 20, t: 30, b: 50 },
    hovermode: 'closest',
    legend: { title: { text: 'map kind' } },
    uirevision: `${view}`, // keep zoom when only the colouring changes
  };
  if (is3d) {
    layout.scene = {
      xaxis: axes.x,
      yaxis: axes.y,
      zaxis: { title: { text: 'structure' } },
    };
  } else {
    layout.xaxis = axes.x;
    layout.yaxis = axes.y;
  }
  return { data, layout, binned };
}

// Total markers in a figure (the browser test: one per map unless binned).
export const pointCount = (figure) => figure.data.reduce((n, t) => n + (t.x?.length ?? 0), 0);

// Maps a figure stands for: its markers, or the cells' counts when binned.
export const mapCount = (figure) =>
  figure.data.reduce((n, t) => n + (t.customdata ?? []).reduce((k, row) => k + (row[7] ?? 1), 0), 0);

// Map id of a clicked point (Plotly's plotly_click event data): the map, or a cell's smallest id.
export const clickedMapId = (event) => event?.points?.[0]?.customdata?.[0] ?? null;
