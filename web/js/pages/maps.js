// Maps page (#/maps?kind=real&offset=25): add a map to the lab database, by uploading a point
// cloud of the lab's environment (POST /api/maps/upload, the file's bytes as the body) or by
// generating one (POST /api/maps, the generators' ParamSpecs from GET /api/planners), and then
// open its page (#/maps/<id>: voxels, "Which pair to fly here?", "Run an experiment on this
// map"); below, the stored maps a page at a time (map-list.js, shared with the experiment
// form's picker), each linking to its page. The list's filter and page are the URL; the forms
// are not, and keep what was typed when the server refuses it.
import { h, replaceChildren } from '../dom.js';
import { ApiError, createMap, getPlanners, isUnauthorized, submitExperiment, uploadMap } from '../api.js';
import { buildRealSetSpec, realSetDefaults } from '../real-set.js';
import { unauthorizedNotice } from '../token-control.js';
import { experimentLink, mapLink, mapsLink } from '../state.js';
import {
  buildGenerateBody, buildUploadQuery, cloudFormats, defaultResolution, formatFromFileName, resolutionRange,
} from '../maps.js';
import { displayName, formatDate } from '../format.js';
import { cellText, dimsText, ecsText, mapLabel, noMapsText, pagedMaps, storedKinds } from './map-list.js';
import { markDrawn } from '../perf.js';

const megabytes = (bytes) => `${(bytes / 1e6).toFixed(bytes < 1e6 ? 2 : 1)} MB`;

// Client-side mistakes as a list next to the form; data-field names the input.
function showErrors(el, errors) {
  replaceChildren(el, errors.length ? h('ul', {}, errors.map((e) => h('li', { 'data-field': e.field }, e.message))) : null);
}

// The server's own words (it says what is wrong with the cloud or the parameters), with its
// code for searching, as the experiment form does; a 401 says a token is needed instead.
function serverError(err, what, testid, hint = '') {
  if (isUnauthorized(err)) return unauthorizedNotice(err, { then: 'send it again' });
  const message = err instanceof ApiError && err.status > 0
    ? `Server refused the ${what} (${err.code}): ${err.message}${hint}`
    : String(err.message ?? err) + hint;
  return h('p', { class: 'server-error', 'data-testid': testid }, message);
}

const resolutionInput = () => h('input', {
  type: 'number', name: 'resolution', value: defaultResolution, min: resolutionRange.min, max: resolutionRange.max, step: 'any',
  title: `voxel edge in metres, ${resolutionRange.min}–${resolutionRange.max}`,
});

function uploadForm() {
  const file = h('input', { type: 'file', name: 'file', accept: cloudFormats.map((f) => `.${f}`).join(','), onchange: refreshFormat });
  const auto = h('option', { value: '' }, 'from the file name');
  const format = h('select', { name: 'format' }, auto, cloudFormats.map((f) => h('option', { value: f }, f)));
  const resolution = resolutionInput();
  const crop = h('input', { type: 'text', name: 'crop', size: 24, placeholder: 'x0,y0,z0,x1,y1,z1 (m)',
    title: 'keep only the points inside this box, as the CLI\'s --crop; empty = the whole cloud' });
  const name = h('input', { type: 'text', name: 'name', size: 16, placeholder: 'optional' });
  const errorsEl = h('div', { class: 'form-errors', role: 'alert', 'data-testid': 'upload-errors' });
  const statusEl = h('p', { class: 'form-status', 'data-testid': 'upload-status' });
  const button = h('button', { type: 'submit', class: 'primary' }, 'Upload');

  // The automatic choice says what it read off the name, so a wrong guess is visible.
  function refreshFormat() {
    const f = file.files[0];
    auto.textContent = f ? `from the file name (${formatFromFileName(f.name) ?? 'unknown'})` : 'from the file name';
  }

  async function onSubmit(ev) {
    ev.preventDefault();
    const chosen = file.files[0] ?? null;
    const { query, errors } = buildUploadQuery(
      { format: format.value, resolution: resolution.value, crop: crop.value, name: name.value }, chosen);
    showErrors(errorsEl, errors);
    statusEl.textContent = '';
    if (!query) return;
    button.disabled = true;
    statusEl.textContent = `Uploading ${chosen.name} (${megabytes(chosen.size)}) and voxelising…`;
    try {
      // The File itself is the body: fetch streams its bytes, no multipart and no copy.
      const map = await uploadMap(chosen, query);
      location.hash = mapLink(map.id);
    } catch (err) {
      statusEl.textContent = '';
      const hint = err.status === 413 ? ` (${chosen.name} is ${megabytes(chosen.size)}; the server's --max-body-mb sets the limit)` : '';
      replaceChildren(errorsEl, serverError(err, 'point cloud', 'upload-error', hint));
    } finally {
      button.disabled = false;
    }
  }

  return h('form', { class: 'map-form', id: 'upload-form', novalidate: true, onsubmit: onSubmit },
    h('p', { class: 'hint' }, 'A scan of your environment (PCD, PLY, XYZ, LAS, or an OctoMap .bt/.ot) is voxelised into a map whose page ranks the planner pairs for it.'),
    h('div', { class: 'row' },
      h('label', {}, 'point cloud ', file),
      h('label', {}, 'format ', format)),
    h('div', { class: 'row' },
      h('label', {}, 'resolution ', resolution, ' m'),
      h('label', {}, 'crop ', crop),
      h('label', {}, 'name ', name)),
    h('div', { class: 'row' }, button, statusEl),
    errorsEl);
}

