// Failure reasons as stacked horizontal bars: one bar per "stage: reason", one colour per
// planner pair. Pure: Summary.failures -> {data, layout}.
import { categorical } from './palette.js';

export function failuresFigure(failures) {
  const reasons = [];
  const pairs = [];
  for (const f of failures ?? []) {
    const r = `${f.stage}: ${f.reason || '(none)'}`;
    if (!reasons.includes(r)) reasons.push(r);
    const p = `${f.frontend} + ${f.backend}`;
    if (!pairs.includes(p)) pairs.push(p);
  }
  const data = pairs.map((p, i) => {
    const counts = reasons.map(() => 0);
    for (const f of failures) {
      if (`${f.frontend} + ${f.backend}` !== p) continue;
      counts[reasons.indexOf(`${f.stage}: ${f.reason || '(none)'}`)] += f.count;
    }
    return { type: 'bar', orientation: 'h', name: p, y: reasons, x: counts, marker: { color: categorical[i % categorical.length] } };
  });
  const layout = {
    barmode: 'stack',
    margin: { l: 220, r: 20, t: 10, b: 40 },
    height: Math.max(160, 40 + 28 * reasons.length),
    xaxis: { title: { text: 'trials' } },
    yaxis: { automargin: true },
  };
  return { data, layout };
}
