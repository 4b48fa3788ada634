// The experiment page's plots: distributions per pair, success against complexity and the
// paired comparison, for the page's filters (map kind, front-end, back-end) and the plot
// choices in the URL (state.js). Each section asks the server for its aggregate (the server
// reduces any number of trials to a few hundred numbers) and draws with Plotly.react, so while
// the experiment runs the page's refresh updates the figures in place.
//
// When all three are drawn the first time, 'mpbench:drawn:experiment-plots' is marked (and
// `data-drawn` set on the sections' container), beside the page's own mark for its tables.
import { h } from '../dom.js';
import { distributionsSection } from './distributions-section.js';
import { successEcsSection } from './success-ecs-section.js';
import { pairedSection } from './paired-section.js';

export const filtersOf = (view) => ({ kind: view.params.kind, frontend: view.params.frontend, backend: view.params.backend });
export const filePartsOf = (view) => [['kind', view.params.kind], ['frontend', view.params.frontend], ['backend', view.params.backend]];

// The experiment's planner pairs from its spec, front-end major as in the runner.
export const specPairs = (spec) =>
  (spec?.frontends ?? []).flatMap((frontend) => (spec?.backends ?? []).map((backend) => ({ frontend, backend })));

// id: the experiment; go(changes): change the URL's parameters; spec(): the experiment's spec;
// errorNode(err): what to show for an error (the token notice for a 401), or null.
export function experimentPlots({ id, go, spec, errorNode }) {
  const ctx = { id, go, filters: filtersOf, fileParts: filePartsOf, pairs: () => specPairs(spec()), errorNode };
  const sections = [distributionsSection(ctx), successEcsSection(ctx), pairedSection(ctx)];
  const el = h('div', { class: 'experiment-plots', 'data-testid': 'experiment-plots' }, sections.map((s) => s.el));
  let inFlight = null;
  let again = null; // a load asked for while one runs: the latest wins
  let drawn = false;
  let lastLoadMs = 0; // how long the last load took (the server's aggregates, then drawing)
  let lastLoadEnd = -Infinity;
  let refreshTimer = null;

  async function run(view, options) {
    const t0 = performance.now();
    await Promise.all(sections.map((s) => s.load(view, options)));
    lastLoadEnd = performance.now();
    lastLoadMs = lastLoadEnd - t0;
    if (!drawn) {
      drawn = true;
      performance.mark('mpbench:drawn:experiment-plots');
      el.dataset.drawn = '1';
      window.dispatchEvent(new CustomEvent('mpbench:drawn', { detail: { name: 'experiment-plots', at: performance.now() } }));
    }
    el.dataset.loads = String(Number(el.dataset.loads ?? 0) + 1);
  }

  // Loads for `view`; `force` refetches even when the request is unchanged (new trials).
  function load(view, options = {}) {
    if (inFlight) {
      again = { view, options: { force: options.force || again?.options.force } };
      return inFlight;
    }
    inFlight = run(view, options).finally(() => {
      inFlight = null;
      if (again) {
        const next = again;
        again = null;
        load(next.view, next.options);
      }
    });
    return inFlight;
  }

  // New trials: a load with fresh aggregates, at most one per five times the last load took
  // (a 1,000,000-trial experiment's cold aggregates take seconds of server CPU, so the plots
  // then refresh every half minute or so rather than with every 2 s progress refresh, and a
  // small experiment's every time); `final` (the experiment ended) refreshes at once.
  function refresh(view, { final = false } = {}) {
    clearTimeout(refreshTimer);
    refreshTimer = null;
    const wait = lastLoadEnd + 5 * lastLoadMs - performance.now();
    if (final || wait <= 0) return load(view, { force: true });
    refreshTimer = setTimeout(() => {
      refreshTimer = null;
      load(view, { force: true });
    }, wait);
    return inFlight ?? Promise.resolve();
  }

  return {
    el,
    refresh,
    // Asks for the aggregates that need no spec while the page's tables load; load() draws them.
    prefetch(view) {
      for (const s of sections) s.prefetch?.(view);
    },
    load,
    unmount() {
      clearTimeout(refreshTimer);
      for (const s of sections) s.unmount();
    },
  };
}
