// The picker of a "stored maps" map set (kind "db"): maps already in the lab database, listed
// from GET /api/maps one page at a time with its kind filter (map-list.js, shared with the maps
// page). Ticks and typed ids both edit set.ids, which is what buildSpec sends; whether an id can
// run (exists, has voxels) the server judges on submit.
import { h, replaceChildren } from '../dom.js';
import { getMap } from '../api.js';
import { parseIdList } from '../spec.js';
import { displayName } from '../format.js';
import { cellText, dimsText, mapLabel, noMapsText, pagedMaps, runnable } from './map-list.js';

const shownSelected = 12; // chips for the first ids; a bulk selection is summarised by count

// set: the form's map set ({kind:'db', ids, browse}); cache: id -> Map record (or {missing}),
// shared by the form's pickers; kinds: the filter's choices; onChange: after set.ids changed.
export function storedMapPicker(set, { cache, kinds, onChange }) {
  const browse = (set.browse ??= { kind: '', offset: 0 }); // kept on the set across re-renders
  let page = { maps: [], total: 0 };
  let loaded = false;

  const listEl = h('div', { class: 'stored-list', 'data-testid': 'stored-maps' }, h('p', { class: 'loading' }, 'Loading stored maps…'));
  const selectedEl = h('div', { class: 'stored-selected', 'data-testid': 'selected-maps' });
  const idsInput = h('input', { type: 'text', name: 'stored-ids', placeholder: 'e.g. 12, 40-45', size: 14,
    onkeydown: (e) => { if (e.key === 'Enter') { e.preventDefault(); addTyped(); } } });
  const idsError = h('span', { class: 'error', 'data-testid': 'stored-ids-error' });

  const selected = () => new Set(set.ids);
  function setIds(ids) {
    set.ids = [...new Set(ids)];
    renderList();
    renderSelected();
    onChange?.();
  }
  const tick = (id, on) => setIds(on ? [...set.ids, id] : set.ids.filter((x) => x !== id));

  function addTyped() {
    const { ids, error } = parseIdList(idsInput.value);
    idsError.textContent = error ?? '';
    if (error) return;
    idsInput.value = '';
    setIds([...set.ids, ...ids]);
  }

  const list = pagedMaps({
    browse, kinds, selectName: 'stored-kind',
    onPage(next) {
      page = next;
      loaded = true;
      for (const m of page.maps) cache.set(m.id, m);
      renderList();
      renderSelected();
    },
    onError: (err) => replaceChildren(listEl, h('p', { class: 'error' }, `Cannot list stored maps: ${err.message}`)),
  });

  function renderList() {
    if (!loaded) return; // still 'Loading…'
    if (!page.maps.length) {
      replaceChildren(listEl, h('p', { class: 'empty' }, noMapsText(browse.kind)));
      return;
    }
    const chosen = selected();
    const pickable = page.maps.filter(runnable);
    const allOn = pickable.length > 0 && pickable.every((m) => chosen.has(m.id));
    const pageIds = new Set(pickable.map((m) => m.id));
    const tickPage = (on) => setIds(on ? [...set.ids, ...pageIds] : set.ids.filter((id) => !pageIds.has(id)));
    replaceChildren(listEl, h('table', { class: 'data compact' },
      h('thead', {}, h('tr', {},
        h('th', {}, h('input', { type: 'checkbox', name: 'stored-page', title: 'all maps of this page', checked: allOn,
          onchange: (e) => tickPage(e.target.checked) })),
        ['Id', 'Name', 'Kind', 'Cells', 'Cell size'].map((t) => h('th', {}, t)))),
      h('tbody', {}, page.maps.map((m) => h('tr', { 'data-map-id': m.id, class: runnable(m) ? null : 'unrunnable',
        title: runnable(m) ? null : 'no stored voxels (imported from result lines): cannot be run again' },
        h('td', {}, h('input', { type: 'checkbox', name: 'stored-map', value: m.id, checked: chosen.has(m.id),
          disabled: !runnable(m) && !chosen.has(m.id), // a typed one can still be unticked
          onchange: (e) => tick(m.id, e.target.checked) })),
        h('td', {}, String(m.id)),
        h('td', { class: 'stored-name' }, mapLabel(m)),
        h('td', {}, displayName(m.kind)),
        h('td', {}, dimsText(m)),
        h('td', {}, cellText(m)))))));
  }

  // Ids chosen on other pages or typed (or from the URL) are not on screen: look them up once
  // so each chip says what it is, and an id that names no map shows as such before submitting.
  function lookUp(ids) {
    for (const id of ids) {
      if (cache.has(id)) continue;
      cache.set(id, { id, pending: true });
      getMap(id)
        .then((m) => cache.set(id, m))
        .catch((err) => cache.set(id, { id, missing: err.message }))
        .finally(renderSelected);
    }
  }

  function chip(id) {
    const m = cache.get(id) ?? { id, pending: true };
    const problem = m.missing ?? (!m.pending && !runnable(m) ? 'no stored voxels' : '');
    const what = m.pending ? '…' : problem || `${displayName(m.kind)} ${mapLabel(m)}`.trim();
    return h('span', { class: problem ? 'chip fail' : 'chip', 'data-map-id': id, title: problem || null },
      `#${id} ${what} `,
      h('button', { type: 'button', class: 'link', title: 'remove', onclick: () => tick(id, false) }, '×'));
  }

  function renderSelected() {
    const ids = set.ids;
    const head = ids.slice(0, shownSelected);
    lookUp(head);
    replaceChildren(selectedEl, ids.length
      ? [h('span', { class: 'stored-count', 'data-count': ids.length }, `${ids.length} selected: `),
        head.map(chip),
        ids.length > head.length ? ` … and ${ids.length - head.length} more ` : null,
        h('button', { type: 'button', class: 'link', 'data-action': 'clear', onclick: () => setIds([]) }, 'clear')]
      : h('span', { class: 'empty' }, 'No map selected: tick maps below or add their ids.'));
  }

  const el = h('div', { class: 'stored-picker' },
    h('div', { class: 'row' },
      h('label', {}, 'show ', list.kindSelect),
      list.pagerEl,
      h('label', { title: 'ids of the map pages and of GET /api/maps; a-b for a range' }, 'add ids ', idsInput),
      h('button', { type: 'button', 'data-action': 'add-ids', onclick: addTyped }, 'add'),
      idsError),
    selectedEl,
    listEl);
  renderSelected();
  list.load();
  return el;
}
