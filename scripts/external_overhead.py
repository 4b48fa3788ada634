#!/usr/bin/python3
"""Protocol overhead of external planners from a result file: per front-end (and per back-end),
the median and p99 of roundtrip_ms - ms (the wall time the protocol adds to the planner's own
time) and the median planner time (docs/benchmarks.md, "External planner protocol overhead").

    build/mpbench run docs/external/overhead.json --planners examples/planners.json \
        --out /tmp/overhead.jsonl && scripts/external_overhead.py /tmp/overhead.jsonl
    build/mpbench run docs/external/backend_overhead.json --planners examples/planners.json \
        --out /tmp/backend_overhead.jsonl && scripts/external_overhead.py /tmp/backend_overhead.jsonl
    build/mpbench run docs/external/cpp_backend_overhead.json --planners examples/planners.json \
        --out /tmp/backends.jsonl && scripts/external_overhead.py /tmp/backends.jsonl

The planner's own time is the same work done in process (each example reports the time of its
computation alone), so the overhead column is what the protocol adds to running it built in.

With --json, the rows as JSON (docs/external/overhead.json keeps them beside the command).
"""
import json
import sys


def percentile(values, q):
    values = sorted(values)
    if not values:
        return float("nan")
    k = min(len(values) - 1, max(0, round(q * (len(values) - 1))))
    return values[k]


def collect(path, stage):
    """Rows per planner of `stage` ("frontend" or "backend") over the trials where it ran."""
    rows = {}
    seen = set()
    for line in open(path):
        t = json.loads(line)
        ms, roundtrip = t[stage + "_ms"], t[stage + "_roundtrip_ms"]
        if ms is None:
            continue  # the stage did not run (a back-end after a failed front-end)
        if stage == "frontend":  # one front-end run per task, shared by its back-ends
            if t["task_index"] in seen:
                continue
            seen.add(t["task_index"])
        r = rows.setdefault(t[stage], {"planner": [], "overhead": [], "ok": 0, "n": 0})
        r["n"] += 1
        r["ok"] += bool(t[stage + "_success"])
        r["planner"].append(ms)
        if roundtrip is not None:
            r["overhead"].append(roundtrip - ms)
    return rows


def summary(rows):
    out = []
    for name, r in rows.items():
        row = {"planner": name, "solved": r["ok"], "runs": r["n"],
               "planner_ms_median": percentile(r["planner"], 0.5)}
        if r["overhead"]:
            row["overhead_ms_median"] = percentile(r["overhead"], 0.5)
            row["overhead_ms_p99"] = percentile(r["overhead"], 0.99)
            row["overhead_samples"] = len(r["overhead"])  # p99 is the maximum below 100
        out.append(row)
    return out


def main(argv):
    as_json = "--json" in argv
    path = [a for a in argv if a != "--json"][0]
    result = {stage: summary(collect(path, stage)) for stage in ("frontend", "backend")}
    if as_json:
        print(json.dumps(result, indent=1))
        return
    for stage, rows in result.items():
        print(f"| {stage} | solved | planner ms (median) | overhead ms (median) | "
              "overhead ms (p99) |")
        print("|---|---|---|---|---|")
        for r in rows:
            over = (f"{r['overhead_ms_median']:.2f} | {r['overhead_ms_p99']:.2f}"
                    if "overhead_ms_median" in r else "- | -")
            print(f"| {r['planner']} | {r['solved']}/{r['runs']} | "
                  f"{r['planner_ms_median']:.2f} | {over} |")
        print()


if __name__ == "__main__":
    main(sys.argv[1:])
