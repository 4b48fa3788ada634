// Two planner pairs on the same problems (GET /api/experiments/{id}/paired): a scatter of one
// pair's metric against the other's on the problems both solved, with the diagonal y = x, and
// the numbers beside it: the success table with the exact McNemar test and win / tie / loss
// with the exact sign test. Pure: the API's answer -> {data, layout} and a table model.
import { axisType, mcnemarExact, signTest } from './stats.js';
import { metricLabel, pairKey, pairLabel } from './labels.js';

const outcomeStyle = {
  a: { colour: '#1f77b4', what: (a) => `${a} better` },
  tie: { colour: '#7f7f7f', what: () => 'tie' },
  b: { colour: '#ff7f0e', what: (_, b) => `${b} better` },
};

export function pairedFigure(paired, { scale = 'auto' } = {}) {
  const pts = paired?.points ?? { a: [], b: [], outcome: [] };
  const a = pairLabel(paired.a);
  const b = pairLabel(paired.b);
  const values = [...pts.a, ...pts.b];
  const type = axisType(scale, values);
  const data = [];
  for (const [key, style] of Object.entries(outcomeStyle)) {
    const idx = [];
    pts.outcome.forEach((o, i) => { if (o === key) idx.push(i); });
    if (!idx.length) continue;
    data.push({
      type: 'scatter', mode: 'markers', name: style.what(a, b),
      x: idx.map((i) => pts.a[i]), y: idx.map((i) => pts.b[i]),
      customdata: idx.map((i) => [pts.map_id[i], pts.a_trial[i], pts.b_trial[i]]),
      marker: { color: style.colour, size: 5, opacity: 0.7 },
      hovertemplate: `map %{customdata[0]} · trials %{customdata[1]} / %{customdata[2]}<br>${a}: %{x}<br>${b}: %{y}<extra></extra>`,
    });
  }
  if (values.length) {
    const lo = Math.min(...values);
    const hi = Math.max(...values);
    data.push({ type: 'scatter', mode: 'lines', name: 'y = x', x: [lo, hi], y: [lo, hi], line: { color: '#333', dash: 'dash', width: 1 }, hoverinfo: 'skip' });
  }
  const label = metricLabel(paired.metric, paired.unit);
  return {
    data,
    layout: {
      margin: { l: 70, r: 20, t: 10, b: 50 },
      height: 460,
      hovermode: 'closest',
      xaxis: { title: { text: `${a}: ${label}` }, type },
      yaxis: { title: { text: `${b}: ${label}` }, type, scaleanchor: 'x' },
      legend: { orientation: 'h', y: 1.08 },
    },
  };
}

// Points and trial ids of a clicked scatter point (Plotly's plotly_click event data).
export const clickedPair = (event) => {
  const c = event?.points?.[0]?.customdata;
  return c ? { mapId: c[0], trials: [c[1], c[2]] } : null;
};

const formatP = (p) => (p < 1e-4 ? p.toExponential(1) : p.toFixed(4));

// The numbers beside the scatter.
export function pairedModel(paired) {
  const a = pairLabel(paired.a);
  const b = pairLabel(paired.b);
  const s = paired.success;
  const pMcNemar = mcnemarExact(s.a_only, s.b_only);
  const pSign = signTest(paired.a_better, paired.b_better);
  return {
    a, b, problems: paired.problems,
    success: { ...s, p: pMcNemar, text: formatP(pMcNemar) },
    metric: { compared: paired.compared, a_better: paired.a_better, ties: paired.ties, b_better: paired.b_better, p: pSign, text: formatP(pSign) },
    caption: `${paired.problems} problems attempted by both; on the ${paired.compared} both solved, ${a} was better on ${paired.a_better}, ${b} on ${paired.b_better}, ${paired.ties} within ${(100 * paired.tie).toFixed(1)} % (ties). Exact sign test p = ${formatP(pSign)}; exact McNemar test on success p = ${formatP(pMcNemar)}.`,
    sampled: !!paired.points?.sampled,
  };
}

// The scatter's points as rows (its CSV).
export function pairedRows(paired) {
  const p = paired?.points ?? { a: [] };
  return p.a.map((_, i) => ({
    map_id: p.map_id[i],
    a_pair: pairKey(paired.a), a_trial: p.a_trial[i], a_value: p.a[i],
    b_pair: pairKey(paired.b), b_trial: p.b_trial[i], b_value: p.b[i],
    better: p.outcome[i],
  }));
}
