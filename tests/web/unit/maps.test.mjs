// The maps page's model (web/js/maps.js): the format from a file's name, the crop box, the
// upload query and the generate body with their errors, the list's query; and the upload
// request itself: the file's bytes as the body, not multipart.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  buildGenerateBody, buildUploadQuery, formatFromFileName, mapsListQuery, parseCrop,
} from '../../../web/js/maps.js';
import { createMap, uploadMap } from '../../../web/js/api.js';

test('the format comes from the file name\'s extension, in any case', () => {
  assert.equal(formatFromFileName('scan.pcd'), 'pcd');
  assert.equal(formatFromFileName('Lab Scan.PLY'), 'ply');
  assert.equal(formatFromFileName('dir.v2/hall.xyz'), 'xyz');
  assert.equal(formatFromFileName('scan.pcd.gz'), null);
  assert.equal(formatFromFileName('scan.txt'), null);
  assert.equal(formatFromFileName('pcd'), null);
  assert.equal(formatFromFileName(''), null);
  assert.equal(formatFromFileName(undefined), null);
});

test('a crop box is six numbers, commas or spaces, each max above its min', () => {
  assert.deepEqual(parseCrop(''), { crop: null });
  assert.deepEqual(parseCrop('  '), { crop: null });
  assert.deepEqual(parseCrop('0,0,0,20,10,5'), { crop: [0, 0, 0, 20, 10, 5] });
  assert.deepEqual(parseCrop(' -1.5, -2 0 3 4e0,  2.5 '), { crop: [-1.5, -2, 0, 3, 4, 2.5] });
  assert.match(parseCrop('1,2,3').error, /six numbers.*got 3/);
  assert.match(parseCrop('1,2,3,4,5,6,7').error, /got 7/);
  assert.match(parseCrop('0,0,0,a,1,1').error, /'a' is not a number/);
  assert.match(parseCrop('0,0,0,1,Infinity,1').error, /'Infinity' is not a number/);
  assert.match(parseCrop('0,5,0,1,5,1').error, /y1 \(5\) must be above y0 \(5\)/);
  assert.match(parseCrop('0,0,2,1,1,1').error, /z1 \(1\) must be above z0 \(2\)/);
});

const file = (name, size = 10) => ({ name, size });
const form = (changes = {}) => ({ format: '', resolution: '0.1', crop: '', name: '', ...changes });

test('the upload query: format from the name unless chosen, resolution, crop and name', () => {
  assert.deepEqual(buildUploadQuery(form(), file('lab.xyz')), { query: { format: 'xyz', resolution: 0.1 }, errors: [] });
  assert.deepEqual(buildUploadQuery(form({ format: 'ply', resolution: '0.05', crop: '0 0 0 4 3 2', name: ' lab ' }), file('scan.txt')), {
    query: { format: 'ply', resolution: 0.05, crop: '0,0,0,4,3,2', name: 'lab' }, errors: [],
  });
});

test('upload mistakes are caught before sending, each naming its field', () => {
  const fields = (f, fl) => buildUploadQuery(f, fl).errors.map((e) => e.field);
  assert.deepEqual(fields(form(), null), ['file']);
  assert.deepEqual(fields(form(), file('empty.pcd', 0)), ['file']);
  assert.deepEqual(fields(form(), file('scan.e57')), ['format']);
  assert.match(buildUploadQuery(form(), file('scan.e57')).errors[0].message, /cannot tell the format of 'scan.e57'/);
  assert.deepEqual(fields(form({ format: 'e57' }), file('scan.pcd')), ['format']);
  // LAS and OctoMap files are read; LAZ is refused by name before any upload.
  assert.equal(buildUploadQuery(form(), file('tile.LAS')).query.format, 'las');
  assert.equal(buildUploadQuery(form(), file('house.bt')).query.format, 'bt');
  assert.match(buildUploadQuery(form(), file('tile.laz')).errors[0].message, /tile.laz is LAZ/);
  assert.deepEqual(fields(form({ resolution: '0.01' }), file('a.pcd')), ['resolution']);
  assert.deepEqual(fields(form({ resolution: '2' }), file('a.pcd')), ['resolution']);
  assert.deepEqual(fields(form({ resolution: '' }), file('a.pcd')), ['resolution']);
  assert.deepEqual(fields(form({ crop: '1,2,3' }), file('a.pcd')), ['crop']);
  assert.deepEqual(fields(form({ name: 'x'.repeat(201) }), file('a.pcd')), ['name']);
  assert.equal(buildUploadQuery(form({ crop: '1,2,3' }), file('a.pcd')).query, null);
  // The bounds themselves are allowed.
  assert.deepEqual(fields(form({ resolution: '0.02' }), file('a.pcd')), []);
  assert.deepEqual(fields(form({ resolution: '1' }), file('a.pcd')), []);
});

