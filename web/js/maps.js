// The maps page's model: upload form values -> the query of POST /api/maps/upload, generate form
// values -> the body of POST /api/maps, and the query of one page of GET /api/maps (docs/api.md,
// "Maps"). What the page can check before sending is checked here (the format from the file
// name, the crop box, the resolution's range), so a typo costs no upload of a large scan; what
// only the server can judge (whether the bytes are a cloud at all) comes back as its message.
// Pure: testable in Node.
import { parseNumber } from './spec.js';

// Point clouds, LAS (LAZ is refused: decompress it first) and OctoMap octrees.
export const cloudFormats = ['pcd', 'ply', 'xyz', 'las', 'bt', 'ot'];
export const resolutionRange = { min: 0.02, max: 1 }; // the server's bounds, in metres
export const defaultResolution = '0.1';
export const mapsPageSize = 25;
const maxName = 200; // the server's limit

// 'lab scan.PLY' -> 'ply'; null when the extension is not a cloud format the server reads.
export function formatFromFileName(name) {
  const m = /\.([^./\\]+)$/.exec(String(name ?? '').trim());
  const ext = m?.[1].toLowerCase();
  return cloudFormats.includes(ext) ? ext : null;
}

// 'x0,y0,z0,x1,y1,z1' (commas and/or spaces, as the CLI's --crop) -> {crop: [6 numbers] | null}
// or {error}. Empty = no crop. Each max must lie above its min: the server would otherwise crop
// to an empty box and refuse the cloud with a less direct message.
export function parseCrop(text) {
  const s = String(text ?? '').trim();
  if (s === '') return { crop: null };
  const parts = s.split(/[\s,]+/).filter(Boolean);
  if (parts.length !== 6) return { error: `crop needs six numbers x0,y0,z0,x1,y1,z1, got ${parts.length}` };
  const crop = parts.map(Number);
  const bad = parts.find((p, i) => !Number.isFinite(crop[i]));
  if (bad !== undefined) return { error: `crop: '${bad}' is not a number` };
  for (let k = 0; k < 3; k++) {
    if (!(crop[k] < crop[k + 3])) {
      const axis = 'xyz'[k];
      return { error: `crop: ${axis}1 (${crop[k + 3]}) must be above ${axis}0 (${crop[k]})` };
    }
  }
  return { crop };
}

function resolutionOf(text, errors) {
  const r = parseNumber(text, resolutionRange);
  if (r.empty) errors.push({ field: 'resolution', message: 'resolution is required' });
  else if (r.error) errors.push({ field: 'resolution', message: `resolution ${r.error}` });
  return r.value;
}

function nameOf(text, errors) {
  const name = String(text ?? '').trim();
  if (name.length > maxName) errors.push({ field: 'name', message: `name is longer than ${maxName} characters` });
  return name;
}

// form: {format ('' = from the file name), resolution, crop, name} as strings; file: {name, size}.
// -> {query, errors}; query is null when there are errors. The query's keys are the server's.
export function buildUploadQuery(form, file) {
  const errors = [];
  if (!file) {
    errors.push({ field: 'file', message: 'choose a scan file (.pcd, .ply, .xyz, .las, .bt or .ot)' });
  } else if (file.size === 0) {
    errors.push({ field: 'file', message: `${file.name} is empty` });
  }
  let format = form.format || null;
  if (format && !cloudFormats.includes(format)) {
    errors.push({ field: 'format', message: `format must be one of ${cloudFormats.join(', ')}, got '${format}'` });
  }
  if (!format && file) {
    format = formatFromFileName(file.name);
    if (/\.laz$/i.test(file.name)) errors.push({ field: 'file', message: `${file.name} is LAZ (compressed LAS): decompress it to .las first` });
    else if (!format) errors.push({ field: 'format', message: `cannot tell the format of '${file.name}' from its name: choose one of ${cloudFormats.join(', ')}` });
  }
  const resolution = resolutionOf(form.resolution, errors);
  const { crop, error } = parseCrop(form.crop);
  if (error) errors.push({ field: 'crop', message: error });
  const name = nameOf(form.name, errors);
  if (errors.length) return { query: null, errors };
  const query = { format, resolution };
  if (crop) query.crop = crop.join(',');
  if (name) query.name = name;
  return { query, errors };
}

// form: {kind, seed, resolution, name, params: {name: string}}; generator: its entry of
// /api/planners "generators" ({kind, params: [ParamSpec]}). One map, so each parameter takes
// one value (no ranges as in an experiment's map set); empty = the generator's default.
export function buildGenerateBody(form, generator) {
  const errors = [];
  if (!generator) {
    errors.push({ field: 'kind', message: `unknown map kind '${form.kind}'` });
    return { body: null, errors };
  }
  const seed = parseNumber(form.seed, { integer: true, min: 0, max: 2 ** 53 });
  if (seed.empty) errors.push({ field: 'seed', message: 'seed is required' });
  else if (seed.error) errors.push({ field: 'seed', message: `seed ${seed.error}` });
  const resolution = resolutionOf(form.resolution, errors);
  const name = nameOf(form.name, errors);
  const params = {};
  for (const p of generator.params ?? []) {
    const raw = String(form.params?.[p.name] ?? '').trim();
    if (raw === '') continue;
    const field = `params.${p.name}`;
    if (p.choices?.length) {
      if (p.choices.includes(raw)) params[p.name] = raw;
      else errors.push({ field, message: `${p.name} must be one of ${p.choices.join(', ')}` });
      continue;
    }
    const v = parseNumber(raw, { integer: !!p.integer, min: p.min ?? -Infinity, max: p.max ?? Infinity });
    if (v.error) errors.push({ field, message: `${p.name} ${v.error}` });
    else params[p.name] = v.value;
  }
  if (errors.length) return { body: null, errors };
  const body = { kind: generator.kind, seed: seed.value, params, resolution };
  if (name) body.name = name;
  return { body, errors };
}

// One page of the stored-maps list (the maps page's URL, or a picker's browse state) -> the
// GET /api/maps query. The router prefetches with it, so it must be what the page asks for.
// Newest first (the server's default is oldest first): a map just uploaded or generated is on
// the first page of both lists, however many maps the database holds.
export const mapsListQuery = ({ kind = '', offset = 0 } = {}) =>
  ({ kind: kind || undefined, limit: mapsPageSize, offset, order: 'newest' });