// Crops of an uploaded scan as a set of real maps (as the paper's 600 real maps are crops of
// large scans), run as an experiment: count, crop size, yaw and density floor; planners to run.
function realSetForm(planners) {
  const input = (name, value, attrs = {}) => h('input', { type: 'text', name, value, size: 8, ...attrs });
  const source = h('input', { type: 'number', name: 'source', min: 1, step: 1, placeholder: 'map id',
    title: 'the id of a stored map made from an uploaded scan (the list below)' });
  const count = input('count', realSetDefaults.count);
  const size = input('size', realSetDefaults.size, { size: 10, title: 'crop size sx,sy,sz in m (paper: 20,10,5)' });
  const minDensity = input('minDensity', realSetDefaults.minDensity, { title: 'crops with a lower ECS density are redrawn' });
  const seed = input('seed', realSetDefaults.seed);
  const yaw = h('input', { type: 'checkbox', name: 'yaw' });
  const choices = (name, list, first) => h('span', { class: 'choices' }, (list ?? []).map((p, i) =>
    h('label', {}, h('input', { type: 'checkbox', name, value: p.name, checked: i === 0 && first }), displayName(p.name))));
  const frontends = choices('frontends', planners.frontends, true);
  const backends = choices('backends', planners.backends, true);
  const errorsEl = h('div', { class: 'form-errors', role: 'alert', 'data-testid': 'real-set-errors' });
  const button = h('button', { type: 'submit', class: 'primary' }, 'Run on the crops');
  const checked = (el) => [...el.querySelectorAll('input:checked')].map((c) => c.value);

  async function onSubmit(ev) {
    ev.preventDefault();
    const { spec, errors } = buildRealSetSpec({
      source: source.value, count: count.value, size: size.value, yaw: yaw.checked, minDensity: minDensity.value,
      seed: seed.value, frontends: checked(frontends), backends: checked(backends),
    });
    showErrors(errorsEl, errors);
    if (!spec) return;
    button.disabled = true;
    try {
      const { id } = await submitExperiment(spec);
      location.hash = experimentLink(id);
    } catch (err) {
      replaceChildren(errorsEl, serverError(err, 'real-map set', 'real-set-error'));
    } finally {
      button.disabled = false;
    }
  }

  return h('form', { class: 'map-form', id: 'real-set-form', novalidate: true, onsubmit: onSubmit },
    h('p', { class: 'hint' }, 'Crops drawn deterministically from the seed inside the scan; each is kept only when it is dense enough and a start-goal pair is feasible.'),
    h('div', { class: 'row' },
      h('label', {}, 'scan (stored map) ', source), h('label', {}, 'crops ', count), h('label', {}, 'size ', size, ' m'),
      h('label', {}, yaw, ' random yaw'), h('label', {}, 'min density ', minDensity), h('label', {}, 'seed ', seed)),
    h('div', { class: 'row' }, 'front-ends ', frontends, ' back-ends ', backends),
    h('div', { class: 'row' }, button),
    errorsEl);
}

function generateForm(generators) {
  const values = { kind: generators[0]?.kind ?? '', params: {} };
  const kind = h('select', { name: 'kind', onchange: (e) => { values.kind = e.target.value; values.params = {}; renderParams(); } },
    generators.map((g) => h('option', { value: g.kind }, displayName(g.kind))));
  const seed = h('input', { type: 'number', name: 'seed', value: '1', min: 0, step: 1 });
  const resolution = resolutionInput();
  const name = h('input', { type: 'text', name: 'name', size: 16, placeholder: 'optional' });
  const paramsEl = h('div', { class: 'params', title: 'empty = the generator\'s default' });
  const errorsEl = h('div', { class: 'form-errors', role: 'alert', 'data-testid': 'generate-errors' });
  const button = h('button', { type: 'submit', class: 'primary' }, 'Generate');
  const generator = () => generators.find((g) => g.kind === values.kind);

  // One value per parameter (one map, unlike an experiment's map set, which draws from ranges).
  function renderParams() {
    replaceChildren(paramsEl, (generator()?.params ?? []).map((p) => {
      const title = `${p.help ?? ''} (default ${p.default}, range [${p.min}, ${p.max}])`;
      const set = (e) => { values.params[p.name] = e.target.value; };
      const input = p.choices?.length
        ? h('select', { name: `param-${p.name}`, onchange: set },
          h('option', { value: '' }, `default (${p.choices[p.default] ?? p.default})`),
          p.choices.map((c) => h('option', { value: c }, c)))
        : h('input', { type: 'number', name: `param-${p.name}`, placeholder: String(p.default),
          min: p.min, max: p.max, step: p.integer ? 1 : 'any', oninput: set });
      return h('label', { class: 'param', title }, h('span', { class: 'param-name' }, p.name), input);
    }));
  }

  async function onSubmit(ev) {
    ev.preventDefault();
    const { body, errors } = buildGenerateBody(
      { kind: values.kind, seed: seed.value, resolution: resolution.value, name: name.value, params: values.params }, generator());
    showErrors(errorsEl, errors);
    if (!body) return;
    button.disabled = true;
    try {
      const map = await createMap(body);
      location.hash = mapLink(map.id);
    } catch (err) {
      replaceChildren(errorsEl, serverError(err, 'map', 'generate-error'));
    } finally {
      button.disabled = false;
    }
  }

  renderParams();
  return h('form', { class: 'map-form', id: 'generate-form', novalidate: true, onsubmit: onSubmit },
    h('div', { class: 'row' },
      h('label', {}, 'kind ', kind),
      h('label', {}, 'seed ', seed),
      h('label', {}, 'resolution ', resolution, ' m'),
      h('label', {}, 'name ', name)),
    paramsEl,
    h('div', { class: 'row' }, button),
    errorsEl);
}

