// The maps page's real-map set: crops of a stored scan as an experiment map set,
// {"kind":"real","source":ID,"count":N,"size":[sx,sy,sz],"yaw":bool,"min_density":d}
// (docs/maps.md, "Scans and real-map sets"), and the experiment that runs planners on it.
// Pure: form strings -> {spec, errors}; testable in Node.
import { parseNumber } from './spec.js';

export const realSetDefaults = { count: '20', size: '20,10,5', minDensity: '0.01', seed: '1' };

// form: {source, count, size, yaw (bool), minDensity, seed, name, frontends: [], backends: []}.
export function buildRealSetSpec(form) {
  const errors = [];
  const need = (field, r, what) => {
    if (r.empty) errors.push({ field, message: `${what} is required` });
    else if (r.error) errors.push({ field, message: `${what} ${r.error}` });
    return r.value;
  };
  const source = need('source', parseNumber(form.source, { integer: true, min: 1 }), 'the stored map id');
  const count = need('count', parseNumber(form.count, { integer: true, min: 1, max: 100000 }), 'count');
  const minDensity = need('minDensity', parseNumber(form.minDensity, { min: 0, max: 1 }), 'min density');
  const seed = need('seed', parseNumber(form.seed, { integer: true, min: 0, max: 2 ** 53 }), 'seed');
  const parts = String(form.size ?? '').split(/[\s,]+/).filter(Boolean);
  const size = parts.map(Number);
  if (parts.length !== 3 || size.some((v) => !Number.isFinite(v) || v < 1 || v > 200))
    errors.push({ field: 'size', message: 'size must be three lengths sx,sy,sz in [1, 200] m' });
  if (!form.frontends?.length) errors.push({ field: 'frontends', message: 'choose at least one front-end' });
  if (!form.backends?.length) errors.push({ field: 'backends', message: 'choose at least one back-end' });
  if (errors.length) return { spec: null, errors };
  const name = String(form.name ?? '').trim() || `real crops of map ${source}`;
  return {
    spec: {
      name: name.slice(0, 200),
      seed,
      maps: [{ kind: 'real', source, count, size, yaw: !!form.yaw, min_density: minDensity }],
      problems_per_map: 1,
      frontends: form.frontends,
      backends: form.backends,
    },
    errors,
  };
}
