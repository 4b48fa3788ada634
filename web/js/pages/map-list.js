// What the two lists of stored maps share (the maps page's list, and the experiment form's
// stored-maps picker, stored-maps.js): one page of GET /api/maps at a time with the server's
// kind filter, so a database of thousands of maps costs one small request per page; the pager
// and the filter; and how a map's name, grid and ECS read in a row.
import { h, replaceChildren } from '../dom.js';
import { listMaps } from '../api.js';
import { mapsListQuery, mapsPageSize } from '../maps.js';
import { displayName, formatFixed } from '../format.js';

export const mapLabel = (m) => m.name || m.uid || '';
// Maps imported from result lines have no grid: their dims and cell size are 0.
export const dimsText = (m) => (m.dims?.length && m.dims.every((n) => n > 0) ? m.dims.join('×') : '–');
export const cellText = (m) => (m.resolution > 0 ? `${m.resolution} m` : '–');
// Maps imported from result lines carry no voxels: the server refuses to run on them.
export const runnable = (m) => m.has_voxels !== false;
export const ecsText = (m) => (m.ecs
  ? [m.ecs.density, m.ecs.clutter, m.ecs.structure].map((v) => formatFixed(v, 3)).join(' / ')
  : '–');

// The kinds a stored map can have: the generators' and uploaded point clouds' (docs/api.md).
export const storedKinds = (generators) => [...new Set([...(generators ?? []).map((g) => g.kind), 'real'])];

// browse: {kind, offset}, the caller's (the picker keeps it on its map set, the maps page in the
// URL); it is updated in place on every load. onBrowse(next): prev/next/filter asked for
// another page; without it the list loads that page itself. onPage(page): {maps, total} of the
// page now shown. onError(err): the list could not be loaded.
export function pagedMaps({ browse, kinds, selectName, onBrowse, onPage, onError }) {
  let loading = 0; // guards against an older page arriving after a newer one
  let total = 0;
  const pagerEl = h('span', { class: 'pager' });
  const go = (next) => (onBrowse ? onBrowse(next) : load(next));
  const kindSelect = h('select', { name: selectName, onchange: (e) => go({ kind: e.target.value, offset: 0 }) });
  // The filter's choices; a kind from the URL that is not among them keeps its own option.
  function setKinds(list) {
    const all = browse.kind && !list.includes(browse.kind) ? [...list, browse.kind] : list;
    replaceChildren(kindSelect, h('option', { value: '' }, 'all kinds'),
      all.map((k) => h('option', { value: k, selected: k === browse.kind }, displayName(k))));
  }
  setKinds(kinds);

  function renderPager() {
    const { offset } = browse;
    replaceChildren(pagerEl,
      h('button', { type: 'button', 'data-action': 'prev', disabled: offset === 0, onclick: () => go({ ...browse, offset: Math.max(0, offset - mapsPageSize) }) }, '‹ prev'),
      ` ${total ? offset + 1 : 0}–${Math.min(total, offset + mapsPageSize)} of ${total} `,
      h('button', { type: 'button', 'data-action': 'next', disabled: offset + mapsPageSize >= total, onclick: () => go({ ...browse, offset: offset + mapsPageSize }) }, 'next ›'));
  }

  async function load(next = browse) {
    Object.assign(browse, next);
    kindSelect.value = browse.kind;
    const token = ++loading;
    try {
      const page = await listMaps(mapsListQuery(browse));
      if (token !== loading) return;
      total = page.total;
      // The filter narrowed the list below this page (or a typed URL is past its end): go to
      // its last page.
      if (!page.maps.length && page.total > 0 && browse.offset > 0) {
        go({ ...browse, offset: Math.floor((page.total - 1) / mapsPageSize) * mapsPageSize });
        return;
      }
      renderPager();
      onPage(page);
    } catch (err) {
      if (token === loading) onError(err);
    }
  }

  return { pagerEl, kindSelect, load, setKinds };
}

// The list's note when a page is empty.
export const noMapsText = (kind) => (kind
  ? `No stored ${displayName(kind)} maps.`
  : 'No maps in the database yet: generate or upload one, or run an experiment.');
