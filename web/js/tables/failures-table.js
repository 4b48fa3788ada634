// Failure reasons broken down by stage and planner pair, largest first, with each reason's
// share of all trials. Pure.

export function failuresTableModel(summary) {
  const trials = summary?.trials ?? 0;
  const failures = [...(summary?.failures ?? [])].sort(
    (a, b) => b.count - a.count || String(a.reason).localeCompare(String(b.reason)),
  );
  const header = [[{ text: 'Stage' }, { text: 'Reason' }, { text: 'Pair' }, { text: 'Count' }, { text: 'Share' }]];
  const rows = failures.map((f) => {
    const k = `fail/${f.stage}/${f.frontend}/${f.backend}/${f.reason}`;
    return {
      cells: [
        { text: f.stage || '–' },
        { text: f.reason || '(none given)' },
        { text: `${f.frontend} + ${f.backend}` },
        { text: String(f.count), value: f.count, key: `${k}/count` },
        { text: trials ? `${((100 * f.count) / trials).toFixed(1)}%` : '–' },
      ],
    };
  });
  return { header, rows };
}
