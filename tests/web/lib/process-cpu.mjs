// CPU time of processes from /proc, for the benchmarks (scripts/bench_pages.mjs,
// scripts/bench_plots.mjs): on a shared machine the CPU a page or a request cost is a fairer
// number than its wall time. Linux only.
import { readdirSync, readFileSync } from 'node:fs';

const ticks = 100; // USER_HZ on Linux

// The fields of /proc/PID/stat after the command name (which may hold spaces).
const statOf = (pid) => readFileSync(`/proc/${pid}/stat`, 'utf8').split(') ')[1].split(' ');

// CPU seconds (user + system) of one process.
export const cpuOf = (pid) => {
  const f = statOf(pid);
  return (Number(f[11]) + Number(f[12])) / ticks;
};

// CPU seconds of every process below this one except `serverPid` and its children: Chromium's
// browser, GPU and renderer processes.
export function browserCpu(serverPid) {
  const parent = new Map();
  for (const name of readdirSync('/proc')) {
    if (!/^\d+$/.test(name)) continue;
    try {
      parent.set(Number(name), Number(statOf(name)[1]));
    } catch {
      // gone meanwhile
    }
  }
  let total = 0;
  for (const pid of parent.keys()) {
    let p = pid;
    while (p > 1 && p !== process.pid && p !== serverPid) p = parent.get(p) ?? 0;
    if (p !== process.pid || pid === process.pid) continue;
    try {
      total += cpuOf(pid);
    } catch {
      // gone meanwhile
    }
  }
  return total;
}

// Resident set size of a process in MB.
export const rssMb = (pid) => Number(readFileSync(`/proc/${pid}/status`, 'utf8').match(/VmRSS:\s+(\d+)/)[1]) / 1024;

// The 1-minute load average, as printed beside every measurement.
export const loadAverage = () => readFileSync('/proc/loadavg', 'utf8').split(' ')[0];

export const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