const maze = { kind: 'maze', params: [
  { name: 'size_x', default: 20, min: 2, max: 200, integer: false },
  { name: 'cells', default: 10, min: 2, max: 100, integer: true },
  { name: 'style', default: 0, choices: ['grid', 'rooms'] },
] };
const gen = (changes = {}) => ({ kind: 'maze', seed: '3', resolution: '0.1', name: '', params: {}, ...changes });

test('the generate body: one value per parameter, defaults left out', () => {
  assert.deepEqual(buildGenerateBody(gen(), maze), { body: { kind: 'maze', seed: 3, params: {}, resolution: 0.1 }, errors: [] });
  assert.deepEqual(buildGenerateBody(gen({ name: 'hall', params: { size_x: '10.5', cells: ' 8 ', style: 'rooms' } }), maze).body, {
    kind: 'maze', seed: 3, params: { size_x: 10.5, cells: 8, style: 'rooms' }, resolution: 0.1, name: 'hall',
  });
});

test('generate mistakes name their fields', () => {
  const fields = (f, g = maze) => buildGenerateBody(f, g).errors.map((e) => e.field);
  assert.deepEqual(fields(gen({ kind: 'volcano' }), null), ['kind']);
  assert.deepEqual(fields(gen({ seed: '' })), ['seed']);
  assert.deepEqual(fields(gen({ seed: '1.5' })), ['seed']);
  assert.deepEqual(fields(gen({ seed: '-1' })), ['seed']);
  assert.deepEqual(fields(gen({ resolution: '5' })), ['resolution']);
  assert.deepEqual(fields(gen({ params: { size_x: '1' } })), ['params.size_x']);
  assert.deepEqual(fields(gen({ params: { cells: '2.5' } })), ['params.cells']);
  assert.deepEqual(fields(gen({ params: { style: 'spiral' } })), ['params.style']);
  assert.match(buildGenerateBody(gen({ params: { size_x: '1' } }), maze).errors[0].message, /size_x must be in \[2, 200\], got 1/);
});

test('the list query: the server\'s kind filter only when set, one page of 25, newest first', () => {
  assert.deepEqual(mapsListQuery({ kind: '', offset: 0 }), { kind: undefined, limit: 25, offset: 0, order: 'newest' });
  assert.deepEqual(mapsListQuery({ kind: 'real', offset: 50 }), { kind: 'real', limit: 25, offset: 50, order: 'newest' });
  assert.deepEqual(mapsListQuery(), { kind: undefined, limit: 25, offset: 0, order: 'newest' });
});

function fakeFetch(status, body) {
  const calls = [];
  globalThis.fetch = async (url, init) => {
    calls.push({ url, init });
    return new Response(JSON.stringify(body), { status, headers: { 'content-type': 'application/json' } });
  };
  return calls;
}

test('uploadMap sends the bytes as they are, with the query; createMap sends JSON', async () => {
  const calls = fakeFetch(201, { id: 9, kind: 'real' });
  const bytes = new TextEncoder().encode('0 0 0\n1 1 1\n');
  const { query } = buildUploadQuery(form({ crop: '0,0,0,4,3,2', name: 'lab one' }), file('a.xyz'));
  assert.deepEqual(await uploadMap(bytes, query), { id: 9, kind: 'real' });
  const sent = new URL(calls[0].url, 'http://x');
  assert.equal(sent.pathname, '/api/maps/upload');
  assert.deepEqual(Object.fromEntries(sent.searchParams), { format: 'xyz', resolution: '0.1', crop: '0,0,0,4,3,2', name: 'lab one' });
  assert.equal(calls[0].init.method, 'POST');
  assert.equal(calls[0].init.body, bytes); // not FormData, not JSON
  assert.equal(calls[0].init.headers['content-type'], 'application/octet-stream');

  await createMap({ kind: 'maze', seed: 1, params: {}, resolution: 0.1 });
  assert.equal(calls[1].url, '/api/maps');
  assert.equal(calls[1].init.headers['content-type'], 'application/json');
  assert.deepEqual(JSON.parse(calls[1].init.body), { kind: 'maze', seed: 1, params: {}, resolution: 0.1 });
});

test('a refused upload throws the server\'s message', async () => {
  fakeFetch(422, { error: { code: 'unprocessable', message: "pcd: not a PCD file (unexpected header line 'garbage')" } });
  await assert.rejects(uploadMap(new Uint8Array([1]), { format: 'pcd' }), (err) =>
    err.status === 422 && err.message === "pcd: not a PCD file (unexpected header line 'garbage')");
});
