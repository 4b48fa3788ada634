// Names of the plotted quantities and of planner pairs, shared by the figure builders and their
// CSV exports. Pure.
import { displayName } from '../format.js';

const metricNames = {
  total_ms: 'total compute time',
  frontend_ms: 'front-end time',
  corridor_ms: 'corridor time',
  backend_ms: 'back-end time',
  duration_s: 'trajectory duration',
  jerk_integral: 'jerk (integral of squared jerk)',
  tracking_error_m: 'tracking error',
  rpm3_mean: 'energy (mean RPM³)',
};

// 'total compute time (ms)'; a metric the dashboard does not know yet is shown by its key.
export const metricLabel = (metric, unit) => {
  const name = metricNames[metric] ?? metric;
  return unit ? `${name} (${unit})` : name;
};

// 'JPS + GCOPTER' from {frontend, backend}, and the key 'jps/gcopter' used in URLs and the API.
export const pairLabel = (p) => `${displayName(p.frontend)} + ${displayName(p.backend)}`;
export const pairKey = (p) => `${p.frontend}/${p.backend}`;
export function parsePairKey(key) {
  const parts = String(key ?? '').split('/');
  return parts.length === 2 && parts[0] && parts[1] ? { frontend: parts[0], backend: parts[1] } : null;
}
