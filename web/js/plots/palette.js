// Colours shared by plots and the 3-D viewer, so a map kind or planner pair has the same colour
// everywhere. Pure.

// Tableau 10: distinct, readable on white, and on the viewer's dark-grey background.
export const categorical = [
  '#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd',
  '#8c564b', '#e377c2', '#17becf', '#bcbd22', '#7f7f7f',
];

const kindColours = { maze: '#1f77b4', obstacle: '#ff7f0e', real: '#2ca02c', file: '#9467bd' };
export const kindColour = (kind, i = 0) => kindColours[kind] ?? categorical[(4 + i) % categorical.length];

// Colour of the i-th chosen trial (planner pair) in the viewer and its plots.
export const pairColour = (i) => categorical[i % categorical.length];

export function hexToRgb(hex) {
  const n = parseInt(hex.slice(1), 16);
  return [(n >> 16) & 255, (n >> 8) & 255, n & 255];
}

// Viridis at 5 stops, linearly interpolated: for speed colouring, t in [0, 1].
const viridis = [
  [68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37],
];
export function viridisRgb(t) {
  const x = Math.min(1, Math.max(0, Number.isFinite(t) ? t : 0)) * (viridis.length - 1);
  const i = Math.min(viridis.length - 2, Math.floor(x));
  const f = x - i;
  return viridis[i].map((c, k) => Math.round(c + f * (viridis[i + 1][k] - c)));
}
