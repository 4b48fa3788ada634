// "Which pair to fly here?" as a model: the planner pairs of GET /api/recommend (docs/api.md),
// in the server's order (best first: Wilson 95 % lower bound of the success rate, then compute
// time), one row each, rendered by tables/render.js. The ranking is the server's; nothing is
// re-sorted or re-marked here, so the table says exactly what the endpoint decided. Pure.
import { displayName, formatFixed, formatJerk, formatMs, formatSeconds, isNumber } from '../format.js';

const dash = '–';

// Whole percents: the lower bound of 40 trials is not worth a decimal. The rate never rounds
// to 100 % (or 0 %) unless every trial succeeded (or none did), and the bound is rounded down,
// so "(≥ 83 %)" is still a lower bound after rounding.
export function formatRate(v) {
  if (!isNumber(v)) return dash;
  let pct = Math.round(v * 100);
  if (v < 1 && pct === 100) pct = 99;
  if (v > 0 && pct === 0) pct = 1;
  return `${pct} %`;
}
export const formatLowerBound = (v) => (isNumber(v) ? `${Math.floor(v * 100 + 1e-9)} %` : dash);

// "95 % (≥ 83 %)"
export const formatSuccess = (rate, lower) =>
  isNumber(lower) ? `${formatRate(rate)} (≥ ${formatLowerBound(lower)})` : formatRate(rate);

export const pairName = (p) => `${displayName(p.frontend)} + ${displayName(p.backend)}`;
export const pairKey = (p) => `rec/${p.frontend}/${p.backend}`;

// [field, header, formatter] of the columns after rank, pair and success.
export const recommendationColumns = [
  ['trials', 'Trials', String],
  ['maps', 'Maps', String],
  ['mean_compute_ms', 'Mean comp. time (ms)', formatMs],
  ['mean_duration_s', 'Mean traj. time (s)', formatSeconds],
  ['mean_jerk', 'Mean jerk', formatJerk],
  ['collisions', 'Collisions', String],
];

export function recommendationTableModel(rec) {
  const header = [[
    { text: 'Rank' }, { text: 'Pair' }, { text: 'Success (95 % lower bound)' },
    ...recommendationColumns.map(([, label]) => ({ text: label })),
  ]];
  const rows = (rec?.pairs ?? []).map((p, i) => {
    const k = pairKey(p);
    return {
      cells: [
        { text: String(i + 1), value: i + 1, key: `${k}/rank` },
        { text: pairName(p), key: `${k}/method` },
        {
          text: formatSuccess(p.success_rate, p.success_lower),
          value: p.success_rate ?? null,
          key: `${k}/success`,
          title: `${p.successes ?? '?'} of ${p.trials ?? '?'} trials succeeded; the Wilson 95 % lower bound is ${formatFixed(p.success_lower, 3)}`,
        },
        ...recommendationColumns.map(([field, , format]) => {
          const v = p[field] ?? null;
          return { text: v === null ? dash : format(v), value: v, key: `${k}/${field}` };
        }),
      ],
    };
  });
  return { header, rows };
}

// Radius in normalised ECS space: three decimals, since neighbours of a dense database are
// close (0.4 would hide a 0.004).
export const formatRadius = (r) => formatFixed(r, 3);

// "Based on the 20 nearest maps by ECS (radius 0.400) across all experiments in the database."
// N is the neighbours actually found (fewer than k when few maps have trials); experimentId is
// the query's, when the request was narrowed to one experiment.
export function recommendationCaption(rec, { experimentId = null } = {}) {
  const n = rec?.neighbours?.length ?? 0;
  const maps = n === 1 ? 'the nearest map' : `the ${n} nearest maps`;
  const scope = experimentId !== null && experimentId !== undefined
    ? `in experiment #${experimentId}`
    : 'across all experiments in the database';
  return `Based on ${maps} by ECS (radius ${formatRadius(rec?.radius)}) ${scope}.`;
}

// Nothing to rank: no map with trials near enough (an empty database, in practice).
export const isEmptyRecommendation = (rec) => !rec?.pairs?.length;
