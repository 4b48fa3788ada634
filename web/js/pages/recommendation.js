// The map page's "Which pair to fly here?" section: GET /api/recommend?map_id=N&k=K, the pairs
// that did best on the k maps nearest to this one in ECS space, across every experiment in the
// database, as a table (tables/recommendation-table.js) with a caption saying what it is based
// on and a k selector. It loads on its own, so the viewer never waits for it, and its errors
// are shown in the section rather than thrown (a map without ECS is a 422, not a broken page).
import { h, replaceChildren } from '../dom.js';
import { getRecommendation, isUnauthorized } from '../api.js';
import { unauthorizedNotice } from '../token-control.js';
import {
  isEmptyRecommendation, recommendationCaption, recommendationTableModel,
} from '../tables/recommendation-table.js';
import { renderTable } from '../tables/render.js';
import { formatFixed } from '../format.js';

export const kChoices = [5, 20, 50];

// The server divides each ECS axis by its standard deviation over the maps with trials before
// measuring distances (the answer's "scale"); the caption's tooltip says so, since a radius of
// 3 means little otherwise.
const scaleNote = (scale) => (scale
  ? `Distances in ECS space with each axis divided by its standard deviation over the maps with trials: density ${formatFixed(scale.density, 3)}, clutter ${formatFixed(scale.clutter, 3)}, structure ${formatFixed(scale.structure, 3)}.`
  : '');

// mapId: the map; k: the neighbours to ask for; onK(k): the selector changed (the page puts it
// in the URL and calls setK back). Returns {el, setK(k)}. The section's data-state is
// loading | ready | empty | error and data-k the k of what it shows (the browser test waits
// on both).
export function recommendationSection({ mapId, k, onK }) {
  const select = h('select', { name: 'k', onchange: (e) => onK(Number(e.target.value)) });
  // A k typed into the URL (the server takes 1–1000) gets its own option.
  function choose(n) {
    const values = [...new Set([...kChoices, n])].sort((a, b) => a - b);
    replaceChildren(select, values.map((v) => h('option', { value: v }, String(v))));
    select.value = String(n);
  }
  const captionEl = h('p', { class: 'meta', 'data-testid': 'recommendation-caption' });
  const bodyEl = h('div', { 'data-testid': 'recommendation-table' });
  const el = h('section', { class: 'panel recommendation', 'data-testid': 'recommendation' },
    h('h3', {}, 'Which pair to fly here?'),
    h('p', { class: 'controls' }, h('label', {}, 'nearest maps ', select)),
    captionEl, bodyEl);

  let current = k;
  let loading = 0; // a slow answer for an older k must not replace a newer one

  function show(state, shownK) {
    el.dataset.state = state;
    el.dataset.k = String(shownK);
  }

  async function load(kNow) {
    const token = ++loading;
    el.dataset.state = 'loading';
    replaceChildren(captionEl);
    replaceChildren(bodyEl, h('p', { class: 'loading' }, 'Ranking planner pairs on maps like this one…'));
    try {
      const rec = await getRecommendation({ mapId, k: kNow });
      if (token !== loading) return;
      if (isEmptyRecommendation(rec)) {
        replaceChildren(bodyEl, h('p', { class: 'empty' },
          'No trials in the database yet: once experiments have run, the pairs that did best on maps like this one are ranked here.'));
        show('empty', kNow);
        return;
      }
      replaceChildren(captionEl, recommendationCaption(rec));
      captionEl.title = scaleNote(rec.scale);
      replaceChildren(bodyEl, renderTable(recommendationTableModel(rec)));
      show('ready', kNow);
    } catch (err) {
      if (token !== loading) return;
      // Refused with 401 (a --private server): the token notice; the page mounts again once set.
      replaceChildren(bodyEl, isUnauthorized(err)
        ? unauthorizedNotice(err, { then: 'the ranking loads', testid: 'recommendation-token-needed' })
        : h('p', { class: 'error', 'data-testid': 'recommendation-error' }, `Cannot rank pairs for this map: ${err.message}`));
      show('error', kNow);
    }
  }

  choose(k);
  load(k);
  return {
    el,
    setK(next) {
      if (next === current) return;
      current = next;
      choose(next);
      load(next);
    },
  };
}
