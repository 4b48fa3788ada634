// Hash router: parses the URL into a view (state.js), mounts the page for it, and hands later
// changes of the same page to its update() so plots and the 3-D scene are updated in place
// rather than rebuilt.
import { parseHash } from './state.js';
import {
  getEcs, getExperiment, getHealth, getMap, getPlanners, getStudy, getSummary, getVoxels, listExperiments, listMaps, listStudies,
  onUnauthorized, prefetch,
} from './api.js';
import { mapsListQuery } from './maps.js';
import { loadPlotly } from './plotly.js';
import { ecsQuery } from './plots/ecs-scatter.js';
import { mountTokenControl, onTokenChange } from './token-control.js';

// Pages load on demand: the ECS page never downloads three.js, the experiments list never
// waits for Plotly.
const pages = {
  experiments: () => import('./pages/experiments.js'),
  experiment: () => import('./pages/experiment.js'),
  ecs: () => import('./pages/ecs.js'),
  map: () => import('./pages/map.js'),
  maps: () => import('./pages/maps.js'),
  studies: () => import('./pages/studies.js'),
  study: () => import('./pages/study.js'),
};
// Pages whose first paint is a plot start Plotly before their own module arrives.
const plotFirst = new Set(['ecs']);
// The first requests of each page, started before its module graph has loaded (must match what
// the page asks for; api.js hands the in-flight responses over). Each returns its promises:
// the page sees an error when it asks, so here it is only caught (a refused read of a --private
// server must not become an unhandled rejection).
const firstRequests = {
  experiments: () => [listExperiments(), getPlanners()],
  experiment: (v) => [getExperiment(v.id), getSummary(v.id, v.params)],
  ecs: (v) => [getEcs(ecsQuery(v.params))],
  map: (v) => [getMap(v.id), getVoxels(v.id)],
  maps: (v) => [listMaps(mapsListQuery(v.params)), getPlanners()],
  studies: () => [listStudies(), getPlanners()],
  study: (v) => [getStudy(v.id)],
};
// The navigation entry a page belongs to (a single experiment under the list, a map under Maps).
const navOf = { experiment: 'experiments', map: 'maps', study: 'studies' };
const root = document.getElementById('app');
let current = null; // {page, id, instance}
let routing = 0; // guards against a slow page module finishing after a newer route
// A read of the current page was refused with 401 (a --private server without the right
// token): its data never came, so once a token is set the page loads again. Writes refused
// with 401 leave the page alone, so what was typed into a form stays for the retry.
let readRefused = false;

// force: mount the page afresh even when only its parameters would change.
async function route({ force = false } = {}) {
  const view = parseHash(location.hash);
  for (const a of document.querySelectorAll('[data-nav]')) {
    a.classList.toggle('active', a.dataset.nav === (navOf[view.page] ?? view.page));
  }
  if (!force && current && current.page === view.page && current.id === view.id && current.instance.update) {
    current.instance.update(view);
    return;
  }
  readRefused = false;
  const token = ++routing;
  prefetch(() => { for (const p of firstRequests[view.page](view)) p.catch(() => {}); });
  // The ECS page's 3-D view needs the full bundle (scatter3d); every other plot the cartesian one.
  if (plotFirst.has(view.page)) loadPlotly(view.params?.view === '3d' ? 'full' : 'cartesian').catch(() => {});
  const module = await pages[view.page]();
  if (token !== routing) return;
  current?.instance.unmount?.();
  root.replaceChildren();
  const instance = module.mount(root, view);
  current = { page: view.page, id: view.id, instance };
}

mountTokenControl(document.getElementById('token-control'));
onUnauthorized(({ method }) => { if (method === 'GET') readRefused = true; });
onTokenChange(() => {
  if (!readRefused || !current) return;
  readRefused = false;
  // A page with forms that load on their own (the maps page's upload) retries its lists
  // without rebuilding them; the others mount again.
  if (current.instance.retry) current.instance.retry();
  else route({ force: true });
});

window.addEventListener('hashchange', () => route());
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
