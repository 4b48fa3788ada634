// The paper's Table II as a model: per front-end its compute time, and per back-end the total
// compute time, trajectory time, jerk, tracking error and RPM^3 (and, beyond the paper, RPM^3 per
// second), over successful runs only.
// Lower is better everywhere, so the smallest of each column is highlighted. Pure.
import { displayName, formatCm, formatJerk, formatMs, formatRpm3, formatSeconds } from '../format.js';
import { markBest } from './success-table.js';

// [metric key, header, formatter] in the paper's column order. The headers name the definition
// each column shows (docs/simulator.md derives them from the paper): jerk ∫‖j‖²dt per
// trajectory, the time mean of the tracking error, and ∫Σω³dt with ω in rad/s.
export const performanceMetrics = [
  ['total_ms', 'Total comp. time (ms)', formatMs],
  ['duration_s', 'Avg. traj. time (s)', formatSeconds],
  ['jerk_integral', 'Avg. traj. jerk sq. ∫‖j‖²dt (m²/s⁵)', formatJerk],
  ['tracking_error_m', 'Avg. tracking error, time mean of ‖p − p_ref‖ (cm)', formatCm],
  ['rotor_cubed_integral', 'Avg. RPM³ ∫Σω³dt, ω in rad/s (×10¹⁰)', formatRpm3],
  // Beyond the paper: the same per second of flight. With the planners' limits it stays within
  // a few per cent of hover, so the integral above ranks pairs by flight time (docs/simulator.md).
  ['rpm3_mean', 'Energy per flight second, time mean of Σω³ (×10¹⁰)', formatRpm3],
];

export function performanceBackends(performance) {
  const seen = [];
  for (const row of performance ?? []) {
    for (const b of Object.keys(row.backends ?? {})) if (!seen.includes(b)) seen.push(b);
  }
  return seen;
}

export function performanceTableModel(summary) {
  const performance = summary?.performance ?? [];
  const backends = performanceBackends(performance);
  const header = [
    [
      { text: 'Front-end', colspan: 2 },
      ...performanceMetrics.map(([, label]) => ({ text: label, colspan: backends.length })),
    ],
    [
      { text: 'Method' },
      { text: 'Comp. time (ms)' },
      ...performanceMetrics.flatMap(() => backends.map((b) => ({ text: displayName(b) }))),
    ],
  ];
  const rows = performance.map((row) => {
    const k = `perf/${row.frontend}`;
    return {
      cells: [
        { text: displayName(row.frontend), key: `${k}/method` },
        { text: formatMs(row.frontend_ms), value: row.frontend_ms ?? null, key: `${k}/frontend_ms` },
        ...performanceMetrics.flatMap(([metric, , format]) =>
          backends.map((b) => {
            const stats = row.backends?.[b];
            const v = stats?.[metric] ?? null;
            return {
              text: format(v),
              value: v,
              key: `${k}/${b}/${metric}`,
              title: stats ? `${displayName(b)}: ${stats.runs ?? 0} successful runs` : 'no runs',
            };
          }),
        ),
      ],
    };
  });
  const numericColumns = rows[0] ? rows[0].cells.map((_, i) => i).slice(1) : [];
  markBest(rows, numericColumns, (a, b) => a < b);
  return { header, rows, backends };
}
