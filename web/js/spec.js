// The submission form's model: form values (strings, as inputs give them) -> the runner's
// experiment spec (docs/experiments.md, engine/include/mpbench/experiment/spec.hpp), with
// validation against the server's own ParamSpecs (GET /api/planners), so most mistakes are
// caught before sending. What only the server can judge (e.g. keys in the extra JSON) is left
// to it, and its message is shown. Pure: testable in Node.

export const defaultForm = () => ({
  name: 'experiment',
  seed: '1',
  problemsPerMap: '1',
  mapSets: [],
  frontends: [],
  backends: [],
  budgetMode: 'ms', // 'ms' (wall clock, the paper's 200 ms) or 'iters' (reproducible)
  budget: '200',
  extra: '', // JSON object merged into the spec: planner params, robot limits, ...
});

// The map-set kind for maps already in the lab database (docs/experiments.md, "Maps from the
// results database"): no generator, so no count or params, but the ids of the rows to run on.
export const storedKind = 'db';

export const defaultMapSet = (kind = 'maze', ids = []) => ({ kind, count: '1', params: {}, ids: [...ids] });

// Ids typed by hand ("12, 40-45 7"): commas or spaces between ids, a-b for a range. The longest
// range is the spec's map limit, so a typo like 1-1000000000 cannot hang the page.
const maxIds = 100000;
export function parseIdList(text) {
  const ids = [];
  for (const token of trimmed(text).split(/[\s,]+/).filter(Boolean)) {
    const m = /^(\d+)(?:-(\d+))?$/.exec(token);
    const lo = Number(m?.[1]);
    const hi = m?.[2] === undefined ? lo : Number(m[2]);
    if (!m || lo < 1 || hi < lo) return { ids: [], error: `'${token}' is not a map id or a range a-b of ids` };
    if (ids.length + hi - lo + 1 > maxIds) return { ids: [], error: `more than ${maxIds} ids` };
    for (let id = lo; id <= hi; id++) ids.push(id);
  }
  return { ids: [...new Set(ids)] };
}

const trimmed = (s) => String(s ?? '').trim();

// Also the maps page's (maps.js): one way to read and judge a typed number.
export function parseNumber(text, { integer = false, min = -Infinity, max = Infinity } = {}) {
  const s = trimmed(text);
  if (s === '') return { empty: true };
  const value = Number(s);
  if (!Number.isFinite(value)) return { error: `'${s}' is not a number` };
  if (integer && !Number.isInteger(value)) return { error: `must be a whole number, got ${s}` };
  if (value < min || value > max) {
    const range = max === Infinity ? `>= ${min}` : `in [${min}, ${max}]`;
    return { error: `must be ${range}, got ${s}` };
  }
  return { value };
}

// One generator parameter: {lo, hi} strings -> scalar, [lo, hi] or undefined (use default).
function buildParam(spec, entry, field, errors) {
  if (spec.choices?.length) {
    const choice = trimmed(entry?.lo);
    if (choice === '') return undefined;
    if (!spec.choices.includes(choice)) {
      errors.push({ field, message: `must be one of ${spec.choices.join(', ')}` });
      return undefined;
    }
    return choice;
  }
  const opts = { integer: !!spec.integer, min: spec.min ?? -Infinity, max: spec.max ?? Infinity };
  const lo = parseNumber(entry?.lo, opts);
  const hi = parseNumber(entry?.hi, opts);
  for (const [which, r] of [['from', lo], ['to', hi]]) {
    if (r.error) errors.push({ field, message: `${spec.name} (${which}) ${r.error}` });
  }
  if (lo.error || hi.error) return undefined;
  if (lo.empty && hi.empty) return undefined;
  if (lo.empty || hi.empty) return lo.empty ? hi.value : lo.value;
  if (lo.value > hi.value) {
    errors.push({ field, message: `${spec.name}: range [${lo.value}, ${hi.value}] is reversed` });
    return undefined;
  }
  return lo.value === hi.value ? lo.value : [lo.value, hi.value];
}

// Whether each id names a map with voxels only the server knows (422 on submit); here: at
// least one id, and ids that can be ids at all.
function storedSet(set, i, errors) {
  const ids = [...new Set(set.ids ?? [])];
  const field = `maps[${i}].ids`;
  if (!ids.length) {
    errors.push({ field, message: `map set ${i + 1}: choose at least one stored map` });
  }
  const bad = ids.filter((id) => !Number.isInteger(id) || id < 1);
  if (bad.length) errors.push({ field, message: `map set ${i + 1}: ${bad.join(', ')} is not a map id` });
  return { kind: storedKind, ids };
}

