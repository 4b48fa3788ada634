#!/usr/bin/python3
"""Per planner pair: successes, front-end failures, flight failures, and how many of those leave
the map box. Flight failures are replayed (`mpbench map gen` + `mpbench plan --json`, as in
docs/altro.md) to read the flown path; a replay that no longer fails is reported as such.

usage: face_exits.py MPBENCH RESULTS.jsonl [--frontend-param k=v ...] [--work DIR]
"""
import collections
import json
import os
import subprocess
import sys
import tempfile


def replay(mpbench, r, work, extra):
    mapfile = os.path.join(work, f"map{r['map_index']}.mpmap")
    if not os.path.exists(mapfile):
        cmd = [mpbench, "map", "gen", "--kind", r["map_kind"], "--seed", str(r["map_seed"]),
               "--resolution", str(r["resolution"]), "--out", mapfile]
        for k, v in r["map_params"].items():
            cmd += ["--param", f"{k}={v}"]
        subprocess.run(cmd, check=True, capture_output=True)
    cmd = [mpbench, "plan", "--map", mapfile, "--frontend", r["frontend"], "--backend",
           r["backend"], "--start", ",".join(map(repr, r["start"])), "--goal",
           ",".join(map(repr, r["goal"])), "--seed", str(r["seed"]), "--json"]
    cmd += (["--budget-iters", str(r["budget_iters"])] if r.get("budget_iters")
            else ["--budget-ms", str(r["budget_ms"])])
    for kv in extra:
        cmd += ["--frontend-param", kv]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def face_distance(points, lo, hi):
    """Smallest distance of the points inside the side faces and the ceiling (negative: out)."""
    best = float("inf")
    for p in points:
        x, y, z = p[-3:]
        best = min(best, x - lo[0], hi[0] - x, y - lo[1], hi[1] - y, hi[2] - z)
    return best


def main():
    mpbench, results = sys.argv[1], sys.argv[2]
    extra = [sys.argv[i + 1] for i, a in enumerate(sys.argv) if a == "--frontend-param"]
    work = (sys.argv[sys.argv.index("--work") + 1] if "--work" in sys.argv
            else tempfile.mkdtemp(prefix="face_exits"))
    rows = collections.defaultdict(collections.Counter)
    failures = []
    for line in open(results):
        r = json.loads(line)
        if r["map_kind"] == "maze" and r["map_size"][0] <= 1.5:
            continue  # obstacle600's 1,200 tiny mazes: they only advance the seeds
        pair = (r["frontend"], r["backend"])
        c = rows[pair]
        c["trials"] += 1
        c["success"] += r["success"]
        stage = r["failure_stage"] or "none"
        if stage != "none":
            c[stage] += 1
        if stage == "flight":
            failures.append(r)
    print("| pair | trials | success | front-end fail | back-end fail | flight fail | of which leave the box |")
    print("|---|---|---|---|---|---|---|")
    exits = collections.Counter()
    details = []
    for r in failures:
        rec = replay(mpbench, r, work, extra)
        art = rec.get("artifacts", rec)
        lo = r["map_origin"]
        hi = [lo[i] + r["map_size"][i] for i in range(3)]
        flown = art.get("flown") or []
        path = art.get("frontend_path") or []
        dflown = face_distance(flown, lo, hi) if flown else float("nan")
        dpath = face_distance(path, lo, hi) if path else float("nan")
        same = rec.get("failure_reason") == r["failure_reason"]
        # A box exit: the replayed flight failed on a flown collision with its centre outside
        # (a diverged flight leaves everything; it is not counted as an exit).
        replayed = rec.get("failure_reason") or ""
        if replayed.startswith("collision: flown") and dflown < 0:
            exits[(r["frontend"], r["backend"])] += 1
        details.append((r["frontend"], r["backend"], r["map_index"], r["failure_reason"],
                        "same" if same else "replay: " + (rec.get("failure_reason") or "success"),
                        dpath, dflown))
    for pair in sorted(rows):
        c = rows[pair]
        print(f"| {pair[0]} + {pair[1]} | {c['trials']} | {c['success']} | {c['frontend']} | "
              f"{c['backend'] + c['limits'] + c['collision']} | {c['flight']} | {exits[pair]} |")
    print()
    for d in details:
        print("%s + %s map %d: %s (%s); front-end path %.3f m, flown %.3f m inside the faces" % d)


main()
