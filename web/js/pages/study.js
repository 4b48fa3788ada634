// One tuning study (docs/tuning.md): status with cancel and delete, the optimisation history
// (objective per trial and the best so far), parameter importances, the held-out comparison
// (start vs tuned success with Wilson intervals), the trials table, and "use the best
// parameters", which opens the experiment form filled with them. The study's `study` events
// reload it while it runs. Each plot exports PNG, SVG and CSV (plot-panel.js).
import { h, replaceChildren } from '../dom.js';
import { cancelStudy, deleteStudy, getPlanners, getStudy, isUnauthorized, subscribeEvents } from '../api.js';
import { unauthorizedNotice } from '../token-control.js';
import { experimentLink, studiesLink } from '../state.js';
import { formatFixed } from '../format.js';
import { markDrawn } from '../perf.js';
import { plotPanel } from './plot-panel.js';
import { experimentForm } from './experiment-form.js';
import {
  bestPreset, heldOutFigure, heldOutRows, historyFigure, historyRows, importanceFigure, importanceRows,
} from './studies-figures.js';

const active = (s) => s.status === 'queued' || s.status === 'running';

export function mount(root, view) {
  const id = view.id;
  const headEl = h('div', { 'data-testid': 'study-head' }, h('p', { class: 'loading' }, 'Loading…'));
  const errorEl = h('div', { class: 'error', role: 'alert' });
  const history = plotPanel({ testid: 'study-history' });
  const importances = plotPanel({ testid: 'study-importances' });
  const heldOut = plotPanel({ testid: 'study-heldout' });
  const bestEl = h('div', { 'data-testid': 'study-best' });
  const formHost = h('div', { 'data-testid': 'study-experiment-form' });
  const tableEl = h('div', { 'data-testid': 'study-trials' });
  root.append(
    h('section', { class: 'panel' }, headEl, errorEl),
    h('section', { class: 'panel' }, h('h3', {}, 'Optimisation history'), history.el),
    h('section', { class: 'panel' }, h('h3', {}, 'Parameter importances'), importances.el,
      h('p', { class: 'hint' }, 'Share of the objective\'s variance each parameter explains (fANOVA, Optuna\'s default estimator; a one-way ANOVA share where scikit-learn is not installed; docs/tuning.md).')),
    h('section', { class: 'panel' }, h('h3', {}, 'Held-out maps: start vs tuned'), heldOut.el),
    h('section', { class: 'panel' }, h('h3', {}, 'Best parameters'), bestEl, formHost),
    h('section', { class: 'panel' }, h('h3', {}, 'Trials'), tableEl),
  );
  let study = null;
  let drawn = false;
  const showError = (err) => {
    if (isUnauthorized(err)) replaceChildren(errorEl, unauthorizedNotice(err, { then: 'the study loads' }));
    else errorEl.textContent = err ? String(err.message ?? err) : '';
  };
  const fileName = (plot) => (ext) => `study-${id}_${plot}.${ext}`;

  async function act(fn) {
    try {
      await fn(id);
      if (fn === deleteStudy) location.hash = studiesLink();
      else await load();
    } catch (err) {
      showError(err);
    }
  }

  function renderHead(s) {
    const req = s.request ?? {};
    replaceChildren(headEl,
      h('h2', {}, `Study #${s.id}: ${s.name}`),
      h('p', {},
        h('span', { class: `badge ${s.status}`, 'data-testid': 'study-status', 'data-status': s.status }, s.status), ' ',
        `${s.progress.done} of ${s.progress.total} trials · ${req.frontend} · objective: success rate `,
        req.backend ? `with ${req.backend}` : 'of the front-end', `, then ${req.objective?.cost} · seed ${req.seed}`),
      s.error ? h('p', { class: 'error-text' }, s.error) : null,
      h('p', {},
        active(s) ? h('button', { type: 'button', 'data-action': 'cancel', onclick: () => act(cancelStudy) }, 'Cancel') : null, ' ',
        h('button', { type: 'button', class: 'danger', 'data-action': 'delete', onclick: () => act(deleteStudy) }, 'Delete (with its experiments)')));
  }

  function renderBest(s) {
    if (!s.best) return replaceChildren(bestEl, h('p', { class: 'empty' }, 'No trial has finished yet.'));
    replaceChildren(bestEl,
      h('p', {}, `Trial ${s.best.number}: ${s.best.successes}/${s.best.trials} solved, objective ${formatFixed(s.best.value, 4)}`),
      h('pre', { 'data-testid': 'study-best-params' }, JSON.stringify(s.best.params, null, 1)),
      h('button', {
        type: 'button', class: 'primary', 'data-action': 'use-best',
        onclick: () => getPlanners().then((planners) => replaceChildren(formHost,
          experimentForm(planners, { preset: bestPreset(s), onSubmitted: (eid) => { location.hash = experimentLink(eid); } })))
          .catch(showError),
      }, 'Use the best parameters'));
  }

  function renderTable(s) {
    const names = Object.keys(s.request?.params ?? {});
    replaceChildren(tableEl, h('table', { class: 'data compact' },
      h('thead', {}, h('tr', {}, ['trial', ...names, 'solved', 'cost', 'objective', 'experiment'].map((t) => h('th', {}, t)))),
      h('tbody', {}, s.history.map((t) => h('tr', { 'data-trial': t.number, class: s.best?.number === t.number ? 'best' : '' },
        h('td', {}, String(t.number)),
        names.map((n) => h('td', {}, typeof t.params[n] === 'number' ? formatFixed(t.params[n], 4) : String(t.params[n] ?? ''))),
        h('td', {}, `${t.successes}/${t.trials}`),
        h('td', {}, formatFixed(t.cost, 2)),
        h('td', { 'data-value': t.value ?? '' }, t.value === null ? t.state : formatFixed(t.value, 4)),
        h('td', {}, t.experiment_id ? h('a', { href: experimentLink(t.experiment_id) }, `#${t.experiment_id}`) : ''))))));
  }

  async function load() {
    try {
      const s = await getStudy(id);
      study = s;
      errorEl.textContent = '';
      renderHead(s);
      renderBest(s);
      renderTable(s);
      await history.draw(historyFigure(s.history), { name: fileName('history'), rows: () => historyRows(s.history), empty: 'No trial has finished yet.' });
      await importances.draw(importanceFigure(s.importances), { name: fileName('importances'), rows: () => importanceRows(s.importances), empty: 'Importances need three finished trials.' });
      await heldOut.draw(heldOutFigure(s.held_out), { name: fileName('heldout'), rows: () => heldOutRows(s.held_out), empty: s.request?.held_out ? 'Judged once the search is done.' : 'This study has no held-out maps.' });
      history.el.dataset.trials = String(s.history.filter((t) => t.value !== null).length);
      if (!drawn) {
        drawn = true;
        markDrawn('study');
      }
    } catch (err) {
      showError(err);
      history.fail(err);
    }
  }

  let pending = null;
  const close = subscribeEvents({
    onStudy: (e) => {
      if (e.id !== id || pending) return;
      pending = setTimeout(() => { pending = null; load(); }, 200);
    },
  });
  load();
  return {
    unmount() {
      close();
      clearTimeout(pending);
      history.unmount();
      importances.unmount();
      heldOut.unmount();
    },
    study: () => study,
  };
}
