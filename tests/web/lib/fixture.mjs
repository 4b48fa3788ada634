// The large database for the timing checks: 2,000 maps and 20,000 trials. Prefers the server's
// own fixture generator when it has one (`mpbench fixture`, or scripts/make_fixture_db.sh);
// otherwise writes runner result lines (docs/experiments.md) and loads them with
// `mpbench import FILE --db DB`, the same path a cluster run's shards take.
import { execFileSync, spawnSync } from 'node:child_process';
import { createWriteStream, existsSync } from 'node:fs';
import { join } from 'node:path';

// Seeded PRNG (mulberry32): the fixture is the same every run.
function rng(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

const frontends = ['jps', 'rrtstar', 'mpl', 'sst', 'dispersion'];
const backends = ['gcopter', 'altro'];
const kinds = ['maze', 'obstacle', 'real'];

// maps x frontends x backends result lines (one problem per map): 2,000 x 5 x 2 = 20,000.
export async function writeResultLines(path, { maps = 2000, name = 'perf-fixture' } = {}) {
  const rand = rng(42);
  const out = createWriteStream(path);
  let task = 0;
  for (let m = 0; m < maps; m++) {
    const kind = kinds[m % kinds.length];
    const ecs = { density: 0.02 + 0.3 * rand(), clutter: 0.02 + 0.2 * rand(), structure: 0.2 + 0.7 * rand() };
    const start = [1, 1 + 8 * rand(), 1 + 3 * rand()];
    const goal = [19, 1 + 8 * rand(), 1 + 3 * rand()];
    for (const frontend of frontends) {
      const feOk = rand() < 0.85;
      const feMs = 5 + 200 * rand();
      backends.forEach((backend, bi) => {
        const beOk = feOk && rand() < 0.85;
        const line = {
          experiment: name, task_index: task, backend_index: bi,
          map_index: m, map_uid: `${kind}-fixture${m.toString(16).padStart(8, '0')}`, map_kind: kind,
          map_params: { p: 0.3 }, map_seed: m + 1, ecs,
          problem_index: 0, start, goal, frontend, backend, seed: 1000 + task,
          frontend_success: feOk, frontend_reason: feOk ? '' : 'timeout', frontend_ms: feMs,
          frontend_roundtrip_ms: null,
          frontend_length_m: feOk ? 18 + 6 * rand() : null, frontend_expansions: Math.floor(1e4 * rand()),
          frontend_duration_s: feOk ? 8 + 4 * rand() : null,
          corridor_ms: feOk ? 2 * rand() : null, polytopes: feOk ? 5 + Math.floor(20 * rand()) : null,
          backend_success: feOk ? beOk : null, backend_reason: feOk && !beOk ? 'infeasible' : '',
          backend_ms: feOk ? 20 + 500 * rand() : null, backend_roundtrip_ms: null,
          backend_iterations: feOk ? Math.floor(200 * rand()) : null,
          backend_cost: feOk ? 10 * rand() : null, backend_violation: feOk ? 0 : null,
          success: beOk, collision: false, min_clearance_m: beOk ? 0.2 + 0.3 * rand() : null,
          failure_stage: feOk ? (beOk ? '' : 'backend') : 'frontend',
          failure_reason: feOk ? (beOk ? '' : 'infeasible') : 'timeout',
          duration_s: beOk ? 8 + 4 * rand() : null, jerk_integral: beOk ? 2 + 4 * rand() : null,
          tracking_error_m: beOk ? 0.01 + 0.02 * rand() : null, rpm3_mean: beOk ? (0.7 + 0.3 * rand()) * 1e10 : null,
          rotor_cubed_integral: beOk ? (5 + 10 * rand()) * 1e10 : null,
          max_speed: beOk ? 2 + rand() : null, max_thrust: beOk ? 15 + 10 * rand() : null,
        };
        out.write(JSON.stringify(line) + '\n');
      });
      task++;
    }
  }
  await new Promise((resolve, reject) => out.end((err) => (err ? reject(err) : resolve())));
  return { maps, trials: maps * frontends.length * backends.length };
}

const helpText = (binary) => {
  const r = spawnSync(binary, ['help'], { encoding: 'utf8' });
  return `${r.stdout}${r.stderr}`;
};

// -> {db, how}; the database holds at least `maps` maps and `trials` trials.
export async function buildPerfDb({ binary, work, maps = 2000, trials = 20000 }) {
  const db = join(work, 'perf.db');
  const help = helpText(binary);
  if (/^\s*fixture\b/m.test(help)) {
    execFileSync(binary, ['fixture', '--db', db, '--maps', String(maps), '--trials', String(trials)], { stdio: 'inherit' });
    return { db, how: 'mpbench fixture' };
  }
  if (existsSync('scripts/make_fixture_db.sh')) {
    execFileSync('bash', ['scripts/make_fixture_db.sh', db, String(maps), String(trials)], { stdio: 'inherit' });
    return { db, how: 'scripts/make_fixture_db.sh' };
  }
  const jsonl = join(work, 'perf-fixture.jsonl');
  await writeResultLines(jsonl, { maps });
  execFileSync(binary, ['import', jsonl, '--db', db], { stdio: 'inherit' });
  return { db, how: 'result lines + mpbench import' };
}
