// Distributions of one metric per planner pair (GET /api/experiments/{id}/distributions): box
// plots or violins of the successful trials with the failed trials' values beside them in red,
// and ECDFs over every attempted trial (a curve ends at the pair's success rate: failures never
// arrive). Pure: the API's groups -> {data, layout}; the statistics are stats.js's.
import { axisType, boxStats, ecdfSteps } from './stats.js';
import { categorical } from './palette.js';
import { metricLabel, pairLabel } from './labels.js';

export const styleOptions = ['box', 'violin'];
export const scaleOptions = ['auto', 'log', 'linear'];
const okColour = '#1f77b4';
const failColour = '#d62728';

// Every value of the figure (to choose the axis type).
const allValues = (groups) => groups.flatMap((g) => [...(g.ok?.values ?? []), ...(g.failed?.values ?? [])]);

// "JPS + GCOPTER<br>812 ok · 188 failed": the category label carries the counts.
export function groupLabel(g) {
  return `${pairLabel(g)}<br>${g.successes} ok · ${g.trials - g.successes} failed`;
}

// One row per (pair, outcome): the numbers the box is drawn from (also the CSV's rows).
export function boxRows(dist) {
  const rows = [];
  for (const g of dist?.groups ?? []) {
    for (const [outcome, sketch] of [['ok', g.ok], ['failed', g.failed]]) {
      const s = boxStats(sketch);
      if (s) rows.push({ frontend: g.frontend, backend: g.backend, outcome, trials: g.trials, ...s });
    }
  }
  return rows;
}

function boxTraces(groups) {
  const traces = [];
  for (const [outcome, colour, name] of [['ok', okColour, 'successful trials'], ['failed', failColour, 'failed trials (where measured)']]) {
    const x = [];
    const s = { q1: [], median: [], q3: [], lowerfence: [], upperfence: [], mean: [] };
    const outX = [];
    const outY = [];
    for (const g of groups) {
      const b = boxStats(g[outcome]);
      if (!b) continue;
      const label = groupLabel(g);
      x.push(label);
      for (const k of Object.keys(s)) s[k].push(b[k]);
      for (const o of b.outliers) { outX.push(label); outY.push(o); }
    }
    if (!x.length) continue;
    traces.push({
      type: 'box', name, x, ...s, marker: { color: colour }, line: { color: colour },
      offsetgroup: outcome, legendgroup: outcome, boxpoints: false,
      hovertemplate: `%{x}<br>${name}<extra></extra>`,
    });
    if (outY.length) {
      traces.push({
        type: 'scatter', mode: 'markers', name: `${name}: outliers`, x: outX, y: outY,
        offsetgroup: outcome, legendgroup: outcome, showlegend: false,
        marker: { color: colour, size: 4, symbol: outcome === 'ok' ? 'circle-open' : 'x' },
        hovertemplate: '%{y}<extra>outlier</extra>',
      });
    }
  }
  return traces;
}

// A violin per pair: successful trials on the right half, failed ones on the left in red. The
// sketch's values are a quantile sample (evenly spaced in probability), so the kernel density
// of those points is the sample's density.
function violinTraces(groups) {
  const traces = [];
  groups.forEach((g) => {
    const label = groupLabel(g);
    for (const [outcome, colour, side, name] of [['ok', okColour, 'positive', 'successful trials'], ['failed', failColour, 'negative', 'failed trials (where measured)']]) {
      const values = g[outcome]?.values ?? [];
      if (!values.length) continue;
      traces.push({
        type: 'violin', name, x: values.map(() => label), y: values, side,
        legendgroup: outcome, scalegroup: outcome, showlegend: false,
        line: { color: colour }, fillcolor: colour, opacity: 0.6, points: false,
        meanline: { visible: true }, spanmode: 'hard',
        hoveron: 'violins', hovertemplate: `%{x}<br>${name}<extra></extra>`,
      });
    }
  });
  // One legend entry per outcome.
  for (const outcome of ['ok', 'failed']) {
    const first = traces.find((t) => t.legendgroup === outcome);
    if (first) first.showlegend = true;
  }
  return traces;
}

export function distributionFigure(dist, { style = 'box', scale = 'auto' } = {}) {
  const groups = dist?.groups ?? [];
  const data = style === 'violin' ? violinTraces(groups) : boxTraces(groups);
  const type = axisType(scale, allValues(groups));
  return {
    data,
    layout: {
      margin: { l: 70, r: 20, t: 10, b: 80 },
      boxmode: 'group',
      violinmode: 'overlay',
      yaxis: { title: { text: metricLabel(dist?.metric, dist?.unit) }, type, automargin: true },
      xaxis: { automargin: true },
      legend: { orientation: 'h', y: 1.08 },
      height: 420,
    },
  };
}

// ECDF per pair over every attempted trial of it.
export function ecdfFigure(dist, { scale = 'auto' } = {}) {
  const groups = dist?.groups ?? [];
  const data = groups.map((g, i) => {
    const steps = ecdfSteps(g.ok, g.trials);
    return {
      type: 'scatter', mode: 'lines', name: `${pairLabel(g)} (${g.successes}/${g.trials})`,
      x: steps.x, y: steps.y, line: { shape: steps.shape, color: categorical[i % categorical.length], width: 2 },
      hovertemplate: `${pairLabel(g)}<br>%{y:.1%} of trials succeeded at ≤ %{x}<extra></extra>`,
    };
  });
  return {
    data,
    layout: {
      margin: { l: 70, r: 20, t: 10, b: 50 },
      xaxis: { title: { text: metricLabel(dist?.metric, dist?.unit) }, type: axisType(scale, groups.flatMap((g) => g.ok?.values ?? [])) },
      yaxis: { title: { text: 'fraction of trials succeeded at ≤ x' }, range: [0, 1.02], tickformat: '.0%' },
      legend: { orientation: 'v' },
      height: 380,
    },
  };
}

// The ECDF's points as rows (its CSV).
export function ecdfRows(dist) {
  const rows = [];
  for (const g of dist?.groups ?? []) {
    const steps = ecdfSteps(g.ok, g.trials);
    steps.x.forEach((x, i) => rows.push({ frontend: g.frontend, backend: g.backend, x, fraction: steps.y[i], exact: !!g.ok?.exact }));
  }
  return rows;
}
