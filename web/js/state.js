// View state <-> URL hash. Every view a person can share is a hash route, so the static server
// needs no rewrites and a copied link reopens the same experiment, filters, map and chosen
// trials. Pure: no DOM, testable in Node.
//
//   #/experiments
//   #/experiments?map=7,8            (the submission form opens with these stored maps)
//   #/experiments/3?kind=maze&frontend=jps&backend=gcopter
//   #/experiments/3?metric=backend_ms&dist=violin&component=density&a=jps/gcopter&b=mpl/altro
//   #/ecs?experiment=3&colour=pairs&view=3d&component=structure&binned=1
//   #/studies                          (tuning studies: the list and the form)
//   #/studies/4                        (a study: history, importances, held-out, use best)
//   #/maps?kind=real&offset=25         (upload, generate, and the stored maps a page at a time)
//   #/maps/7?experiment=3&trials=12,15&selected=12&corridors=1&speed=1&flown=1&k=50
//
// Parameters equal to their default are left out of the URL, so links stay short and the
// same view always has the same URL.

// Per page: parameter name -> [type, default]. Types: 'int', 'str', 'bool', 'ints'.
const pageParams = {
  experiments: { map: ['ints', []] },
  experiment: {
    kind: ['str', ''],
    frontend: ['str', ''],
    backend: ['str', ''],
    // The plots (pages/experiment-plots.js): distribution metric, box or violin, axis scale;
    // success against which ECS component, per pair or front-end; the paired comparison's
    // pairs ('jps/gcopter'; empty: the first two) and metric.
    metric: ['str', 'total_ms'],
    dist: ['str', 'box'],
    scale: ['str', 'auto'],
    component: ['str', 'clutter'],
    by: ['str', 'pair'],
    a: ['str', ''],
    b: ['str', ''],
    pmetric: ['str', 'total_ms'],
  },
  ecs: {
    experiment: ['int', null],
    colour: ['str', 'kind'],
    view: ['str', '2d'],
    component: ['str', 'clutter'], // success against complexity, shown for a chosen experiment
    by: ['str', 'pair'],
    binned: ['bool', false], // draw cells even below the server's 5,000-map threshold
  },
  studies: {},
  study: {},
  maps: { kind: ['str', ''], offset: ['int', 0] }, // the list's kind filter and page
  map: {
    experiment: ['int', null],
    trials: ['ints', []],
    selected: ['int', null],
    corridors: ['bool', false],
    speed: ['bool', false],
    paths: ['bool', true],
    flown: ['bool', false],
    k: ['int', 20], // neighbours of "Which pair to fly here?"
  },
};

// Route path segment -> page; pages with an id take it as the second segment.
const routes = { experiments: ['experiments', 'experiment'], ecs: ['ecs', null], maps: ['maps', 'map'], studies: ['studies', 'study'] };
const pathOf = { experiments: 'experiments', experiment: 'experiments', ecs: 'ecs', maps: 'maps', map: 'maps', studies: 'studies', study: 'studies' };

export const defaultView = () => ({ page: 'experiments', id: null, params: {} });

function decode(type, raw) {
  switch (type) {
    case 'int': {
      const n = Number(raw);
      return Number.isInteger(n) ? n : undefined;
    }
    case 'ints':
      return raw.split(',').map(Number).filter(Number.isInteger);
    case 'bool':
      return raw === '1' || raw === 'true';
    default:
      return raw;
  }
}

function encode(type, value) {
  if (type === 'ints') return value.join(',');
  if (type === 'bool') return value ? '1' : '0';
  return String(value);
}

const sameValue = (a, b) => JSON.stringify(a) === JSON.stringify(b);

// '#/maps/7?trials=1,2' -> {page:'map', id:7, params:{...all params with defaults}}.
// Unknown routes fall back to the experiments list; unknown parameters are dropped.
export function parseHash(hash) {
  const text = (hash || '').replace(/^#\/?/, '');
  const [path, query = ''] = text.split('?');
  const segments = path.split('/').filter(Boolean);
  const route = routes[segments[0]];
  if (!route) return withDefaults(defaultView());
  const hasId = segments.length > 1;
  const page = hasId ? route[1] : route[0];
  if (!page) return withDefaults(defaultView());
  const id = hasId ? Number(segments[1]) : null;
  if (hasId && !Number.isInteger(id)) return withDefaults(defaultView());
  const params = {};
  const schema = pageParams[page];
  for (const [key, raw] of new URLSearchParams(query)) {
    if (!(key in schema)) continue;
    const value = decode(schema[key][0], raw);
    if (value !== undefined) params[key] = value;
  }
  return withDefaults({ page, id, params });
}

function withDefaults(view) {
  const params = {};
  for (const [key, [, def]] of Object.entries(pageParams[view.page])) {
    params[key] = key in view.params ? view.params[key] : structuredClone(def);
  }
  return { page: view.page, id: view.id ?? null, params };
}

// Inverse of parseHash: formatHash(parseHash(h)) is the canonical form of h.
export function formatHash(view) {
  const schema = pageParams[view.page];
  if (!schema) return '#/experiments';
  let path = `#/${pathOf[view.page]}`;
  if (view.id !== null && view.id !== undefined) path += `/${view.id}`;
  const query = new URLSearchParams();
  for (const [key, [type, def]] of Object.entries(schema)) {
    const value = view.params?.[key];
    if (value === undefined || value === null || sameValue(value, def)) continue;
    query.set(key, encode(type, value));
  }
  // URLSearchParams escapes ',' as %2C and '/' as %2F; keep id lists and pairs readable.
  const qs = query.toString().replace(/%2C/g, ',').replace(/%2F/g, '/');
  return qs ? `${path}?${qs}` : path;
}

// A copy of `view` with some params replaced (the usual way a page changes its URL).
export function withParams(view, changes) {
  return { ...view, params: { ...view.params, ...changes } };
}

// Link helpers so pages never assemble hashes by hand.
export const experimentsLink = (params = {}) =>
  formatHash(withDefaults({ page: 'experiments', id: null, params }));
export const experimentLink = (id, params = {}) =>
  formatHash(withDefaults({ page: 'experiment', id, params }));
export const mapLink = (id, params = {}) => formatHash(withDefaults({ page: 'map', id, params }));
export const mapsLink = (params = {}) => formatHash(withDefaults({ page: 'maps', id: null, params }));
export const studiesLink = () => formatHash(withDefaults({ page: 'studies', id: null, params: {} }));
export const studyLink = (id) => formatHash(withDefaults({ page: 'study', id, params: {} }));
export const ecsLink = (params = {}) => formatHash(withDefaults({ page: 'ecs', id: null, params }));
