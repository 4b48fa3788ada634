// Hash router: parses the URL into a view (state.js), mounts the page for it, and hands later
// changes of the same page to its update() so plots and the 3-D scene are updated in place
// rather than rebuilt.
import { parseHash } from './state.js';
import { getHealth } from './api.js';
import * as experimentsPage from './pages/experiments.js';
import * as experimentPage from './pages/experiment.js';
import * as ecsPage from './pages/ecs.js';
import * as mapPage from './pages/map.js';

const pages = { experiments: experimentsPage, experiment: experimentPage, ecs: ecsPage, map: mapPage };
const root = document.getElementById('app');
let current = null; // {page, id, instance}

function route() {
  const view = parseHash(location.hash);
  for (const a of document.querySelectorAll('[data-nav]')) {
    a.classList.toggle('active', a.dataset.nav === view.page || (a.dataset.nav === 'experiments' && view.page === 'experiment'));
  }
  if (current && current.page === view.page && current.id === view.id && current.instance.update) {
    current.instance.update(view);
    return;
  }
  current?.instance.unmount?.();
  root.replaceChildren();
  const instance = pages[view.page].mount(root, view);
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
