// Experiments page: the list with live status and progress (server-sent events, with a slow
// poll as a fallback while anything is active), cancel and delete, and the submission form
// (#/experiments?map=7 opens it with stored map 7 chosen: the map page's "run" link).
import { h, replaceChildren } from '../dom.js';
import {
  cancelExperiment, deleteExperiment, getExperiment, getPlanners, isUnauthorized, listExperiments, subscribeEvents,
} from '../api.js';
import { unauthorizedNotice } from '../token-control.js';
import { experimentLink } from '../state.js';
import { formatDate, formatProgress } from '../format.js';
import { experimentForm } from './experiment-form.js';
import { markDrawn } from '../perf.js';

const active = (e) => e.status === 'queued' || e.status === 'running';

export function mount(root, view) {
  const mapIds = view?.params?.map ?? [];
  const experiments = new Map(); // id -> Experiment, newest first when rendered
  const listEl = h('div', { class: 'experiment-list', 'data-testid': 'experiment-list' }, h('p', { class: 'loading' }, 'Loading…'));
  const errorEl = h('div', { class: 'error', role: 'alert' });
  const formHost = h('div', {}, h('p', { class: 'loading' }, 'Loading planners…'));
  const pendingDelete = new Set();
  let lastEventAt = 0;
  let events = 0; // received through the stream, as the list's data-events (the browser test)
  let renderQueued = false;

  root.append(
    h('section', { class: 'panel' }, h('h2', {}, 'Experiments'), errorEl, listEl),
    h('section', { class: 'panel' }, h('h2', {}, 'New experiment'), formHost),
  );

  const showError = (err) => {
    if (err && isUnauthorized(err)) replaceChildren(errorEl, unauthorizedNotice(err, { then: 'the list loads' }));
    else errorEl.textContent = err ? String(err.message ?? err) : '';
  };
  const counted = () => { lastEventAt = Date.now(); listEl.dataset.events = String(++events); };

  // Rows are keyed by experiment id and patched in place: a progress event changes a number and
  // a bar, never the row's buttons, so a Cancel stays the same element (clickable) however many
  // events stream in. Only what changed is touched.
  const rows = new Map(); // id -> {tr, status, progress, bar, text, actions, state}
  let table = null;
  let tbody = null;

  function statusCell(cell, e) {
    cell.dataset.status = e.status;
    replaceChildren(cell, h('span', { class: `badge ${e.status}` }, e.status),
      e.error ? h('span', { class: 'error-text', title: e.error }, ' ⚠') : null);
  }

  // The actions for a state: Cancel while active, then Delete or its confirmation.
  const actionsState = (e) => `${active(e) ? 'active' : 'final'}/${pendingDelete.has(e.id) ? 'confirm' : 'delete'}`;
  function actionsCell(cell, e) {
    replaceChildren(cell,
      active(e) ? h('button', { type: 'button', 'data-action': 'cancel', onclick: () => act(cancelExperiment, e.id) }, 'Cancel') : null,
      pendingDelete.has(e.id)
        ? h('button', { type: 'button', class: 'danger', 'data-action': 'confirm-delete', onclick: () => remove(e.id) }, 'Confirm delete')
        : h('button', { type: 'button', 'data-action': 'delete', onclick: () => { pendingDelete.add(e.id); render(); } }, 'Delete'));
  }

  function makeRow(e) {
    const bar = h('progress', { max: 1, value: 0 });
    const text = h('span', { class: 'progress-text' });
    const r = {
      tr: null,
      status: h('td', { class: 'status' }),
      progress: h('td', { class: 'progress' }, bar, ' ', text),
      bar, text,
      name: h('a', { href: experimentLink(e.id) }),
      actions: h('td', { class: 'actions' }),
      key: {},
    };
    r.tr = h('tr', { 'data-experiment-id': e.id },
      h('td', {}, h('a', { href: experimentLink(e.id) }, `#${e.id}`)),
      h('td', {}, r.name),
      r.status, r.progress,
      h('td', {}, formatDate(e.created)),
      r.actions);
    return r;
  }

  function patchRow(r, e) {
    const { done = 0, total = 0 } = e.progress ?? {};
    const set = (what, value, apply) => {
      if (r.key[what] === value) return;
      r.key[what] = value;
      apply();
    };
    set('class', e.status, () => { r.tr.className = `status-${e.status}`; });
    set('name', e.name ?? '', () => { r.name.textContent = e.name ?? ''; });
    set('status', `${e.status}/${e.error ?? ''}`, () => statusCell(r.status, e));
    set('progress', `${done}/${total}`, () => {
      r.progress.dataset.done = String(done);
      r.progress.dataset.total = String(total);
      r.bar.value = total > 0 ? done / total : 0;
      r.text.textContent = formatProgress(e.progress);
    });
    set('actions', actionsState(e), () => actionsCell(r.actions, e));
  }

  function renderNow() {
    renderQueued = false;
    const list = [...experiments.values()].sort((a, b) => b.id - a.id);
    if (!list.length) {
      rows.clear();
      table = tbody = null;
      replaceChildren(listEl, h('p', { class: 'empty' }, 'No experiments yet: submit one below.'));
      return;
    }
    if (!table) {
      tbody = h('tbody', {});
      table = h('table', { class: 'data' },
        h('thead', {}, h('tr', {}, ['Id', 'Name', 'Status', 'Progress', 'Created', ''].map((t) => h('th', {}, t)))),
        tbody);
      replaceChildren(listEl, table);
    }
    const keep = new Set(list.map((e) => e.id));
    for (const [id, r] of rows) {
      if (!keep.has(id)) {
        r.tr.remove();
        rows.delete(id);
      }
    }
    // In order, newest first: a row is moved only when it is not already in its place.
    let previous = null;
    for (const e of list) {
      let r = rows.get(e.id);
      if (!r) rows.set(e.id, (r = makeRow(e)));
      patchRow(r, e);
      const wanted = previous ? previous.nextSibling : tbody.firstChild;
      if (r.tr !== wanted) tbody.insertBefore(r.tr, wanted);
      previous = r.tr;
    }
  }
  // Progress events can come several times a second per experiment: coalesce into one frame.
  function render() {
    if (renderQueued) return;
    renderQueued = true;
    requestAnimationFrame(renderNow);
  }

  async function act(call, id) {
    try {
      const e = await call(id);
      if (e) experiments.set(e.id, e);
      render();
    } catch (err) {
      showError(err);
    }
  }

  async function remove(id) {
    try {
      await deleteExperiment(id);
      experiments.delete(id);
      pendingDelete.delete(id);
      render();
    } catch (err) {
      showError(err);
    }
  }

  async function reload() {
    try {
      const list = await listExperiments();
      experiments.clear();
      for (const e of list) experiments.set(e.id, e);
      showError(null);
      renderNow();
    } catch (err) {
      showError(err);
      // Never loaded (e.g. a --private server without the token): no "Loading…" under the error.
      if (listEl.querySelector('.loading')) replaceChildren(listEl);
    }
  }

  const closeEvents = subscribeEvents({
    onProgress(p) {
      counted();
      const e = experiments.get(p.id);
      if (!e) return void fetchOne(p.id);
      experiments.set(p.id, { ...e, status: p.status ?? e.status, progress: { done: p.done, total: p.total } });
      render();
    },
    onExperiment(e) {
      counted();
      experiments.set(e.id, e);
      render();
    },
  });
  async function fetchOne(id) {
    try {
      experiments.set(id, await getExperiment(id));
      render();
    } catch {
      // deleted meanwhile
    }
  }

  // Fallback: if no event arrived for a while but something is active, ask.
  const poll = setInterval(() => {
    const anyActive = [...experiments.values()].some(active);
    if (anyActive && Date.now() - lastEventAt > 4000) reload();
  }, 2000);

  reload().then(() => markDrawn('experiments'));
  getPlanners()
    .then((planners) => {
      replaceChildren(formHost, experimentForm(planners, { onSubmitted: (id) => fetchOne(id), mapIds }));
      // Coming from a map's page: the form is what the user came for, below the list.
      if (mapIds.length) formHost.scrollIntoView({ block: 'start' });
    })
    .catch((err) => replaceChildren(formHost, isUnauthorized(err)
      ? unauthorizedNotice(err, { then: 'the form loads', testid: 'planners-token-needed' })
      : h('p', { class: 'error' }, `Cannot load planners: ${err.message}`)));

  return {
    unmount() {
      closeEvents();
      clearInterval(poll);
    },
  };
}
