// Hash router: parses the URL into a view (state.js), mounts the page for it, and hands later
// changes of the same page to its update() so plots and the 3-D scene are updated in place
// rather than rebuilt.
import { parseHash } from './state.js';
import {
  getEcs, getExperiment, getHealth, getMap, getPlanners, getSummary, getVoxels, listExperiments, listMaps, prefetch,
} from './api.js';
import { mapsListQuery } from './maps.js';
import { loadPlotly } from './plotly.js';

// Pages load on demand: the ECS page never downloads three.js, the experiments list never
// waits for Plotly.
const pages = {
  experiments: () => import('./pages/experiments.js'),
  experiment: () => import('./pages/experiment.js'),
  ecs: () => import('./pages/ecs.js'),
  map: () => import('./pages/map.js'),
  maps: () => import('./pages/maps.js'),
};
// Pages whose first paint is a plot start Plotly before their own module arrives.
const plotFirst = new Set(['ecs']);
// The first requests of each page, started before its module graph has loaded (must match what
// the page asks for; api.js hands the in-flight responses over).
const firstRequests = {
  experiments: () => { listExperiments(); getPlanners(); },
  experiment: (v) => { getExperiment(v.id); getSummary(v.id, v.params); },
  ecs: (v) => { getEcs({ experimentId: v.params.experiment ?? undefined }); },
  map: (v) => { getMap(v.id); getVoxels(v.id); },
  maps: (v) => { listMaps(mapsListQuery(v.params)); getPlanners(); },
};
// The navigation entry a page belongs to (a single experiment under the list, a map under Maps).
const navOf = { experiment: 'experiments', map: 'maps' };
const root = document.getElementById('app');
let current = null; // {page, id, instance}
let routing = 0; // guards against a slow page module finishing after a newer route

async function route() {
  const view = parseHash(location.hash);
  for (const a of document.querySelectorAll('[data-nav]')) {
    a.classList.toggle('active', a.dataset.nav === (navOf[view.page] ?? view.page));
  }
  if (current && current.page === view.page && current.id === view.id && current.instance.update) {
    current.instance.update(view);
    return;
  }
  const token = ++routing;
  prefetch(() => firstRequests[view.page](view));
  if (plotFirst.has(view.page)) loadPlotly().catch(() => {});
  const module = await pages[view.page]();
  if (token !== routing) return;
  current?.instance.unmount?.();
  root.replaceChildren();
  const instance = module.mount(root, view);
  current = { page: view.page, id: view.id, instance };
}

window.addEventListener('hashchange', route);
route();

getHealth()
  .then((h) => {
    const el = document.getElementById('health');
    el.textContent = `server ${h.version ?? ''} · ${h.workers ?? '?'} workers`;
    el.classList.add('ok');
  })
  .catch((err) => {
    const el = document.getElementById('health');
    el.textContent = `server unreachable: ${err.message}`;
    el.classList.add('bad');
  });
