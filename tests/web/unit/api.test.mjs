// The REST client with a stand-in fetch: error bodies become ApiError with the server's code
// and message; a prefetched GET is handed to the page's identical call instead of a second
// request.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { ApiError, getSummary, listExperiments, prefetch, submitExperiment } from '../../../web/js/api.js';

function fakeFetch(routes) {
  const calls = [];
  globalThis.fetch = async (url, init) => {
    calls.push([init?.method ?? 'GET', url]);
    const [status, body] = routes[url] ?? [404, { error: { code: 'not_found', message: `no ${url}` } }];
    return new Response(body === null ? null : JSON.stringify(body), { status, headers: { 'content-type': 'application/json' } });
  };
  return calls;
}

test('an error response throws ApiError with the server\'s code and message', async () => {
  fakeFetch({ '/api/experiments': [422, { error: { code: 'unprocessable', message: "unknown key 'bogus'" } }] });
  await assert.rejects(submitExperiment({ bogus: 1 }), (err) => {
    assert.ok(err instanceof ApiError);
    assert.equal(err.status, 422);
    assert.equal(err.code, 'unprocessable');
    assert.equal(err.message, "unknown key 'bogus'");
    return true;
  });
});

test('responses are converted; query parameters skip empty filters', async () => {
  const calls = fakeFetch({
    '/api/experiments': [200, { experiments: [{ id: 1, created: '2026-12-12T10:00:00Z', progress: { done: 1, total: 2 } }] }],
    '/api/experiments/3/summary?map_kind=maze': [200, { trials: 4 }],
  });
  const [e] = await listExperiments();
  assert.equal(e.createdAt.toISOString(), '2026-12-12T10:00:00.000Z');
  assert.deepEqual(await getSummary(3, { kind: 'maze', frontend: '', backend: '' }), { trials: 4 });
  assert.deepEqual(calls.map((c) => c[1]), ['/api/experiments', '/api/experiments/3/summary?map_kind=maze']);
});

test('a prefetched GET is reused once, then asked again', async () => {
  const calls = fakeFetch({ '/api/experiments/3/summary': [200, { trials: 9 }] });
  prefetch(() => { getSummary(3); });
  assert.equal(calls.length, 1);
  assert.deepEqual(await getSummary(3), { trials: 9 });
  assert.equal(calls.length, 1); // taken from the prefetch
  await getSummary(3);
  assert.equal(calls.length, 2); // a later call asks the server
});
