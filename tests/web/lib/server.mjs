// Starts a real `mpbench serve` on a free 127.0.0.1 port with its own database, waits until
// /api/health answers, and stops it (SIGTERM, then SIGKILL) at the end. No mocks.
import { spawn } from 'node:child_process';
import { createServer } from 'node:net';
import { createWriteStream } from 'node:fs';
import { setTimeout as sleep } from 'node:timers/promises';

export function freePort() {
  return new Promise((resolve, reject) => {
    const s = createServer();
    s.unref();
    s.on('error', reject);
    s.listen(0, '127.0.0.1', () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
}

export async function startServer({ binary, db, web = 'web', log, extraArgs = [] }) {
  const port = await freePort();
  const args = ['serve', '--db', db, '--port', String(port), '--web', web, ...extraArgs];
  const child = spawn(binary, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  const out = log ? createWriteStream(log) : null;
  child.stdout.on('data', (d) => out?.write(d));
  child.stderr.on('data', (d) => out?.write(d));
  let exited = null;
  child.on('exit', (code, signal) => { exited = { code, signal }; });
  const url = `http://127.0.0.1:${port}`;
  const deadline = Date.now() + 60_000;
  for (;;) {
    if (exited) throw new Error(`mpbench serve exited early (${JSON.stringify(exited)}); see ${log}`);
    try {
      const res = await fetch(`${url}/api/health`);
      if (res.ok) break;
    } catch {
      // not listening yet
    }
    if (Date.now() > deadline) {
      child.kill('SIGKILL');
      throw new Error(`mpbench serve did not answer /api/health within 60 s; see ${log}`);
    }
    await sleep(200);
  }
  return {
    url,
    port,
    pid: child.pid, // for CPU-time measurements (scripts/bench_plots.mjs)
    kill() { if (!exited) child.kill('SIGKILL'); }, // for the watchdog: no waiting
    async stop() {
      if (exited) return;
      const done = new Promise((r) => child.once('exit', r));
      child.kill('SIGTERM');
      const timer = setTimeout(() => child.kill('SIGKILL'), 10_000);
      await done;
      clearTimeout(timer);
      out?.end();
    },
  };
}

// JSON helper for the test's own look at the API (to compare the DOM against).
export async function api(base, path, init = {}) {
  const res = await fetch(`${base}${path}`, {
    ...init,
    headers: { 'content-type': 'application/json', ...(init.headers ?? {}) },
  });
  const text = await res.text();
  let body = null;
  try { body = text ? JSON.parse(text) : null; } catch { body = text; }
  return { status: res.status, body, headers: res.headers };
}