const generatorOf = (planners, kind) => planners?.generators?.find((g) => g.kind === kind);
const namesOf = (list) => (list ?? []).map((p) => p.name);

// -> {spec, errors}; spec is null when there are errors. errors: [{field, message}], where
// field names the form control (pages put the message next to it).
export function buildSpec(form, planners) {
  const errors = [];
  const spec = {};

  const name = trimmed(form.name);
  if (name === '') errors.push({ field: 'name', message: 'give the experiment a name' });
  spec.name = name;

  const seed = parseNumber(form.seed, { integer: true, min: 0 });
  if (seed.empty) errors.push({ field: 'seed', message: 'seed is required' });
  else if (seed.error) errors.push({ field: 'seed', message: `seed ${seed.error}` });
  spec.seed = seed.value;

  if (!form.mapSets?.length) errors.push({ field: 'maps', message: 'add at least one map set' });
  spec.maps = (form.mapSets ?? []).map((set, i) => {
    const field = `maps[${i}]`;
    if (set.kind === storedKind) return storedSet(set, i, errors);
    const out = { kind: set.kind };
    const count = parseNumber(set.count, { integer: true, min: 1, max: 100000 });
    if (count.empty || count.error) {
      errors.push({ field: `${field}.count`, message: `map count ${count.error ?? 'is required'}` });
    }
    out.count = count.value;
    const generator = generatorOf(planners, set.kind);
    if (!generator) {
      errors.push({ field: `${field}.kind`, message: `unknown map kind '${set.kind}'` });
      return out;
    }
    const params = {};
    for (const p of generator.params ?? []) {
      const value = buildParam(p, set.params?.[p.name], `${field}.params.${p.name}`, errors);
      if (value !== undefined) params[p.name] = value;
    }
    if (Object.keys(params).length) out.params = params;
    return out;
  });

  const problems = parseNumber(form.problemsPerMap, { integer: true, min: 1, max: 1000 });
  if (problems.empty || problems.error) {
    errors.push({ field: 'problemsPerMap', message: `problems per map ${problems.error ?? 'is required'}` });
  }
  spec.problems_per_map = problems.value;

  for (const [key, list] of [['frontends', planners?.frontends], ['backends', planners?.backends]]) {
    const chosen = form[key] ?? [];
    const known = namesOf(list);
    if (!chosen.length) errors.push({ field: key, message: `choose at least one ${key.slice(0, -1)}` });
    for (const n of chosen) {
      if (!known.includes(n)) errors.push({ field: key, message: `unknown ${key.slice(0, -1)} '${n}'` });
    }
    spec[key] = [...chosen];
  }

  const iters = form.budgetMode === 'iters';
  const budget = parseNumber(form.budget, { integer: iters, min: 1, max: iters ? 1e9 : 600000 });
  if (budget.empty || budget.error) {
    errors.push({ field: 'budget', message: `budget ${budget.error ?? 'is required'}` });
  }
  // Top-level keys in the spec (docs/experiments.md): one or the other, never both.
  spec[iters ? 'budget_iters' : 'budget_ms'] = budget.value;

  const extraText = trimmed(form.extra);
  if (extraText !== '') {
    let extra;
    try {
      extra = JSON.parse(extraText);
    } catch (err) {
      errors.push({ field: 'extra', message: `extra spec is not JSON: ${err.message}` });
    }
    if (extra !== undefined) {
      if (extra === null || typeof extra !== 'object' || Array.isArray(extra)) {
        errors.push({ field: 'extra', message: 'extra spec must be a JSON object' });
      } else {
        Object.assign(spec, extra);
      }
    }
  }

  return { spec: errors.length ? null : spec, errors };
}

// Total trial count the spec will run (shown before submitting): maps x problems x pairs. A
// stored set runs each of its ids once.
const mapsIn = (set) => (Array.isArray(set.ids) ? set.ids.length : (set.count ?? 0));
export function trialCount(spec) {
  const maps = (spec?.maps ?? []).reduce((n, m) => n + mapsIn(m), 0);
  return maps * (spec?.problems_per_map ?? 0) * (spec?.frontends?.length ?? 0) * (spec?.backends?.length ?? 0);
}
