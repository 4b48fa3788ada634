// Plotly as a module. The dist bundle is UMD (it sets window.Plotly) and ~4.8 MB, so it is not
// a blocking <script> in index.html: loadPlotly() adds the <script> tag on first use, and
// pages that need a plot start it alongside their API request (the ECS page), or after their
// tables are on screen (the experiment page). The browser streams and compiles an async
// script off the main thread, which is most of the win on a small machine.
const src = '/node_modules/plotly.js-dist-min/plotly.min.js';
let loading = null;

export function loadPlotly() {
  if (globalThis.Plotly) return Promise.resolve(globalThis.Plotly);
  loading ??= new Promise((resolve, reject) => {
    const script = document.createElement('script');
    script.src = src;
    script.async = true;
    script.onload = () => resolve(globalThis.Plotly);
    script.onerror = () => {
      loading = null;
      reject(new Error(`cannot load Plotly from ${src}`));
    };
    document.head.append(script);
  });
  return loading;
}

// Plotly.react (updates in place), resolving once the figure is drawn.
export async function react(el, figure, config = {}) {
  const Plotly = await loadPlotly();
  return Plotly.react(el, figure.data, figure.layout, { displaylogo: false, responsive: true, ...config });
}

export const purge = (el) => globalThis.Plotly?.purge(el);