function mapRow(m) {
  const link = (text) => h('a', { href: mapLink(m.id) }, text);
  return h('tr', { 'data-map-id': m.id, class: m.has_voxels === false ? 'unrunnable' : null,
    title: m.has_voxels === false ? 'no stored voxels (imported from result lines)' : null },
    h('td', {}, link(`#${m.id}`)),
    h('td', { class: 'stored-name' }, link(mapLabel(m))),
    h('td', {}, displayName(m.kind)),
    h('td', {}, dimsText(m)),
    h('td', {}, cellText(m)),
    h('td', { 'data-key': 'ecs' }, ecsText(m)),
    h('td', {}, formatDate(m.created)));
}

export function mount(root, view) {
  const browse = { kind: view.params.kind, offset: view.params.offset };
  const listEl = h('div', { class: 'maps-list', 'data-testid': 'maps-list' }, h('p', { class: 'loading' }, 'Loading stored maps…'));
  const generateHost = h('div', {}, h('p', { class: 'loading' }, 'Loading generators…'));
  const realSetHost = h('div', { 'data-testid': 'real-set' });
  let drawn = false;
  const drawnOnce = () => { if (!drawn) { drawn = true; markDrawn('maps'); } };

  const list = pagedMaps({
    browse,
    kinds: storedKinds([]), // the generators' kinds join when /api/planners answers
    selectName: 'maps-kind',
    onBrowse: (next) => { location.hash = mapsLink(next); },
    onPage({ maps }) {
      replaceChildren(listEl, maps.length
        ? h('table', { class: 'data compact' },
          h('thead', {}, h('tr', {}, ['Id', 'Name', 'Kind', 'Cells', 'Cell size', 'ECS (density / clutter / structure)', 'Created'].map((t) => h('th', {}, t)))),
          h('tbody', {}, maps.map(mapRow)))
        : h('p', { class: 'empty' }, noMapsText(browse.kind)));
      listEl.dataset.offset = String(browse.offset);
      listEl.dataset.kind = browse.kind;
      drawnOnce();
    },
    onError(err) {
      replaceChildren(listEl, isUnauthorized(err)
        ? unauthorizedNotice(err, { then: 'the list loads' })
        : h('p', { class: 'error' }, `Cannot list stored maps: ${err.message}`));
      drawnOnce();
    },
  });

  root.append(
    h('section', { class: 'panel' }, h('h2', {}, 'Upload a point cloud'), uploadForm()),
    h('section', { class: 'panel' }, h('h2', {}, 'Generate a map'), generateHost),
    h('section', { class: 'panel' }, h('h2', {}, 'Real-map set from an uploaded scan'), realSetHost),
    h('section', { class: 'panel' }, h('h2', {}, 'Stored maps'),
      h('div', { class: 'row' }, h('label', {}, 'show ', list.kindSelect), list.pagerEl),
      listEl));

  let generatorsShown = false;
  function loadGenerators() {
    getPlanners()
      .then((planners) => {
        const generators = planners.generators ?? [];
        list.setKinds(storedKinds(generators));
        generatorsShown = true;
        replaceChildren(generateHost, generators.length
          ? generateForm(generators)
          : h('p', { class: 'empty' }, 'This server has no map generators.'));
        replaceChildren(realSetHost, realSetForm(planners));
      })
      .catch((err) => replaceChildren(generateHost, isUnauthorized(err)
        ? unauthorizedNotice(err, { then: 'the generators load' })
        : h('p', { class: 'error' }, `Cannot load generators: ${err.message}`)));
  }
  list.load();
  loadGenerators();

  return {
    update(next) {
      list.load({ kind: next.params.kind, offset: next.params.offset });
    },
    // A token was set after the server refused this page's reads (--private): load the list and
    // the generators again, leaving the upload form (and a chosen file) as it is.
    retry() {
      list.load();
      if (!generatorsShown) loadGenerators();
    },
  };
}
