// Export names and CSV text for every plot. Pure: the page module saves the files.
//
// A file name says what is in it: experiment, plot, then every filter and choice that shaped
// it, e.g. experiment-3_distribution_metric-total_ms_kind-maze_frontend-jps.csv. Empty choices
// are left out; characters that are not safe in file names become '-'.

const safe = (s) => String(s).replace(/[^A-Za-z0-9._-]+/g, '-').replace(/^-+|-+$/g, '');

// parts: [['metric', 'total_ms'], ['kind', 'maze'], ...] in the order they should appear.
export function exportFileName(experimentId, plot, parts, ext) {
  const tail = parts
    .filter(([, v]) => v !== undefined && v !== null && v !== '')
    .map(([k, v]) => `${safe(k)}-${safe(v)}`);
  return [`experiment-${experimentId}`, safe(plot), ...tail].join('_') + `.${ext}`;
}

// A spreadsheet runs a cell that starts with = + - @ (or tab / CR) as a formula: text cells that
// do start so with an apostrophe, as the server's results.csv does. Numbers stay numbers.
function cell(v) {
  if (v === null || v === undefined) return '';
  if (typeof v === 'number') return Number.isFinite(v) ? String(v) : '';
  if (typeof v === 'boolean') return v ? 'true' : 'false';
  let s = String(v);
  if (/^[=+\-@\t\r]/.test(s)) s = `'${s}`;
  return /[",\n\r]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s;
}

// Rows of objects -> CSV with a header of the first row's keys (then any new key, in order).
export function toCsv(rows) {
  const columns = [];
  for (const r of rows) for (const k of Object.keys(r)) if (!columns.includes(k)) columns.push(k);
  const lines = [columns.map(cell).join(',')];
  for (const r of rows) lines.push(columns.map((c) => cell(Array.isArray(r[c]) ? r[c].join(' ') : r[c])).join(','));
  return lines.join('\n') + '\n';
}
