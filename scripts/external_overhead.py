#!/usr/bin/python3
"""Protocol overhead of external planners from a result file: per front-end, the median and p99
of frontend_roundtrip_ms - frontend_ms (the wall time the protocol adds to the planner's own
time) and the median planner time (docs/benchmarks.md, "External planner protocol overhead").

    build/mpbench run docs/external/overhead.json --planners examples/planners.json \
        --out /tmp/overhead.jsonl && scripts/external_overhead.py /tmp/overhead.jsonl
"""
import json
import sys


def percentile(values, q):
    values = sorted(values)
    if not values:
        return float("nan")
    k = min(len(values) - 1, max(0, round(q * (len(values) - 1))))
    return values[k]


def main(path):
    rows = {}
    for line in open(path):
        t = json.loads(line)
        r = rows.setdefault(t["frontend"], {"planner": [], "overhead": [], "ok": 0, "n": 0})
        r["n"] += 1
        r["ok"] += bool(t["frontend_success"])
        if t["frontend_ms"] is not None:
            r["planner"].append(t["frontend_ms"])
        if t["frontend_roundtrip_ms"] is not None and t["frontend_ms"] is not None:
            r["overhead"].append(t["frontend_roundtrip_ms"] - t["frontend_ms"])
    print("| front-end | solved | planner ms (median) | overhead ms (median) | overhead ms (p99) |")
    print("|---|---|---|---|---|")
    for name, r in rows.items():
        over = (f"{percentile(r['overhead'], 0.5):.2f} | {percentile(r['overhead'], 0.99):.2f}"
                if r["overhead"] else "- | -")
        print(f"| {name} | {r['ok']}/{r['n']} | {percentile(r['planner'], 0.5):.1f} | {over} |")


if __name__ == "__main__":
    main(sys.argv[1])
