// Plotly as a module. The dist bundles are UMD (they set window.Plotly), so neither is a
// blocking <script> in index.html: loadPlotly() adds the <script> tag on first use, and pages
// that need a plot start it alongside their API request (main.js), or after their tables are on
// screen (the experiment page). Two bundles of the same Plotly: the cartesian one (1.5 MB:
// scatter, bar, box, violin, heatmap, histogram) draws every 2-D figure; the full one (4.8 MB)
// is fetched only when a figure has a trace the cartesian one lacks (the ECS page's 3-D view,
// scatter3d). A fresh browser's first visit spent most of its CPU compiling and initialising
// the full bundle (docs/benchmarks.md, "First visit of a fresh browser, session 4"). Once the
// full bundle is loaded it replaces window.Plotly and serves every figure.
const bundles = {
  cartesian: '/node_modules/plotly.js-cartesian-dist-min/plotly-cartesian.min.js',
  full: '/node_modules/plotly.js-dist-min/plotly.min.js',
};
// The trace types the cartesian bundle registers (its package's index lists them).
const cartesianTraces = new Set(['scatter', 'bar', 'box', 'heatmap', 'histogram', 'histogram2d', 'histogram2dcontour',
  'contour', 'scatterternary', 'violin', 'image', 'pie']);
const instances = {}; // bundle -> its Plotly object, once loaded
const loading = {};
const drawnBy = new WeakMap(); // element -> the Plotly object that drew it

// The bundle a figure needs: the cartesian one unless a trace is of another type.
export const bundleFor = (figure) => (figure.data.every((t) => cartesianTraces.has(t.type ?? 'scatter')) ? 'cartesian' : 'full');

// Resolves to a Plotly that draws what `bundle` draws: the full one once it is loaded.
export function loadPlotly(bundle = 'cartesian') {
  const ready = instances.full ?? instances[bundle];
  if (ready) return Promise.resolve(ready);
  loading[bundle] ??= new Promise((resolve, reject) => {
    const script = document.createElement('script');
    script.src = bundles[bundle];
    script.async = true;
    script.onload = () => {
      instances[bundle] = globalThis.Plotly;
      // Whichever finished last set window.Plotly: keep it the most capable one.
      globalThis.Plotly = instances.full ?? instances.cartesian;
      resolve();
    };
    script.onerror = () => {
      loading[bundle] = null;
      reject(new Error(`cannot load Plotly from ${bundles[bundle]}`));
    };
    document.head.append(script);
  });
  return loading[bundle].then(() => instances.full ?? instances[bundle]);
}

// Plotly.react (updates in place), resolving once the figure is drawn. An element drawn by the
// other bundle is purged first: the two share no state.
export async function react(el, figure, config = {}) {
  const Plotly = await loadPlotly(bundleFor(figure));
  const before = drawnBy.get(el);
  if (before && before !== Plotly) before.purge(el);
  drawnBy.set(el, Plotly);
  return Plotly.react(el, figure.data, figure.layout, { displaylogo: false, responsive: true, ...config });
}

// The Plotly that drew el (for its exports).
export const plotlyOf = (el) => drawnBy.get(el) ?? globalThis.Plotly;

export function purge(el) {
  drawnBy.get(el)?.purge(el);
  drawnBy.delete(el);
}
