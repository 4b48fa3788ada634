#!/usr/bin/python3
"""Wall and CPU time of one tuning study in the server (docs/benchmarks.md, "Tuning studies").

Starts `mpbench serve` on a fresh database under /usr/bin/time, submits the study, waits until it
is final, stops the server and prints the study's wall time and the CPU time of the server and
every process it ran (task workers, the tuning child), which /usr/bin/time counts once they are
reaped at shutdown:

    scripts/bench_study.py --mpbench build/mpbench --study docs/tuning/study-rrtstar.json --workers 2
    scripts/bench_study.py --mpbench build/mpbench --study docs/tuning/study-pair.json --workers 2
"""

import argparse
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
import urllib.request
from datetime import datetime


def call(base, method, path, body=None):
    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(base + path, data=data, method=method,
                                 headers={"content-type": "application/json"})
    with urllib.request.urlopen(req) as res:
        return json.loads(res.read() or b"null")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mpbench", default="build/mpbench")
    ap.add_argument("--study", required=True)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    study = json.load(open(args.study))
    with tempfile.TemporaryDirectory(prefix="mpbench-bench-study-") as tmp:
        server = subprocess.Popen(
            ["/usr/bin/time", "-v", args.mpbench, "serve", "--db", f"{tmp}/bench.db", "--port", "0",
             "--workers", str(args.workers)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
            text=True)
        base = None
        while base is None:
            line = server.stdout.readline()
            if not line:
                sys.exit("the server did not start: " + server.stderr.read())
            m = re.search(r"(http://127\.0\.0\.1:\d+)/", line)
            base = m.group(1) if m else None
        t0 = time.monotonic()
        sid = call(base, "POST", "/api/studies", study)["id"]
        while True:
            s = call(base, "GET", f"/api/studies/{sid}")
            if s["status"] in ("done", "failed", "cancelled"):
                break
            time.sleep(0.5)
        wall = time.monotonic() - t0
        # SIGTERM to mpbench itself (GNU time does not pass signals on): it stops its workers
        # and the child, reaps them, and time reports everyone's CPU.
        with open(f"/proc/{server.pid}/task/{server.pid}/children") as f:
            for pid in f.read().split():
                os.kill(int(pid), signal.SIGTERM)
        _, err = server.communicate()
    cpu = {k: float(v) for k, v in re.findall(r"(User|System) time \(seconds\): ([\d.]+)", err)}
    started = datetime.fromisoformat(s["started"].replace("Z", "+00:00"))
    finished = datetime.fromisoformat(s["finished"].replace("Z", "+00:00"))
    judged = len(s["history"]) + (2 if s.get("held_out") else 0)
    print(json.dumps({
        "status": s["status"], "error": s["error"], "trials": len(s["history"]),
        "judged_experiments": judged, "wall_s": round(wall, 1),
        "study_wall_s": (finished - started).total_seconds(),
        "cpu_user_s": cpu.get("User"), "cpu_system_s": cpu.get("System"),
        "best": s["best"], "importances": s.get("importances"), "held_out": {k: {"successes": v["successes"], "trials": v["trials"]}
                                        for k, v in (s.get("held_out") or {}).items()},
    }, indent=1))
    return 0 if s["status"] == "done" else 1


if __name__ == "__main__":
    sys.exit(main())
