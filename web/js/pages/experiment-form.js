// The submission form, built from GET /api/planners (generators with their ParamSpecs,
// front-ends, back-ends), so a new planner or generator parameter appears here with no web
// change. Validation is spec.js's buildSpec; the server's refusal is shown verbatim. Besides the
// generators, a map set can be "stored maps" (kind db): maps of the database, picked in
// stored-maps.js; mapIds (the experiments URL's map=…) opens the form with such a set. preset
// ({name, frontends, backends, extra}) fills it, e.g. with a tuning study's best parameters.
import { h, replaceChildren } from '../dom.js';
import { ApiError, isUnauthorized, submitExperiment } from '../api.js';
import { unauthorizedNotice } from '../token-control.js';
import { buildSpec, defaultForm, defaultMapSet, storedKind, trialCount } from '../spec.js';
import { displayName } from '../format.js';
import { storedMapPicker } from './stored-maps.js';
import { storedKinds } from './map-list.js';

export function experimentForm(planners, { onSubmitted, mapIds = [], preset = null }) {
  const form = defaultForm();
  const kinds = (planners.generators ?? []).map((g) => g.kind);
  form.mapSets.push(mapIds.length ? defaultMapSet(storedKind, mapIds) : defaultMapSet(kinds[0] ?? 'maze'));
  const mapCache = new Map(); // stored map records, shared by the stored sets' pickers
  form.frontends = planners.frontends?.[0] ? [planners.frontends[0].name] : [];
  form.backends = planners.backends?.[0] ? [planners.backends[0].name] : [];
  if (preset?.name) form.name = preset.name;
  if (preset?.frontends?.length) form.frontends = [...preset.frontends];
  if (preset?.backends?.length) form.backends = [...preset.backends];
  if (preset?.extra) form.extra = preset.extra;

  const mapSetsEl = h('div', { class: 'mapsets' });
  const errorsEl = h('div', { class: 'form-errors', role: 'alert', 'data-testid': 'form-errors' });
  const statusEl = h('p', { class: 'form-status', 'data-testid': 'form-status' });
  const countEl = h('span', { class: 'trial-count', 'data-testid': 'trial-count' });

  const bind = (key) => ({ value: form[key], name: key, oninput: (e) => { form[key] = e.target.value; refreshCount(); } });

  function refreshCount() {
    const { spec } = buildSpec(form, planners);
    const n = spec ? trialCount(spec) : null;
    countEl.textContent = n === null ? '' : `${n} ${n === 1 ? 'trial' : 'trials'}`;
  }

  function paramInputs(set) {
    const generator = planners.generators.find((g) => g.kind === set.kind);
    return (generator?.params ?? []).map((p) => {
      const entry = (set.params[p.name] ??= { lo: '', hi: '' });
      const title = `${p.help ?? ''} (default ${p.default}, range [${p.min}, ${p.max}])`;
      if (p.choices?.length) {
        return h('label', { class: 'param', title }, p.name,
          h('select', { name: `param-${p.name}-lo`, onchange: (e) => { entry.lo = e.target.value; } },
            h('option', { value: '' }, `default (${p.choices[p.default] ?? p.default})`),
            p.choices.map((c) => h('option', { value: c, selected: entry.lo === c }, c))));
      }
      const attrs = (which) => ({
        type: 'number', name: `param-${p.name}-${which}`, value: entry[which], placeholder: String(p.default),
        min: p.min, max: p.max, step: p.integer ? 1 : 'any',
        oninput: (e) => { entry[which] = e.target.value; },
      });
      return h('label', { class: 'param', title }, h('span', { class: 'param-name' }, p.name),
        h('input', attrs('lo')), '–', h('input', attrs('hi')));
    });
  }

  // A generator set has a count and parameters; a stored set, the maps it runs on.
  function mapSetBody(set) {
    if (set.kind === storedKind) {
      return storedMapPicker(set, { cache: mapCache, kinds: storedKinds(planners.generators), onChange: refreshCount });
    }
    return [
      h('label', {}, ' count ',
        h('input', { type: 'number', name: 'count', min: 1, step: 1, value: set.count,
          oninput: (e) => { set.count = e.target.value; refreshCount(); } })),
      h('div', { class: 'params', title: 'give one value to fix a parameter, two to draw it uniformly per map; empty = default' },
        paramInputs(set)),
    ];
  }

  function renderMapSets() {
    replaceChildren(mapSetsEl, form.mapSets.map((set, i) =>
      h('fieldset', { class: 'mapset', 'data-mapset': i, 'data-kind': set.kind },
        h('legend', {}, `Map set ${i + 1} `,
          form.mapSets.length > 1
            ? h('button', { type: 'button', class: 'link', onclick: () => { form.mapSets.splice(i, 1); renderMapSets(); } }, 'remove')
            : null),
        h('label', {}, 'kind ',
          h('select', { name: 'kind', onchange: (e) => { set.kind = e.target.value; set.params = {}; set.ids = []; renderMapSets(); } },
            kinds.map((k) => h('option', { value: k, selected: k === set.kind }, displayName(k))),
            h('option', { value: storedKind, selected: set.kind === storedKind }, 'stored maps'))),
        mapSetBody(set))));
    refreshCount();
  }

  const plannerChoices = (key, list) =>
    h('fieldset', { class: 'choices', 'data-field': key },
      h('legend', {}, key === 'frontends' ? 'Front-ends' : 'Back-ends'),
      (list ?? []).map((p) =>
        h('label', { title: (p.params ?? []).map((s) => `${s.name}: ${s.help ?? ''}`).join('\n') },
          h('input', {
            type: 'checkbox', name: key.slice(0, -1), value: p.name, checked: form[key].includes(p.name),
            onchange: (e) => {
              form[key] = form[key].filter((n) => n !== p.name);
              if (e.target.checked) form[key].push(p.name);
              refreshCount();
            },
          }),
          ' ', displayName(p.name))));

  function showErrors(errors) {
    replaceChildren(errorsEl, errors.length ? h('ul', {}, errors.map((e) => h('li', { 'data-field': e.field }, e.message))) : null);
  }

  const extraEl = h('textarea', { rows: 3, cols: 60, spellcheck: false, ...bind('extra') });
  extraEl.value = form.extra; // a textarea shows its value property (a preset), not the attribute
  const submitButton = h('button', { type: 'submit', class: 'primary' }, 'Submit');
  async function onSubmit(ev) {
    ev.preventDefault();
    statusEl.textContent = '';
    const { spec, errors } = buildSpec(form, planners);
    showErrors(errors);
    if (!spec) return;
    submitButton.disabled = true;
    try {
      const { id } = await submitExperiment(spec);
      statusEl.textContent = `Submitted experiment #${id}.`;
      onSubmitted?.(id);
    } catch (err) {
      // No (or a wrong) token: say so and offer the header's control; the form stays as typed.
      if (isUnauthorized(err)) return void replaceChildren(errorsEl, unauthorizedNotice(err, { then: 'submit again' }));
      // The server's own message (it names the offending key), with its code for searching.
      const message = err instanceof ApiError ? `Server refused the experiment (${err.code}): ${err.message}` : String(err);
      replaceChildren(errorsEl, h('p', { class: 'server-error', 'data-testid': 'server-error' }, message));
    } finally {
      submitButton.disabled = false;
    }
  }

  const el = h('form', { class: 'experiment-form', id: 'submit-form', novalidate: true, onsubmit: onSubmit },
    h('div', { class: 'row' },
      h('label', {}, 'name ', h('input', { type: 'text', ...bind('name') })),
      h('label', {}, 'seed ', h('input', { type: 'number', min: 0, step: 1, ...bind('seed') })),
      h('label', {}, 'problems per map ', h('input', { type: 'number', min: 1, step: 1, ...bind('problemsPerMap') }))),
    mapSetsEl,
    h('button', { type: 'button', class: 'link', onclick: () => { form.mapSets.push(defaultMapSet(kinds[0])); renderMapSets(); } }, '+ add map set'),
    h('div', { class: 'row' }, plannerChoices('frontends', planners.frontends), plannerChoices('backends', planners.backends)),
    h('div', { class: 'row' },
      h('label', { title: 'wall-clock ms per front-end (the paper: 200), or iterations (bit-for-bit reproducible)' }, 'front-end budget ',
        h('input', { type: 'number', min: 0, step: 'any', ...bind('budget') }),
        h('select', { name: 'budgetMode', onchange: (e) => { form.budgetMode = e.target.value; refreshCount(); } },
          h('option', { value: 'ms', selected: true }, 'ms'),
          h('option', { value: 'iters' }, 'iterations')))),
    h('details', { open: Boolean(form.extra) },
      h('summary', {}, 'Extra spec (JSON)'),
      h('p', { class: 'hint' }, 'An object merged into the spec, e.g. {"frontend_params":{"rrtstar":{"range":2}},"threads":2}. The server checks every key.'),
      extraEl),
    h('div', { class: 'row' }, submitButton, countEl),
    errorsEl,
    statusEl);
  renderMapSets();
  return el;
}
