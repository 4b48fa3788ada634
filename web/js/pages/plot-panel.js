// One plot with its export buttons: PNG and SVG of the figure as drawn (Plotly's image export),
// and CSV of the numbers it was drawn from. File names come from the caller (plots/export.js),
// so they carry the page's filters. `data-state` (loading, ready, empty, error) and the plot's
// own `data` (Plotly keeps it on the element) are what the browser tests read.
import { h, replaceChildren } from '../dom.js';
import { plotlyOf, purge, react } from '../plotly.js';
import { toCsv } from '../plots/export.js';

// The latest answer of one aggregate request: the same query takes the promise already asked
// for (a prefetch made while the page's tables load), a new query or `force` (new trials) asks
// again, and a failed request is forgotten so the next load retries.
export function latestFetch(fetcher) {
  let key = null;
  let promise = null;
  return (query, { force = false } = {}) => {
    const k = JSON.stringify(query);
    if (force || k !== key || !promise) {
      key = k;
      const p = fetcher(query);
      promise = p;
      p.catch(() => { if (promise === p) promise = null; });
    }
    return promise;
  };
}

export function saveText(name, text, type = 'text/csv') {
  const href = URL.createObjectURL(new Blob([text], { type }));
  h('a', { href, download: name }).click();
  setTimeout(() => URL.revokeObjectURL(href), 60_000);
}

// testid: the panel's data-testid; className: the plot element's extra class (its height).
export function plotPanel({ testid, className = '' }) {
  let exportInfo = null; // {name(ext), rows()}
  const plotEl = h('div', { class: `plot ${className}`.trim(), 'data-testid': `${testid}-plot` });
  const messageEl = h('p', { class: 'meta', 'data-testid': `${testid}-message` });
  const button = (format) => h('button', {
    type: 'button', 'data-export': format,
    onclick: () => exportAs(format),
  }, format.toUpperCase());
  const el = h('div', { class: 'plot-panel', 'data-testid': testid, 'data-state': 'loading' },
    plotEl, messageEl, h('p', { class: 'exports' }, 'Export: ', button('png'), ' ', button('svg'), ' ', button('csv')));

  async function exportAs(format) {
    if (!exportInfo) return;
    const name = exportInfo.name(format);
    if (format === 'csv') {
      saveText(name, toCsv(exportInfo.rows()));
      return;
    }
    const Plotly = plotlyOf(plotEl);
    // Plotly adds the extension itself.
    await Plotly.downloadImage(plotEl, {
      format, filename: name.replace(/\.[a-z]+$/, ''), width: plotEl.clientWidth || 900, height: plotEl.clientHeight || 450,
    });
  }

  return {
    el,
    plotEl,
    // Draws (in place) and arms the exports; an empty figure shows `empty` instead.
    async draw(figure, { name, rows, empty = 'Nothing to plot.', message = '' }) {
      exportInfo = { name, rows };
      const hasData = figure.data.some((t) => (t.x?.length ?? 0) > 0 || (t.y?.length ?? 0) > 0 || (t.q1?.length ?? 0) > 0);
      plotEl.hidden = !hasData;
      messageEl.textContent = hasData ? message : empty;
      if (hasData) {
        const t0 = performance.now();
        await react(plotEl, figure);
        // Each draw's time, for scripts/bench_plots.mjs.
        performance.measure(`mpbench:plot:${testid}`, { start: t0, end: performance.now() });
      }
      el.dataset.state = hasData ? 'ready' : 'empty';
      el.dataset.traces = String(figure.data.length);
    },
    fail(err, node = null) {
      el.dataset.state = 'error';
      plotEl.hidden = true;
      if (node) replaceChildren(messageEl, node);
      else messageEl.textContent = err.message;
    },
    unmount() {
      purge(plotEl);
    },
  };
}
