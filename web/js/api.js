// The REST client (docs/api.md is the wire format). The only module that talks to the network:
// every call goes through request() -> handleResponse(), which turns an error response into
// an ApiError carrying the server's status, code and message, so pages can show the server's
// own words (e.g. why a spec was refused).

export class ApiError extends Error {
  constructor(status, code, message) {
    super(message);
    this.name = 'ApiError';
    this.status = status;
    this.code = code;
  }
}

// Base URL: same origin by default; tests in Node can point it at a server.
let base = '';
export const setBaseUrl = (url) => { base = url.replace(/\/$/, ''); };

// Access token for a server run with --token-file (token.js keeps it, the header's control sets
// it): every request carries `Authorization: Bearer <token>` while one is set; the event stream
// carries `?token=` instead, since EventSource cannot send headers (docs/api.md).
let token = '';
export function setToken(value) {
  token = value || '';
  early.clear(); // an answer fetched with the old token must not be handed to a page
}
export const hasToken = () => token !== '';
export const authHeaders = (value = token) => (value ? { authorization: `Bearer ${value}` } : {});
export const eventsUrl = (value = token) => url('/api/events', { token: value || undefined });

// 401s, reported to whoever asked (the header's control says a token is needed, the router
// reloads a page whose reads were refused once a token is set): listener({method, path, error}).
const unauthorizedListeners = new Set();
export function onUnauthorized(listener) {
  unauthorizedListeners.add(listener);
  return () => unauthorizedListeners.delete(listener);
}
export const isUnauthorized = (err) => err instanceof ApiError && err.status === 401;

async function handleResponse(res) {
  if (res.status === 204) return null;
  const type = res.headers.get('content-type') || '';
  const isJson = type.includes('json');
  if (res.ok) return isJson ? res.json() : res.text();
  let code = 'http_' + res.status;
  let message = res.statusText || `HTTP ${res.status}`;
  try {
    const body = isJson ? await res.json() : null;
    if (body?.error) {
      code = body.error.code ?? code;
      message = body.error.message ?? message;
    }
  } catch {
    // A non-JSON error body (a proxy page, say): keep the status text.
  }
  throw new ApiError(res.status, code, message);
}

function url(path, query) {
  const q = new URLSearchParams();
  for (const [key, value] of Object.entries(query || {})) {
    if (value === undefined || value === null || value === '') continue;
    q.set(key, String(value));
  }
  const qs = q.toString();
  return `${base}${path}${qs ? '?' + qs : ''}`;
}

// Early requests: while a page's modules are still loading, the router starts the requests
// that page will make first (prefetch below); the page's identical GET then takes the
// in-flight promise instead of asking again. Entries expire, so nothing stale is ever served.
const early = new Map(); // url -> {promise, at}
const earlyTtlMs = 5000;
let prefetching = false;

export function prefetch(calls) {
  prefetching = true;
  try {
    calls();
  } finally {
    prefetching = false;
  }
}

function request(method, path, options = {}) {
  if (method !== 'GET') return send(method, path, options);
  const key = url(path, options.query);
  if (prefetching) {
    const promise = send(method, path, options);
    promise.catch(() => {}); // the page sees the error when it takes the promise
    early.set(key, { promise, at: Date.now() });
    return promise;
  }
  const hit = early.get(key);
  if (hit) {
    early.delete(key);
    if (Date.now() - hit.at < earlyTtlMs) return hit.promise;
  }
  return send(method, path, options);
}

// body: sent as JSON; raw: sent as it is (an uploaded file's bytes: no multipart, the server
// reads the request body as the file).
async function send(method, path, { query, body, raw, signal } = {}) {
  const init = { method, signal, headers: authHeaders() };
  if (body !== undefined) {
    init.headers['content-type'] = 'application/json';
    init.body = JSON.stringify(body);
  } else if (raw !== undefined) {
    init.headers['content-type'] = 'application/octet-stream';
    init.body = raw;
  }
  let res;
  try {
    res = await fetch(url(path, query), init);
  } catch (err) {
    if (err.name === 'AbortError') throw err;
    throw new ApiError(0, 'network', `cannot reach the server: ${err.message}`);
  }
  try {
    return await handleResponse(res);
  } catch (err) {
    if (isUnauthorized(err)) for (const listener of unauthorizedListeners) listener({ method, path, error: err });
    throw err;
  }
}

// --- wire converters: keep the wire shape, add what the pages need -------------------------

const toDate = (iso) => (iso ? new Date(iso) : null);

export function fromWireExperiment(e) {
  return {
    ...e,
    progress: e.progress ?? { done: 0, total: 0 },
    createdAt: toDate(e.created),
    startedAt: toDate(e.started),
    finishedAt: toDate(e.finished),
  };
}

// --- endpoints --------------------------------------------------------------------------

export const getHealth = () => request('GET', '/api/health');
export const getPlanners = () => request('GET', '/api/planners');

export const listExperiments = async () =>
  (await request('GET', '/api/experiments')).experiments.map(fromWireExperiment);
export const getExperiment = async (id) =>
  fromWireExperiment(await request('GET', `/api/experiments/${id}`));
export const submitExperiment = (spec) => request('POST', '/api/experiments', { body: spec });
export const cancelExperiment = async (id) =>
  fromWireExperiment(await request('POST', `/api/experiments/${id}/cancel`));
