// The access token (servers run with --token-file): token.js keeps it under one localStorage
// key; api.js sends `Authorization: Bearer` on every request while one is set and `?token=` on
// the event stream (EventSource sends no headers), and reports 401s.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { loadToken, normalizeToken, saveToken, tokenStorageKey } from '../../../web/js/token.js';
import {
  authHeaders, createMap, eventsUrl, getHealth, hasToken, isUnauthorized, listMaps, onUnauthorized, prefetch,
  setBaseUrl, setToken, submitExperiment, uploadMap,
} from '../../../web/js/api.js';

// A stand-in for localStorage.
function memoryStorage() {
  const items = new Map();
  return {
    items,
    getItem: (k) => (items.has(k) ? items.get(k) : null),
    setItem: (k, v) => items.set(k, String(v)),
    removeItem: (k) => items.delete(k),
  };
}

function fakeFetch(status = 200, body = {}) {
  const calls = [];
  globalThis.fetch = async (url, init) => {
    calls.push({ url, method: init?.method, headers: init?.headers ?? {} });
    return new Response(JSON.stringify(body), { status, headers: { 'content-type': 'application/json' } });
  };
  return calls;
}

test('the token is kept under one key, trimmed; an empty one clears it', () => {
  const storage = memoryStorage();
  assert.equal(loadToken(storage), '');
  assert.equal(saveToken('  s3cret \n', storage), 's3cret');
  assert.deepEqual([...storage.items], [[tokenStorageKey, 's3cret']]);
  assert.equal(loadToken(storage), 's3cret');
  assert.equal(saveToken('', storage), '');
  assert.equal(storage.items.size, 0);
  assert.equal(normalizeToken(undefined), '');
});

test('storage that is missing or throws keeps nothing and breaks nothing', () => {
  assert.equal(loadToken(null), '');
  assert.equal(saveToken('x', null), 'x');
  const broken = { getItem() { throw new Error('denied'); }, setItem() { throw new Error('quota'); }, removeItem() { throw new Error('denied'); } };
  assert.equal(loadToken(broken), '');
  assert.equal(saveToken('x', broken), 'x');
  assert.equal(saveToken('', broken), '');
});

test('the Authorization header only while a token is set', () => {
  assert.deepEqual(authHeaders(''), {});
  assert.deepEqual(authHeaders('abc'), { authorization: 'Bearer abc' });
  setToken('abc');
  assert.equal(hasToken(), true);
  assert.deepEqual(authHeaders(), { authorization: 'Bearer abc' });
  setToken('');
  assert.equal(hasToken(), false);
  assert.deepEqual(authHeaders(), {});
});

test('the event stream URL carries ?token= (escaped) only while a token is set', () => {
  assert.equal(eventsUrl(''), '/api/events');
  assert.equal(eventsUrl('a b&c=d'), '/api/events?token=a+b%26c%3Dd');
  setBaseUrl('http://127.0.0.1:9/');
  try {
    setToken('t0k');
    assert.equal(eventsUrl(), 'http://127.0.0.1:9/api/events?token=t0k');
  } finally {
    setBaseUrl('');
    setToken('');
  }
});

test('every request sends the header with a token, none without; the token never goes in a URL', async () => {
  const calls = fakeFetch(201, { id: 1 });
  setToken('s3cret');
  try {
    await getHealth();
    await listMaps({ limit: 25, order: 'newest' });
    await submitExperiment({ name: 'x' });
    await createMap({ kind: 'maze' });
    await uploadMap(new Uint8Array([1, 2]), { format: 'xyz' });
  } finally {
    setToken('');
  }
  for (const c of calls) {
    assert.equal(c.headers.authorization, 'Bearer s3cret', `${c.method} ${c.url}`);
    assert.ok(!c.url.includes('s3cret'), c.url);
  }
  // Bodies keep their own content type beside it.
  assert.equal(calls[2].headers['content-type'], 'application/json');
  assert.equal(calls[4].headers['content-type'], 'application/octet-stream');
  await getHealth();
  assert.equal(calls.at(-1).headers.authorization, undefined);
});

test('a 401 is reported to the listeners with the method and path, and still thrown', async () => {
  fakeFetch(401, { error: { code: 'unauthorized', message: "this server needs 'Authorization: Bearer <token>' for POST /api/maps" } });
  const seen = [];
  const off = onUnauthorized(({ method, path, error }) => seen.push([method, path, error.status]));
  await assert.rejects(createMap({ kind: 'maze' }), (err) => {
    assert.ok(isUnauthorized(err));
    assert.equal(err.code, 'unauthorized');
    assert.match(err.message, /Bearer/);
    return true;
  });
  off();
  await assert.rejects(createMap({ kind: 'maze' }));
  assert.deepEqual(seen, [['POST', '/api/maps', 401]]);
  assert.equal(isUnauthorized(new Error('x')), false);
});

test('setting the token drops prefetched answers, which were asked with the old one', async () => {
  const calls = fakeFetch(200, { maps: [], total: 0 });
  prefetch(() => { listMaps({ limit: 25 }); });
  setToken('new');
  try {
    await listMaps({ limit: 25 });
  } finally {
    setToken('');
  }
  assert.equal(calls.length, 2);
  assert.equal(calls[1].headers.authorization, 'Bearer new');
});
