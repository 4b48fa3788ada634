// Studies page (docs/tuning.md): the tuning studies with live status (the event stream's
// `study` events) and the form that submits one. The form is built from GET /api/planners: a
// front-end and the back-end it is judged with, which of their parameters to tune over which
// range (inside the declared one; empty = the declared bound; a back-end's named "BACKEND.param",
// one joint search space), the objective, and the judged and held-out map sets in spec form. The
// server checks everything and its refusal is shown verbatim.
import { h, replaceChildren } from '../dom.js';
import { ApiError, getPlanners, isUnauthorized, listStudies, submitStudy, subscribeEvents } from '../api.js';
import { unauthorizedNotice } from '../token-control.js';
import { studyLink } from '../state.js';
import { displayName, formatDate } from '../format.js';
import { markDrawn } from '../perf.js';

const defaultSpec = {
  seed: 1,
  maps: [{ kind: 'maze', count: 20, params: { p: [0, 1] } }, { kind: 'obstacle', count: 20 }],
  problems_per_map: 1,
  budget_ms: 200,
};
const defaultHeldOut = { seed: 2 };
const pretty = (v) => JSON.stringify(v, null, 1);

export function mount(root) {
  const listEl = h('div', { 'data-testid': 'study-list' }, h('p', { class: 'loading' }, 'Loading…'));
  const errorEl = h('div', { class: 'error', role: 'alert' });
  const formHost = h('div', {}, h('p', { class: 'loading' }, 'Loading planners…'));
  root.append(
    h('section', { class: 'panel' }, h('h2', {}, 'Tuning studies'), errorEl, listEl),
    h('section', { class: 'panel' }, h('h2', {}, 'New study'), formHost),
  );
  const showError = (err) => {
    if (isUnauthorized(err)) replaceChildren(errorEl, unauthorizedNotice(err, { then: 'the list loads' }));
    else errorEl.textContent = String(err?.message ?? err);
  };

  let refreshing = null;
  const refresh = () => {
    refreshing ??= listStudies()
      .then((studies) => renderList(listEl, studies))
      .catch(showError)
      .finally(() => { refreshing = null; });
    return refreshing;
  };
  Promise.all([refresh(), getPlanners()])
    .then(([, planners]) => {
      replaceChildren(formHost, studyForm(planners, { onSubmitted: (id) => { location.hash = studyLink(id); } }));
      markDrawn('studies');
    })
    .catch(showError);
  const close = subscribeEvents({ onStudy: () => refresh() });
  return { unmount: close, retry: () => refresh() };
}

function renderList(el, studies) {
  if (!studies.length) return replaceChildren(el, h('p', { class: 'empty' }, 'No studies yet: submit one below.'));
  const row = (s) => h('tr', { 'data-study-id': s.id },
    h('td', {}, h('a', { href: studyLink(s.id) }, `#${s.id}`)),
    h('td', {}, s.name),
    h('td', {}, displayName(s.request?.frontend ?? ''), s.request?.backend ? ` + ${displayName(s.request.backend)}` : ''),
    h('td', { class: 'status', 'data-status': s.status }, h('span', { class: `badge ${s.status}` }, s.status),
      s.error ? h('span', { class: 'error-text', title: s.error }, ' ⚠') : null),
    h('td', { class: 'progress' }, `${s.progress.done} / ${s.progress.total}`),
    h('td', {}, s.best ? `${s.best.successes}/${s.best.trials} · ${s.best.value.toFixed(4)}` : '—'),
    h('td', {}, formatDate(s.created)));
  replaceChildren(el, h('table', { class: 'data' },
    h('thead', {}, h('tr', {}, ['Id', 'Name', 'Front-end', 'Status', 'Trials', 'Best (solved · objective)', 'Created'].map((t) => h('th', {}, t)))),
    h('tbody', {}, studies.map(row))));
}

