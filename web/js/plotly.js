// Plotly as a module: the dist bundle is loaded by a <script> tag in index.html (it is UMD and
// sets window.Plotly), so pages import it from here rather than touching the global.
export const Plotly = globalThis.Plotly;

// Plotly.react, resolving once the figure is drawn (what the pages' "drawn" marks wait for).
export const react = (el, figure, config = {}) =>
  Plotly.react(el, figure.data, figure.layout, { displaylogo: false, responsive: true, ...config });

export const purge = (el) => Plotly?.purge(el);
