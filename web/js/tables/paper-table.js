// The paper's Tables I and II beside an experiment's, from GET /api/experiments/{id}/paper
// (the server compares: 95 % Wilson intervals, and a mark where ours is significantly below or
// above the paper). Pure: comparison -> two table models for tables/render.js; every cell has a
// data-key the browser test reads back.
import { displayName, formatFixed, formatPercent, isNumber } from '../format.js';

const markSymbol = { below: ' ▼', above: ' ▲' };
const markTitle = {
  below: 'significantly below the paper: the whole 95 % interval lies under its rate',
  above: 'significantly above the paper: the whole 95 % interval lies over its rate',
  consistent: "the paper's rate lies inside our 95 % interval",
  no_data: 'no trials of ours for this cell',
};

function rateCells(row, cell) {
  const k = `paper/${row.map_kind}/${row.frontend}/${cell.column}`;
  const ours = isNumber(cell.ours)
    ? `${formatPercent(cell.ours)} [${formatFixed(100 * cell.lower, 1)}, ${formatFixed(100 * cell.upper, 1)}]${markSymbol[cell.mark] ?? ''}`
    : '–';
  return [
    {
      text: ours,
      value: cell.ours,
      key: `${k}/ours`,
      mark: cell.mark,
      title: `${cell.successes} of ${cell.trials}: ${markTitle[cell.mark] ?? ''}`,
      best: cell.mark === 'above',
    },
    { text: formatPercent(cell.paper), value: cell.paper, key: `${k}/paper` },
  ];
}

export function paperSuccessModel(comparison) {
  const header = [
    [
      { text: 'Map', rowspan: 2 },
      { text: 'Method', rowspan: 2 },
      { text: 'Front-end', colspan: 2 },
      { text: '+ GCOPTER', colspan: 2 },
      { text: '+ ALTRO', colspan: 2 },
    ],
    [1, 2, 3].flatMap(() => [{ text: 'ours [95 % CI]' }, { text: 'paper' }]),
  ];
  const rows = [];
  const groups = new Map();
  for (const row of comparison?.success ?? []) {
    if (!groups.has(row.map_kind)) groups.set(row.map_kind, []);
    groups.get(row.map_kind).push({
      cells: [
        { text: displayName(row.frontend), key: `paper/${row.map_kind}/${row.frontend}/method` },
        ...row.cells.flatMap((cell) => rateCells(row, cell)),
      ],
    });
  }
  for (const [kind, group] of groups)
    group.forEach((r, i) => rows.push({ ...r, group: kind, lead: i === 0 ? { text: displayName(kind), rowspan: group.length } : null }));
  return { header, rows };
}

const metricFormat = {
  frontend_ms: (v) => formatFixed(v, 0),
  total_ms: (v) => formatFixed(v, 0),
  duration_s: (v) => formatFixed(v, 2),
  jerk: (v) => formatFixed(v, 2),
  tracking_cm: (v) => formatFixed(v, 1),
  rpm3_1e10: (v) => formatFixed(v, 2),
};

// The headers name the definitions (docs/simulator.md): jerk ∫‖j‖²dt per trajectory, the time
// mean of the tracking error, ∫Σω³dt per trajectory with ω in rad/s.
export function paperPerformanceModel(comparison) {
  const header = [[
    { text: 'Method' }, { text: 'Back-end' }, { text: 'Runs' }, { text: 'Front-end ms' },
    { text: 'Total ms' }, { text: 'Traj. s' }, { text: 'Jerk² ∫‖j‖²dt' }, { text: 'Track. cm, time mean' }, { text: 'RPM³ ∫Σω³dt, rad/s, ×1e10' },
  ]];
  const rows = [];
  for (const row of comparison?.performance ?? []) {
    const fe = row.metrics.find((m) => m.metric === 'frontend_ms');
    const backends = [...new Set(row.metrics.filter((m) => m.backend).map((m) => m.backend))];
    backends.forEach((b, i) => {
      const pair = (metric) => {
        const m = metric === 'frontend_ms' ? fe : row.metrics.find((x) => x.backend === b && x.metric === metric);
        const f = metricFormat[metric];
        return { text: `${f(m?.ours)} / ${f(m?.paper)}`, value: m?.ours ?? null, key: `paper/${row.frontend}/${b}/${metric}` };
      };
      const runs = row.metrics.find((m) => m.backend === b)?.runs ?? 0;
      rows.push({
        lead: i === 0 ? { text: displayName(row.frontend), rowspan: backends.length } : null,
        cells: [
          { text: displayName(b) },
          { text: String(runs), value: runs, key: `paper/${row.frontend}/${b}/runs` },
          pair('frontend_ms'), pair('total_ms'), pair('duration_s'), pair('jerk'), pair('tracking_cm'), pair('rpm3_1e10'),
        ],
      });
    });
  }
  return { header, rows };
}

// "3 below · 30 consistent · 2 above · 10 without data"
export function paperMarksCaption(comparison) {
  const m = comparison?.marks ?? {};
  return `${m.below ?? 0} below · ${m.consistent ?? 0} consistent · ${m.above ?? 0} above · ${m.no_data ?? 0} without data`;
}
