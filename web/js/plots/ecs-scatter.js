// The ECS scatter (the paper's Fig. 3): every map's density vs clutter, coloured by map kind,
// by how many planner pairs succeeded on it, or by structure; or a 3-D scatter with structure
// as the third axis. Pure: maps (GET /api/ecs) -> {data, layout}.
//
// SVG or WebGL: scattergl draws any number of points in one WebGL pass but pays a fixed start-up
// (context, shaders) that costs more than SVG's per-point DOM below several thousand points
// where WebGL is emulated in software (measured in docs/web.md: 2,000 points, scattergl ~2x the
// time of scatter under SwiftShader). So SVG up to glThreshold points, scattergl above.
import { kindColour } from './palette.js';

export const colourOptions = ['kind', 'pairs', 'structure'];
export const viewOptions = ['2d', '3d'];
export const glThreshold = 5000;

const hover =
  'map %{customdata[0]} (%{customdata[1]})<br>density %{customdata[2]:.4f}<br>clutter %{customdata[3]:.4f}' +
  '<br>structure %{customdata[4]:.4f}<br>pairs succeeded %{customdata[5]} / %{customdata[6]}<extra></extra>';

function columns(maps, is3d) {
  const c = { x: [], y: [], customdata: [] };
  if (is3d) c.z = [];
  for (const m of maps) {
    c.x.push(m.density);
    c.y.push(m.clutter);
    if (is3d) c.z.push(m.structure);
    c.customdata.push([m.id, m.kind, m.density, m.clutter, m.structure, m.pairs_succeeded ?? 0, m.pairs_total ?? 0]);
  }
  return c;
}

export function ecsScatterFigure(maps, { colourBy = 'kind', view = '2d', webglAbove = glThreshold } = {}) {
  const is3d = view === '3d';
  const type = is3d ? 'scatter3d' : maps.length > webglAbove ? 'scattergl' : 'scatter';
  const size = is3d ? 3 : 7;
  const base = { type, mode: 'markers', hovertemplate: hover };
  let data;
  if (colourBy === 'kind') {
    const kinds = [...new Set(maps.map((m) => m.kind))];
    data = kinds.map((kind, i) => ({
      ...base,
      ...columns(maps.filter((m) => m.kind === kind), is3d),
      name: kind,
      marker: { size, color: kindColour(kind, i), opacity: 0.8 },
    }));
  } else {
    const byPairs = colourBy === 'pairs';
    const maxPairs = Math.max(1, ...maps.map((m) => m.pairs_total ?? 0));
    data = [
      {
        ...base,
        ...columns(maps, is3d),
        name: 'maps',
        showlegend: false,
        marker: {
          size,
          opacity: 0.85,
          color: maps.map((m) => (byPairs ? m.pairs_succeeded ?? 0 : m.structure)),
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
  return { data, layout };
}

// Total points in a figure (the browser test: one point per map).
export const pointCount = (figure) => figure.data.reduce((n, t) => n + (t.x?.length ?? 0), 0);

// Map id of a clicked point (Plotly's plotly_click event data).
export const clickedMapId = (event) => event?.points?.[0]?.customdata?.[0] ?? null;