// The study form. Tuned parameters: a checkbox per ParamSpec of the front-end and of the judged
// back-end (if any), with an optional narrower range and a log scale for numbers; choice
// parameters are tuned over all their choices.
export function studyForm(planners, { onSubmitted }) {
  const frontends = (planners.frontends ?? []).filter((f) => f.params?.length);
  const state = { frontend: frontends[0]?.name ?? '', tuned: new Map() };
  const paramsEl = h('div', { class: 'params', 'data-testid': 'study-params' });
  const errorsEl = h('div', { class: 'form-errors', role: 'alert', 'data-testid': 'study-form-errors' });
  const field = (name, value, attrs = {}) => h('input', { name, value, ...attrs });
  const nameEl = field('name', 'study', { type: 'text' });
  const trialsEl = field('n_trials', '20', { type: 'number', min: 1, step: 1 });
  const seedEl = field('seed', '1', { type: 'number', min: 0, step: 1 });
  const backendEl = h('select', { name: 'backend', onchange: () => renderParams() },
    h('option', { value: '' }, 'front-end success alone'),
    (planners.backends ?? []).map((b) => h('option', { value: b.name }, `total success with ${displayName(b.name)}`)));
  const costEl = h('select', { name: 'cost' },
    h('option', { value: 'compute_ms' }, 'then compute time'),
    h('option', { value: 'duration_s' }, 'then trajectory duration'));
  const specEl = h('textarea', { name: 'spec', rows: 6, cols: 70, spellcheck: false });
  const heldEl = h('textarea', { name: 'held_out', rows: 2, cols: 70, spellcheck: false });
  specEl.value = pretty(defaultSpec); // a textarea's text is its value property, not an attribute
  heldEl.value = pretty(defaultHeldOut);

  // One row per ParamSpec; `name` is the tuned name ("range", or "gcopter.rho" for a back-end's).
  const paramRow = (p, name) => {
    const entry = { on: false, low: '', high: '', log: false };
    state.tuned.set(name, entry);
    const title = `${p.help ?? ''} (default ${p.default}${p.choices ? '' : `, range [${p.min}, ${p.max}]`})`;
    const box = h('input', { type: 'checkbox', name: `tune-${name}`, onchange: (e) => { entry.on = e.target.checked; } });
    if (p.choices?.length) return h('label', { class: 'param', title }, box, ' ', name, ` (${p.choices.join(' | ')})`);
    const num = (which, placeholder) => h('input', {
      type: 'number', name: `${which}-${name}`, placeholder: String(placeholder), step: 'any',
      oninput: (e) => { entry[which] = e.target.value; },
    });
    return h('label', { class: 'param', title }, box, ' ', h('span', { class: 'param-name' }, name),
      num('low', p.min), '–', num('high', p.max),
      h('label', {}, h('input', { type: 'checkbox', name: `log-${name}`, onchange: (e) => { entry.log = e.target.checked; } }), ' log'));
  };
  function renderParams() {
    state.tuned.clear();
    const specs = frontends.find((f) => f.name === state.frontend)?.params ?? [];
    const backend = (planners.backends ?? []).find((b) => b.name === backendEl.value);
    replaceChildren(paramsEl,
      h('div', { 'data-planner': state.frontend }, specs.map((p) => paramRow(p, p.name))),
      backend?.params?.length
        ? h('div', { 'data-planner': backend.name }, h('h4', {}, `${displayName(backend.name)} (back-end)`),
          backend.params.map((p) => paramRow(p, `${backend.name}.${p.name}`)))
        : null);
  }

  function build() {
    const errors = [];
    const params = {};
    for (const [name, e] of state.tuned) {
      if (!e.on) continue;
      const range = {};
      if (e.low !== '') range.low = Number(e.low);
      if (e.high !== '') range.high = Number(e.high);
      if (e.log) range.log = true;
      params[name] = range;
    }
    if (!Object.keys(params).length) errors.push('Tick at least one parameter to tune.');
    const parse = (el, what, optional) => {
      if (optional && !el.value.trim()) return undefined;
      try {
        const v = JSON.parse(el.value);
        if (v === null || typeof v !== 'object' || Array.isArray(v)) throw new Error('not an object');
        return v;
      } catch (err) {
        errors.push(`${what} must be a JSON object (${err.message}).`);
        return undefined;
      }
    };
    const body = {
      name: nameEl.value, frontend: state.frontend, params,
      spec: parse(specEl, 'The judged spec'), held_out: parse(heldEl, 'The held-out spec', true),
      objective: { cost: costEl.value }, n_trials: Number(trialsEl.value), seed: Number(seedEl.value),
    };
    if (backendEl.value) body.backend = backendEl.value;
    return { body, errors };
  }

  const submit = h('button', { type: 'submit', class: 'primary' }, 'Start study');
  async function onSubmit(ev) {
    ev.preventDefault();
    const { body, errors } = build();
    replaceChildren(errorsEl, errors.length ? h('ul', {}, errors.map((e) => h('li', {}, e))) : null);
    if (errors.length) return;
    submit.disabled = true;
    try {
      const { id } = await submitStudy(body);
      onSubmitted?.(id);
    } catch (err) {
      if (isUnauthorized(err)) return void replaceChildren(errorsEl, unauthorizedNotice(err, { then: 'submit again' }));
      const message = err instanceof ApiError ? `Server refused the study (${err.code}): ${err.message}` : String(err);
      replaceChildren(errorsEl, h('p', { class: 'server-error', 'data-testid': 'study-server-error' }, message));
    } finally {
      submit.disabled = false;
    }
  }

  renderParams();
  return h('form', { class: 'study-form', 'data-testid': 'study-form', novalidate: true, onsubmit: onSubmit },
    h('div', { class: 'row' },
      h('label', {}, 'name ', nameEl),
      h('label', {}, 'front-end ', h('select', {
        name: 'frontend', onchange: (e) => { state.frontend = e.target.value; renderParams(); },
      }, frontends.map((f) => h('option', { value: f.name, selected: f.name === state.frontend }, displayName(f.name))))),
      h('label', {}, 'trials ', trialsEl),
      h('label', {}, 'seed ', seedEl)),
    h('fieldset', {}, h('legend', {}, 'Parameters to tune (empty bounds: the declared range)'), paramsEl),
    h('div', { class: 'row' }, h('label', {}, 'objective: success rate, judged on ', backendEl), ' ', costEl),
    h('label', { class: 'block' }, 'Judged spec (map sets, problems, budget; JSON)', h('br'), specEl),
    h('label', { class: 'block' }, 'Held-out (keys replacing the judged spec\'s, e.g. another seed; empty: none)', h('br'), heldEl),
    h('div', { class: 'row' }, submit),
    errorsEl);
}
