// The paper's Table I as a model: front-end success and total success per back-end, grouped
// by map kind, best per column (within each map kind) highlighted. Pure: Summary -> model,
// rendered by tables/render.js and checked cell by cell against the API in the browser test
// (each cell's `key` becomes its data-key).
import { displayName, formatPercent, isNumber } from '../format.js';

// Back-ends in order of first appearance across rows (the server's order).
export function backendsOf(success) {
  const seen = [];
  for (const row of success ?? []) {
    for (const b of Object.keys(row.total_success ?? {})) if (!seen.includes(b)) seen.push(b);
  }
  return seen;
}

// Mark the largest numeric value of each column among `rows` as best (ties all marked).
function markBest(rows, columnIndices, better) {
  for (const c of columnIndices) {
    const values = rows.map((r) => r.cells[c].value).filter(isNumber);
    if (!values.length) continue;
    const best = values.reduce((a, b) => (better(b, a) ? b : a));
    for (const r of rows) if (r.cells[c].value === best) r.cells[c].best = true;
  }
}

export function successTableModel(summary) {
  const success = summary?.success ?? [];
  const backends = backendsOf(success);
  const header = [
    [
      { text: 'Map', rowspan: 2 },
      { text: 'Front-end', colspan: 3 },
      { text: 'Total success', colspan: backends.length },
    ],
    [{ text: 'Method' }, { text: 'Runs' }, { text: 'Success' }, ...backends.map((b) => ({ text: displayName(b) }))],
  ];
  const groups = [];
  for (const row of success) {
    let group = groups.find((g) => g.kind === row.map_kind);
    if (!group) groups.push((group = { kind: row.map_kind, rows: [] }));
    const k = `success/${row.map_kind}/${row.frontend}`;
    group.rows.push({
      cells: [
        { text: displayName(row.frontend), key: `${k}/method` },
        { text: String(row.runs ?? ''), value: row.runs, key: `${k}/runs` },
        { text: formatPercent(row.frontend_success), value: row.frontend_success, key: `${k}/frontend_success` },
        ...backends.map((b) => {
          const v = row.total_success?.[b];
          return { text: formatPercent(v), value: v ?? null, key: `${k}/total/${b}` };
        }),
      ],
    });
  }
  const rateColumns = [2, ...backends.map((_, i) => 3 + i)];
  for (const g of groups) markBest(g.rows, rateColumns, (a, b) => a > b);
  // The map kind heads each group (one cell spanning its rows).
  const rows = groups.flatMap((g) =>
    g.rows.map((r, i) => ({
      ...r,
      group: g.kind,
      lead: i === 0 ? { text: displayName(g.kind), rowspan: g.rows.length } : null,
    })),
  );
  return { header, rows, backends };
}

export { markBest };
