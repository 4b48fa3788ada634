// Map / trial viewer: the map's voxels in 3-D, start and goal, and the front-end paths,
// optimised trajectories and (toggle) corridor polytopes of any chosen trials, each planner
// pair its own colour with a legend; speed colouring; a plot of speed and thrust against time
// for the selected trajectory. The chosen trials, the selection and the toggles live in the
// URL (#/maps/7?experiment=3&trials=12,15&selected=12&corridors=1). "Run an experiment on this
// map" opens the experiments form with this map as a stored map set (#/experiments?map=7).
// Below the plot, "Which pair to fly here?" ranks the planner pairs that did best on the maps
// nearest to this one in ECS space (pages/recommendation.js; k in the URL, &k=50). A read
// refused with 401 (a --private server) shows the token notice; the router mounts the page
// again once a token is saved.
import * as THREE from 'three';
import { h, replaceChildren } from '../dom.js';
import { getExperiment, getMap, getTrial, getVoxels, isUnauthorized, listExperiments, listTrials } from '../api.js';
import { unauthorizedNotice } from '../token-control.js';
import { experimentsLink, formatHash, withParams } from '../state.js';
import { displayName, formatFixed, formatSeconds } from '../format.js';
import { pairColour } from '../plots/palette.js';
import { speedThrustFigure } from '../plots/speed-thrust.js';
import { purge, react } from '../plotly.js';
import { createViewer } from '../viewer/scene.js';
import { buildVoxelMesh, setVoxelCut, setVoxelOpacity } from '../viewer/voxels.js';
import { marker, polyline, polytopeMesh, speedColours } from '../viewer/overlays.js';
import { markDrawn } from '../perf.js';
import { recommendationSection } from './recommendation.js';

const trialsListLimit = 1000;
const pairLabel = (t) => `${displayName(t.frontend)} + ${displayName(t.backend)}`;

