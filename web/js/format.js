// Number formatting shared by the tables and the browser tests (which compare the DOM to the
// API's numbers through these same functions). Pure.

const dash = '–';

export const isNumber = (v) => typeof v === 'number' && Number.isFinite(v);

// Success rates arrive as fractions in [0, 1]; the paper prints one decimal of a percent.
export const formatPercent = (v) => (isNumber(v) ? `${(v * 100).toFixed(1)}%` : dash);

// Fixed decimals; null/undefined (a stage that did not run, or no successful runs) -> dash.
export const formatFixed = (v, digits) => (isNumber(v) ? v.toFixed(digits) : dash);

// Table II units follow the paper: ms with no decimals, s and jerk with two, tracking error in
// cm with one, RPM^3 in units of 1e10 with two.
export const formatMs = (v) => formatFixed(v, v !== null && Math.abs(v) < 10 ? 1 : 0);
export const formatSeconds = (v) => formatFixed(v, 2);
export const formatJerk = (v) => formatFixed(v, 2);
export const formatCm = (metres) => (isNumber(metres) ? (metres * 100).toFixed(1) : dash);
export const formatRpm3 = (v) => (isNumber(v) ? (v / 1e10).toFixed(2) : dash);

export function formatDate(iso) {
  if (!iso) return dash;
  const d = new Date(iso);
  if (Number.isNaN(d.getTime())) return String(iso);
  return d.toISOString().replace('T', ' ').replace(/\.\d+Z$/, 'Z');
}

// "12 / 40 (30%)"
export function formatProgress(progress) {
  const done = progress?.done ?? 0;
  const total = progress?.total ?? 0;
  const pct = total > 0 ? Math.round((100 * done) / total) : 0;
  return `${done} / ${total} (${pct}%)`;
}

// Display names for planner keys, as in the paper's tables.
const names = {
  jps: 'JPS', rrtstar: 'RRT*', mpl: 'MPL', sst: 'SST', dispersion: 'Dispersion',
  gcopter: 'GCOPTER', altro: 'ALTRO',
  maze: 'Maze', obstacle: 'Obstacle', real: 'Real', file: 'File',
};
export const displayName = (key) => names[key] ?? key;
