#!/usr/bin/env python3
"""A reference back-end for the protocol tests (docs/planners.md, protocol 1, kind "backend").

It checks every message mpbench sends against the protocol and answers "invalid_input" with the
reason when one is wrong, so a conformance test fails with a message. Its trajectory is, per
segment of the front-end's path, the rest-to-rest quintic p0 + (p1 - p0) (10 u^3 - 15 u^4 + 6 u^5),
u = s / T, with T the shortest duration that keeps the peak speed (1.875 L / T) within v_max and
the peak acceleration (5.7735 L / T^2) within a_max. "iterations" reports how many map messages
this process has received (a map is sent once per map). The request's "mode" parameter makes it
misbehave on purpose: crash, hang, garbage, wrong_id, malformed (a trajectory that is not the
protocol's), jump (pieces that do not join), offstart (begins away from the start).
"""
import json
import math
import sys
import time

maps_received = 0
the_map = None
hello = None


def send(obj):
    sys.stdout.write(json.dumps(obj) + "\n")
    sys.stdout.flush()


def point(v):
    return isinstance(v, list) and len(v) == 3 and all(isinstance(x, (int, float)) for x in v)


def check_optimize(msg):
    for key in ("id", "map_id", "start", "goal", "path", "frontend", "corridor", "budget", "seed",
                "limits", "params"):
        if key not in msg:
            return "optimize without '%s'" % key
    if the_map is None or msg["map_id"] != the_map["map_id"]:
        return "optimize for a map that was not sent"
    if not point(msg["start"]) or not point(msg["goal"]):
        return "start/goal are not points"
    path = msg["path"]
    if not isinstance(path, list) or len(path) < 2 or not all(point(p) for p in path):
        return "path is not a list of points"
    if path[0] != msg["start"]:
        return "the path does not begin at the start"
    if set(msg["frontend"]) != {"time_ms", "duration_s", "states"}:
        return "frontend has keys %s" % sorted(msg["frontend"])
    if set(msg["budget"]) != {"time_ms"}:
        return "budget has keys %s" % sorted(msg["budget"])
    corridor = msg["corridor"]
    wants = msg["params"].get("wants_corridor", 1) == 1
    if not wants and corridor is not None:
        return "a corridor although the planners file does not ask for one"
    if wants:
        if not isinstance(corridor, dict) or not corridor.get("polytopes"):
            return "no corridor although the planners file asks for one"
        for poly in corridor["polytopes"]:
            if len(poly["A"]) != len(poly["b"]) or not all(len(row) == 3 for row in poly["A"]):
                return "a polytope is not {A: m x 3, b: m}"
        # Every path point lies in some polytope (A x <= b).
        for p in corridor["path"]:
            if not any(all(sum(a * x for a, x in zip(row, p)) <= b + 1e-6
                           for row, b in zip(poly["A"], poly["b"]))
                       for poly in corridor["polytopes"]):
                return "a corridor path point lies in no polytope"
    for key in ("v_max", "a_max"):
        if not msg["limits"].get(key, 0) > 0:
            return "limits without %s" % key
    return None


def check_map(msg):
    dims = msg.get("dims")
    runs = msg.get("runs")
    if not (isinstance(dims, list) and len(dims) == 3 and isinstance(runs, list)):
        return "map without dims or runs"
    if sum(runs) != dims[0] * dims[1] * dims[2]:
        return "runs cover %d cells, dims %s" % (sum(runs), dims)
    return None


def quintic_pieces(path, v_max, a_max):
    pieces = []
    for p0, p1 in zip(path, path[1:]):
        d = [b - a for a, b in zip(p0, p1)]
        length = math.sqrt(sum(x * x for x in d))
        if length == 0:
            continue
        T = max(1.875 * length / v_max, math.sqrt(5.7735 * length / a_max))
        # p0 + d (10 u^3 - 15 u^4 + 6 u^5) in powers of s = u T.
        rows = [[a, 0.0, 0.0, 10 * x / T ** 3, -15 * x / T ** 4, 6 * x / T ** 5]
                for a, x in zip(p0, d)]
        pieces.append({"duration": T, "coefficients": rows})
    return pieces


for line in sys.stdin:
    msg = json.loads(line)
    kind = msg.get("type")
    if kind == "hello":
        hello = msg
        if msg.get("protocol") != 1 or msg.get("kind") != "backend":
            send({"type": "hello", "protocol": -1})
        else:
            send({"type": "hello", "protocol": 1, "name": "reference_backend"})
    elif kind == "map":
        maps_received += 1
        bad = check_map(msg)
        the_map = None if bad else msg
        send({"type": "map_ok", "map_id": msg.get("map_id")})
    elif kind == "optimize":
        mode = msg.get("params", {}).get("mode", "ok")
        answer = {"type": "result", "id": msg.get("id"), "time_ms": 0.25,
                  "iterations": maps_received, "cost": 1.5}
        bad = check_optimize(msg)
        if bad:
            answer.update(status="invalid_input", reason=bad)
            send(answer)
            continue
        limits = msg["limits"]
        pieces = quintic_pieces(msg["path"], limits["v_max"], limits["a_max"])
        if mode == "crash":
            sys.exit(3)
        elif mode == "hang":
            while True:
                time.sleep(3600)
        elif mode == "garbage":
            sys.stdout.write("this is not json\n")
            sys.stdout.flush()
            continue
        elif mode == "wrong_id":
            answer.update(id=msg["id"] + 7)
        elif mode == "malformed":
            pieces = [{"duration": 1.0, "coefficients": "not rows"}]
        elif mode == "jump":
            pieces[-1]["coefficients"][0][0] += 0.5
        elif mode == "offstart":
            for piece in pieces:
                piece["coefficients"][2][0] += 0.3
        answer.update(status="solved", trajectory={"pieces": pieces})
        send(answer)