export function mount(root, initialView) {
  let view = initialView;
  const mapId = view.id;
  let map = null;
  let voxelMesh = null;
  let experiment = null; // the experiment whose trials are listed
  let mapTrials = []; // trials of this map in that experiment (scalars only)
  const trialCache = new Map(); // id -> Trial with artifacts
  let voxelNote = ''; // why there are no voxels, when there are none
  let mapRefused = false; // GET /api/maps/{id} was refused with 401

  const infoEl = h('div', { class: 'map-info' }, h('p', { class: 'loading' }, 'Loading map…'));
  const experimentSelect = h('select', { name: 'experiment', onchange: (e) => go({ experiment: Number(e.target.value) || null, trials: [], selected: null }) });
  const trialsEl = h('div', { class: 'trial-list', 'data-testid': 'trial-list' });
  const togglesEl = h('div', { class: 'toggles' });
  const legendEl = h('div', { class: 'legend', 'data-testid': 'legend' });
  const plotEl = h('div', { class: 'plot speed-plot', 'data-testid': 'speed-plot' });
  const viewerEl = h('div', { class: 'viewer', 'data-testid': 'viewer' });
  const errorEl = h('div', { class: 'error', role: 'alert' });
  const go = (changes) => { location.hash = formatHash(withParams(view, changes)); };
  // Starts its request now, beside the map and voxels, and draws when it arrives.
  const recommendation = recommendationSection({ mapId, k: view.params.k, onK: (k) => go({ k }) });

  root.append(h('div', { class: 'map-page' },
    h('aside', { class: 'sidebar panel' },
      infoEl, errorEl,
      h('h3', {}, 'Trials on this map'), h('label', {}, 'experiment ', experimentSelect), trialsEl,
      h('h3', {}, 'Display'), togglesEl,
      h('h3', {}, 'Chosen pairs'), legendEl),
    h('div', { class: 'main-col' }, viewerEl, plotEl, recommendation.el)));

  const viewer = createViewer(viewerEl);

  // Maps imported from result lines have no voxels, and the server refuses to run on them.
  function runLink() {
    if (map.has_voxels === false) {
      return h('p', { class: 'hint', 'data-testid': 'no-run' }, 'No stored voxels: experiments cannot run on this map.');
    }
    return h('p', {}, h('a', { class: 'button', href: experimentsLink({ map: [map.id] }), 'data-testid': 'run-on-map' },
      'Run an experiment on this map'));
  }

  function renderInfo() {
    const e = map.ecs ?? {};
    replaceChildren(infoEl,
      h('h2', {}, `Map ${map.id}`, map.name ? ` — ${map.name}` : ''),
      h('p', { class: 'meta' }, `${displayName(map.kind)} · seed ${map.seed} · ${(map.size ?? []).join(' × ')} m · ${map.resolution} m cells`),
      h('p', { class: 'meta', 'data-testid': 'ecs-values' },
        `density ${formatFixed(e.density, 4)} · clutter ${formatFixed(e.clutter, 4)} · structure ${formatFixed(e.structure, 4)}`),
      h('p', { class: 'meta', 'data-testid': 'voxel-count' }, voxelMesh
        ? `${voxelMesh.userData.voxels} occupied voxels in ${voxelMesh.userData.boxes} boxes`
        : `no voxels: ${voxelNote}`),
      runLink());
  }

  function renderToggles() {
    const check = (name, label) =>
      h('label', {}, h('input', { type: 'checkbox', name, checked: view.params[name], onchange: (e) => go({ [name]: e.target.checked }) }), ` ${label}`);
    const top = map ? map.origin[2] + map.size[2] : 5;
    replaceChildren(togglesEl,
      check('paths', 'front-end paths'), h('br'),
      check('speed', 'colour trajectories by speed'), h('br'),
      check('flown', 'flown path (simulator)'), h('br'),
      check('corridors', 'corridor of the selected trial'), h('br'),
      h('label', {}, 'voxel opacity ', h('input', { type: 'range', name: 'opacity', min: 0.05, max: 1, step: 0.05, value: 0.35,
        oninput: (e) => { if (voxelMesh) { setVoxelOpacity(voxelMesh, Number(e.target.value)); viewer.render(); } } })), h('br'),
      h('label', {}, 'cut away above ', h('input', { type: 'range', name: 'cut', min: map?.origin[2] ?? 0, max: top, step: map?.resolution ?? 0.1, value: top,
        oninput: (e) => { if (voxelMesh) { setVoxelCut(voxelMesh, Number(e.target.value) >= top ? Infinity : Number(e.target.value)); viewer.render(); } } })));
  }

  function renderTrialList() {
    if (!experiment) {
      replaceChildren(trialsEl, h('p', { class: 'empty' }, 'Choose an experiment to list its trials on this map.'));
      return;
    }
    if (!mapTrials.length) {
      replaceChildren(trialsEl, h('p', { class: 'empty' }, `No trials of this map in experiment #${experiment.id}.`));
      return;
    }
    const chosen = new Set(view.params.trials);
    const toggle = (id, on) => {
      const trials = on ? [...view.params.trials, id] : view.params.trials.filter((t) => t !== id);
      const selected = on ? id : (view.params.selected === id ? trials[0] ?? null : view.params.selected);
      go({ trials, selected });
    };
    replaceChildren(trialsEl, h('table', { class: 'data compact' },
      h('tbody', {}, mapTrials.map((t) => h('tr', { 'data-trial-id': t.id },
        h('td', {}, h('input', { type: 'checkbox', name: 'trial', value: t.id, checked: chosen.has(t.id), onchange: (e) => toggle(t.id, e.target.checked) })),
        h('td', {}, `p${t.problem_index}`),
        h('td', {}, pairLabel(t)),
        h('td', { class: t.success ? 'ok' : 'fail', title: t.failure_reason || '' }, t.success ? '✓' : '✗'))))));
  }

  function renderLegend(chosen) {
    replaceChildren(legendEl, chosen.length
      ? chosen.map((t, i) => h('label', { class: 'legend-item', 'data-trial-id': t.id },
          h('input', { type: 'radio', name: 'selected', checked: t.id === view.params.selected, onchange: () => go({ selected: t.id }) }),
          h('span', { class: 'swatch', style: `background:${pairColour(i)}` }),
          ` #${t.id} p${t.problem_index} ${pairLabel(t)} `,
          h('span', { class: t.success ? 'ok' : 'fail' }, t.success ? `${formatSeconds(t.duration_s)} s` : `${t.failure_stage}: ${t.failure_reason}`)))
      : h('p', { class: 'empty' }, 'Tick trials above to overlay them.'));
  }

  const vMax = () => experiment?.spec?.robot?.v_max ?? 3;
  const thrustMax = () => experiment?.spec?.robot?.max_thrust ?? 31;

  function buildOverlays(chosen) {
    const res = viewer.resolution;
    const objects = [];
    const radius = Math.max(0.15, (map?.resolution ?? 0.1) * 2);
    const seen = new Set();
    const problems = chosen.length ? chosen : mapTrials.slice(0, 1);
    for (const t of problems) {
      const key = JSON.stringify([t.start, t.goal]);
      if (seen.has(key) || !t.start || !t.goal) continue;
      seen.add(key);
      objects.push(marker(t.start, 0x2ecc71, radius), marker(t.goal, 0xe74c3c, radius));
    }
    chosen.forEach((t, i) => {
      const colour = pairColour(i);
      const a = t.artifacts ?? {};
      if (view.params.paths && a.frontend_path?.length > 1) {
        objects.push(polyline(a.frontend_path, { colour, width: 2, dashed: true, resolution: res }));
      }
      if (a.trajectory?.length > 1) {
        const points = a.trajectory.map((r) => [r[1], r[2], r[3]]);
        const colours = view.params.speed ? speedColours(a.trajectory, vMax()) : null;
        objects.push(polyline(points, { colour, colours, width: 5, resolution: res }));
      }
      if (view.params.flown && a.flown?.length > 1) {
        objects.push(polyline(a.flown.map((r) => [r[1], r[2], r[3]]), { colour: '#e8e8e8', width: 1.5, resolution: res }));
      }
      if (view.params.corridors && t.id === view.params.selected) {
        for (const p of a.polytopes ?? []) objects.push(polytopeMesh(p, colour));
      }
    });
    return objects;
  }

  async function renderPlot(chosen) {
    const i = chosen.findIndex((t) => t.id === view.params.selected);
    const t = chosen[i];
    if (!t?.artifacts?.trajectory?.length) {
      plotEl.hidden = true;
      return;
    }
    plotEl.hidden = false;
    await react(plotEl, speedThrustFigure(t.artifacts.trajectory, {
      colour: pairColour(i), title: `#${t.id} ${pairLabel(t)}: speed and thrust`, vMax: vMax(), thrustMax: thrustMax(),
    }));
  }

  async function fetchTrials(ids) {
    const missing = ids.filter((tid) => !trialCache.has(tid));
    const fetched = await Promise.all(missing.map((tid) => getTrial(tid).catch((err) => ({ id: tid, error: err }))));
    for (const t of fetched) trialCache.set(t.id, t);
    return ids.map((tid) => trialCache.get(tid)).filter((t) => t && !t.error);
  }

  async function loadExperimentTrials() {
    const expId = view.params.experiment;
    if (!expId) {
      experiment = null;
      mapTrials = [];
      return;
    }
    if (experiment?.id === expId) return;
    const [e, page] = await Promise.all([
      getExperiment(expId),
      listTrials(expId, { mapId, limit: trialsListLimit }),
    ]);
    experiment = e;
    // map_id narrows on the server; filter again in case the server ignores it.
    mapTrials = page.trials.filter((t) => t.map_id === mapId);
  }

  async function refresh() {
    try {
      const chosen = await fetchTrials(view.params.trials);
      if (!view.params.experiment && chosen[0]) {
        view = withParams(view, { experiment: chosen[0].experiment_id });
        history.replaceState(null, '', formatHash(view));
      }
      await loadExperimentTrials();
      experimentSelect.value = view.params.experiment ?? '';
      renderTrialList();
      renderToggles();
      renderLegend(chosen);
      viewer.setOverlays(buildOverlays(chosen));
      viewer.renderNow();
      viewerEl.dataset.trajectories = String(chosen.filter((t) => t.artifacts?.trajectory?.length > 1).length);
      await renderPlot(chosen);
      // Tests wait on this counter to know the scene shows the current URL.
      viewerEl.dataset.renders = String(Number(viewerEl.dataset.renders ?? 0) + 1);
      errorEl.textContent = '';
    } catch (err) {
      // Refused with 401: one notice in the sidebar (the map's header has it when the map was refused too).
      if (!isUnauthorized(err)) errorEl.textContent = err.message;
      else if (mapRefused) errorEl.textContent = '';
      else replaceChildren(errorEl, unauthorizedNotice(err, { then: 'the trials load', testid: 'trials-token-needed' }));
    }
  }

  async function start() {
    // The map record and its voxels separately: maps imported from result lines have no
    // voxels, and the page still shows their ECS, trials and trajectories.
    const [m, voxels] = await Promise.allSettled([getMap(mapId), getVoxels(mapId)]);
    if (m.status === 'fulfilled') {
      map = m.value;
      const o = new THREE.Vector3(...map.origin);
      viewer.frameBox(o, o.clone().add(new THREE.Vector3(...map.size)));
    } else {
      // In the map's header, which refresh() below does not clear.
      mapRefused = isUnauthorized(m.reason);
      replaceChildren(infoEl, h('h2', {}, `Map ${mapId}`), mapRefused
        ? unauthorizedNotice(m.reason, { then: 'the map loads' })
        : h('p', { class: 'error', role: 'alert' }, `Cannot load map ${mapId}: ${m.reason.message}`));
    }
    if (voxels.status === 'fulfilled') {
      voxelMesh = buildVoxelMesh(voxels.value, { opacity: 0.35 });
      viewer.setVoxels([voxelMesh]);
    } else {
      voxelNote = voxels.reason.message;
    }
    if (map) renderInfo();
    await refresh();
    viewerEl.dataset.ready = '1';
    markDrawn('map');
    listExperiments()
      .then((list) => {
        experimentSelect.append(h('option', { value: '' }, '—'), ...list.map((e) => h('option', { value: e.id }, `#${e.id} ${e.name ?? ''}`)));
        experimentSelect.value = view.params.experiment ?? '';
      })
      .catch(() => {});
  }
  start();

  return {
    update(next) {
      // Only k changed: re-rank, and leave the scene and plot alone.
      const rest = (v) => JSON.stringify({ ...v.params, k: null });
      const onlyK = next.params.k !== view.params.k && rest(next) === rest(view);
      view = next;
      recommendation.setK(view.params.k);
      if (!onlyK) refresh();
    },
    unmount() {
      viewer.dispose();
      purge(plotEl);
    },
  };
}