export const deleteExperiment = (id) => request('DELETE', `/api/experiments/${id}`);

// Tuning studies (docs/tuning.md): submit (202 + id), list, one with its history, cancel, delete.
export const listStudies = async () => (await request('GET', '/api/studies')).studies;
export const getStudy = (id) => request('GET', `/api/studies/${id}`);
export const submitStudy = (study) => request('POST', '/api/studies', { body: study });
export const cancelStudy = (id) => request('POST', `/api/studies/${id}/cancel`);
export const deleteStudy = (id) => request('DELETE', `/api/studies/${id}`);

// filters: {kind, frontend, backend} as in the experiment page's URL.
export const getSummary = (id, { kind, frontend, backend } = {}) =>
  request('GET', `/api/experiments/${id}/summary`, {
    query: { map_kind: kind, frontend, backend },
  });

// The summary beside the paper's Tables I and II (95 % Wilson intervals, marks), same filters.
export const getPaperComparison = (id, { kind, frontend, backend } = {}) =>
  request('GET', `/api/experiments/${id}/paper`, {
    query: { map_kind: kind, frontend, backend },
  });

// The plots' aggregates (docs/api.md, "Plots"), with the page's filters {kind, frontend, backend}.
// One metric's distribution per pair (quantile sketches).
export const getDistributions = (id, { metric, kind, frontend, backend } = {}) =>
  request('GET', `/api/experiments/${id}/distributions`, {
    query: { metric, map_kind: kind, frontend, backend },
  });
// Success counts per ECS bin, per pair and per front-end alone.
export const getSuccessByEcs = (id, { kind, frontend, backend, bins } = {}) =>
  request('GET', `/api/experiments/${id}/success-by-ecs`, {
    query: { map_kind: kind, frontend, backend, bins },
  });
// Two pairs ('jps/gcopter') on the problems both attempted.
export const getPairedComparison = (id, { a, b, metric, kind, tie } = {}) =>
  request('GET', `/api/experiments/${id}/paired`, { query: { a, b, metric, map_kind: kind, tie } });

// Trials of one experiment; mapId narrows to one map (the viewer's list).
export const listTrials = (id, { limit = 100, offset = 0, mapId, kind, frontend, backend, success, after } = {}) =>
  request('GET', `/api/experiments/${id}/trials`, {
    query: { limit, offset, map_id: mapId, map_kind: kind, frontend, backend, success, after },
  });
export const getTrial = (id) => request('GET', `/api/trials/${id}`);

export const resultsCsvUrl = (id) => `${base}/api/experiments/${id}/results.csv`;
// The same CSV through fetch, for when a token is set: a plain link cannot send the header, and
// the server takes ?token= on the event stream only.
export const getResultsCsv = (id) => request('GET', `/api/experiments/${id}/results.csv`);

export const listMaps = (query = {}) => request('GET', '/api/maps', { query });
export const getMap = (id) => request('GET', `/api/maps/${id}`);
// A generated map ({kind, seed, params, resolution, name}) -> the stored Map (201).
export const createMap = (body) => request('POST', '/api/maps', { body });
// A point cloud file's bytes (ArrayBuffer, Blob) with maps.js's buildUploadQuery -> the
// stored Map (201); 422 with the reader's message for a bad cloud, 413 when too large.
export const uploadMap = (bytes, query) => request('POST', '/api/maps/upload', { query, raw: bytes });
export const getVoxels = (id) => request('GET', `/api/maps/${id}/voxels`);
// The ECS scatter: points, or cells of the `axes` grid above the server's threshold (or always
// with view: 'bins'); docs/api.md, "ECS scatter".
export const getEcs = ({ experimentId, axes, view } = {}) =>
  request('GET', '/api/ecs', { query: { experiment_id: experimentId, axes, view } });

// "Which pair to fly here?": the pairs that did best on the k maps nearest in ECS space, either
// to a stored map ({mapId}) or to a point ({density, clutter, structure}); experimentId narrows
// to one experiment's trials. The server ranks (docs/api.md, GET /api/recommend).
export const getRecommendation = ({ mapId, density, clutter, structure, k, experimentId } = {}) =>
  request('GET', '/api/recommend', {
    query: { map_id: mapId, density, clutter, structure, k, experiment_id: experimentId },
  });

// Server-sent events (progress and status changes). Not fetch(), but still network, so it
// lives here. Returns a function that closes the stream. The token goes in the query; a stream
// opened before a token was set stays without one (the router remounts a page whose reads
// were refused, which opens a new stream).
export function subscribeEvents({ onProgress, onExperiment, onStudy, onError } = {}) {
  if (typeof EventSource === 'undefined') return () => {};
  const source = new EventSource(eventsUrl());
  const parse = (handler) => (ev) => {
    try {
      handler?.(JSON.parse(ev.data));
    } catch {
      // A malformed event must not stop the stream.
    }
  };
  source.addEventListener('progress', parse(onProgress));
  source.addEventListener('experiment', parse((e) => onExperiment?.(fromWireExperiment(e))));
  source.addEventListener('study', parse(onStudy));
  source.onerror = (ev) => onError?.(ev, source.readyState);
  return () => source.close();
}
