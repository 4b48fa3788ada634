// Success against complexity, the paper's argument: per map kind (one panel each), the success
// rate of every planner pair (or front-end alone) against an ECS component, in the server's bins
// (GET /api/experiments/{id}/success-by-ecs), with the 95 % Wilson interval as a band. Pure:
// the API's counts -> {data, layout}; stats.js computes the rates and intervals.
import { wilson } from './stats.js';
import { categorical, hexToRgb } from './palette.js';
import { displayName } from '../format.js';
import { pairLabel } from './labels.js';

export const componentOptions = ['density', 'clutter', 'structure'];
export const byOptions = ['pair', 'frontend'];

// The series of one kind's component: pairs or front-ends alone, each with per-bin counts.
function seriesOf(comp, by) {
  if (by === 'frontend') {
    return (comp.frontends ?? []).map((f) => ({ key: f.frontend, label: `${displayName(f.frontend)} (front-end)`, n: f.tasks, k: f.successes }));
  }
  return (comp.pairs ?? []).map((p) => ({ key: `${p.frontend}/${p.backend}`, label: pairLabel(p), n: p.trials, k: p.successes }));
}

// One row per (kind, series, bin): everything drawn (and the CSV's rows).
export function successEcsRows(data, { component = 'clutter', by = 'pair' } = {}) {
  const rows = [];
  for (const kind of data?.kinds ?? []) {
    const comp = kind.components?.[component];
    if (!comp) continue;
    for (const s of seriesOf(comp, by)) {
      s.n.forEach((n, b) => {
        const w = wilson(s.k[b], n);
        rows.push({
          map_kind: kind.map_kind, component, series: s.key, bin: b,
          from: comp.edges[b], to: comp.edges[b + 1], x: comp.x[b], maps: comp.maps[b],
          trials: n, successes: s.k[b], rate: w?.rate ?? null, lower: w?.lower ?? null, upper: w?.upper ?? null,
        });
      });
    }
  }
  return rows;
}

const rgba = (hex, a) => `rgba(${hexToRgb(hex).join(',')},${a})`;
const pct = (v) => (v === null ? '–' : `${(100 * v).toFixed(1)}%`);

export function successEcsFigure(data, { component = 'clutter', by = 'pair' } = {}) {
  const kinds = (data?.kinds ?? []).filter((k) => k.components?.[component]);
  const colours = new Map(); // series key -> colour, the same in every panel
  const traces = [];
  const layout = {
    margin: { l: 60, r: 20, t: 30, b: 50 },
    height: 420,
    hovermode: 'closest',
    legend: { orientation: 'h', y: -0.18 },
    annotations: [],
    yaxis: { title: { text: by === 'frontend' ? 'front-end success rate' : 'success rate' }, range: [0, 1.02], tickformat: '.0%' },
  };
  const gap = 0.06;
  const width = kinds.length ? (1 - gap * (kinds.length - 1)) / kinds.length : 1;
  kinds.forEach((kind, i) => {
    const axis = i === 0 ? '' : String(i + 1);
    const xa = `x${axis}`;
    const ya = `y${axis}`;
    const comp = kind.components[component];
    const from = i * (width + gap);
    layout[`xaxis${axis}`] = { domain: [from, from + width], title: { text: component }, anchor: ya, zeroline: false };
    if (i > 0) layout[`yaxis${axis}`] = { anchor: xa, matches: 'y', showticklabels: false, range: [0, 1.02] };
    layout.annotations.push({
      text: `${displayName(kind.map_kind)} (${kind.maps} maps)`, showarrow: false,
      xref: 'paper', yref: 'paper', x: from + width / 2, y: 1.06, xanchor: 'center',
    });
    for (const s of seriesOf(comp, by)) {
      if (!colours.has(s.key)) colours.set(s.key, categorical[colours.size % categorical.length]);
      const colour = colours.get(s.key);
      const w = s.n.map((n, b) => wilson(s.k[b], n));
      const x = comp.x;
      const first = i === 0;
      const common = { xaxis: xa, yaxis: ya, legendgroup: s.key, hoverinfo: 'skip', showlegend: false };
      // The band: one closed polygon, upper bounds left to right then lower bounds back, over
      // the bins with trials (one trace, not two filled to each other: fewer traces to draw).
      const withTrials = w.map((v, b) => (v ? b : -1)).filter((b) => b >= 0);
      const back = [...withTrials].reverse();
      traces.push({
        ...common, type: 'scatter', mode: 'lines', fill: 'toself', fillcolor: rgba(colour, 0.15), line: { width: 0, color: colour },
        x: [...withTrials.map((b) => x[b]), ...back.map((b) => x[b])],
        y: [...withTrials.map((b) => w[b].upper), ...back.map((b) => w[b].lower)],
      });
      traces.push({
        ...common, type: 'scatter', mode: 'lines+markers', name: s.label, showlegend: first,
        x, y: w.map((v) => v?.rate ?? null), line: { color: colour, width: 2 }, marker: { size: 6, color: colour },
        hoverinfo: undefined,
        customdata: s.n.map((n, b) => [comp.edges[b], comp.edges[b + 1], s.k[b], n, pct(w[b]?.lower ?? null), pct(w[b]?.upper ?? null), comp.maps[b]]),
        hovertemplate: `${s.label}<br>${component} %{customdata[0]:.3f}–%{customdata[1]:.3f} (%{customdata[6]} maps)<br>%{customdata[2]} / %{customdata[3]} = %{y:.1%} [%{customdata[4]}, %{customdata[5]}]<extra>${displayName(kind.map_kind)}</extra>`,
      });
    }
  });
  return { data: traces, layout };
}
