// The study page's figures, from GET /api/studies/{id} as it comes (docs/api.md, "Studies").
// Pure: no DOM, testable in Node; the page draws them with plot-panel.js.
import { categorical } from '../plots/palette.js';

const finite = (v) => typeof v === 'number' && Number.isFinite(v);

// Optimisation history: each finished trial's objective, and the best so far as a step line.
export function historyFigure(history) {
  const done = history.filter((t) => finite(t.value));
  return {
    data: [
      {
        type: 'scatter', mode: 'markers', name: 'objective',
        x: done.map((t) => t.number), y: done.map((t) => t.value),
        text: done.map((t) => `${t.successes}/${t.trials} solved · ${JSON.stringify(t.params)}`),
        hovertemplate: 'trial %{x}: %{y:.4f}<br>%{text}<extra></extra>',
        marker: { color: categorical[0], size: 8 },
      },
      {
        type: 'scatter', mode: 'lines', name: 'best so far', line: { shape: 'hv', color: categorical[3] },
        x: done.map((t) => t.number), y: done.map((t) => t.best_value),
      },
    ],
    layout: {
      margin: { t: 20, r: 20, b: 50, l: 70 },
      xaxis: { title: { text: 'trial' }, dtick: done.length <= 20 ? 1 : undefined },
      yaxis: { title: { text: 'objective (success rate, then cost)' } },
      legend: { orientation: 'h', y: 1.12 },
    },
  };
}

export const historyRows = (history) => history.map((t) => ({
  number: t.number, state: t.state, value: t.value, best_value: t.best_value, trials: t.trials,
  successes: t.successes, cost: t.cost, experiment_id: t.experiment_id, ...prefixed(t.params),
}));

const prefixed = (params) => Object.fromEntries(Object.entries(params ?? {}).map(([k, v]) => [`param_${k}`, v]));

// Parameter importances as horizontal bars, largest on top.
export function importanceFigure(importances) {
  const entries = Object.entries(importances ?? {}).sort((a, b) => a[1] - b[1]);
  return {
    data: [{
      type: 'bar', orientation: 'h', name: 'importance',
      x: entries.map(([, v]) => v), y: entries.map(([k]) => k),
      marker: { color: categorical[2] },
      hovertemplate: '%{y}: %{x:.3f}<extra></extra>',
    }],
    layout: {
      margin: { t: 20, r: 20, b: 50, l: 140 },
      xaxis: { title: { text: 'share of the objective\'s variance' }, range: [0, 1] },
    },
  };
}

export const importanceRows = (importances) => Object.entries(importances ?? {}).map(([param, share]) => ({ param, share }));

// Held-out success of the start and the tuned parameters, with their Wilson 95 % intervals.
export function heldOutFigure(heldOut) {
  const rows = heldOutRows(heldOut);
  return {
    data: [{
      type: 'bar', name: 'held-out success',
      x: rows.map((r) => r.set), y: rows.map((r) => r.rate),
      error_y: {
        type: 'data', symmetric: false,
        array: rows.map((r) => r.wilson_high - r.rate), arrayminus: rows.map((r) => r.rate - r.wilson_low),
      },
      text: rows.map((r) => `${r.successes}/${r.trials}`), textposition: 'outside',
      marker: { color: rows.map((r) => (r.set === 'tuned' ? categorical[2] : categorical[7])) },
    }],
    layout: {
      margin: { t: 20, r: 20, b: 50, l: 70 },
      yaxis: { title: { text: 'success rate (Wilson 95 %)' }, range: [0, 1.1], tickformat: '.0%' },
    },
  };
}

export function heldOutRows(heldOut) {
  return ['start', 'tuned'].filter((k) => heldOut?.[k]).map((k) => {
    const h = heldOut[k];
    return {
      set: k, successes: h.successes, trials: h.trials, rate: h.rate,
      wilson_low: h.wilson95[0], wilson_high: h.wilson95[1], cost: h.cost, experiment_id: h.experiment_id,
      ...prefixed(h.params),
    };
  });
}

// A tuned name's planner (docs/tuning.md, "Several planners"): "range" is the front-end's,
// "gcopter.rho" the back-end's rho (a "FRONTEND.param" name is the front-end's too).
export function tunedOwner(name, request) {
  const dot = name.indexOf('.');
  const prefix = dot < 0 ? null : name.slice(0, dot);
  if (prefix !== null && (prefix === request.backend || prefix === request.frontend)) {
    const ofBackend = prefix === request.backend;
    return { group: ofBackend ? 'backend_params' : 'frontend_params', planner: prefix, param: name.slice(dot + 1) };
  }
  return { group: 'frontend_params', planner: request.frontend, param: name };
}

// The experiment form's preset for "use the best parameters": the study's front-end (and
// back-end) ticked, each planner's best values as its frontend_params / backend_params.
export function bestPreset(study) {
  const req = study.request ?? {};
  const frontend = req.frontend;
  const extra = { frontend_params: { [frontend]: {} } };
  for (const [name, value] of Object.entries(study.best?.params ?? {})) {
    const { group, planner, param } = tunedOwner(name, req);
    ((extra[group] ??= {})[planner] ??= {})[param] = value;
  }
  return {
    frontends: frontend ? [frontend] : [],
    backends: req.backend ? [req.backend] : [],
    extra: JSON.stringify(extra),
    name: `${study.name} (best of study ${study.id})`,
  };
}
