#!/usr/bin/env python3
"""An external mpbench back-end in Python: a trapezoidal-velocity tracker of straight segments.

It speaks the mpbench planner protocol 1 as a back-end (docs/planners.md): one JSON object per
line on stdin, one answer per line on stdout. For each segment of the path it flies a straight
line from rest to rest with a trapezoidal speed profile (accelerate at a, cruise at v, brake at
a; a triangle when the segment is too short to reach v), with v and a the given fractions of the
robot's v_max and a_max. The trajectory is piecewise quadratic: position and velocity are
continuous, acceleration jumps at the switches. It asks for the corridor (planners file:
"corridor": true) only for the corridor's simplified path, which has far fewer corners than a
grid front-end's path and whose segments are collision-free on the inflated map. Only the
standard library is used.
"""
import json
import math
import sys
import time


def send(obj):
    sys.stdout.write(json.dumps(obj) + "\n")
    sys.stdout.flush()


def segment_pieces(p0, p1, v, a):
    """Pieces {"duration", "coefficients"} of the rest-to-rest trapezoid from p0 to p1."""
    d = [b - x for x, b in zip(p0, p1)]
    length = math.sqrt(sum(x * x for x in d))
    if length < 1e-9:
        return []
    u = [x / length for x in d]  # unit direction
    t_acc = v / a
    d_acc = 0.5 * a * t_acc * t_acc
    if 2 * d_acc > length:  # a triangle: the top speed is never reached
        t_acc = math.sqrt(length / a)
        d_acc = 0.5 * length
        v = a * t_acc
    t_cruise = (length - 2 * d_acc) / v
    pieces = []
    # Distance along the segment at the start of each phase, its speed and acceleration there.
    phases = [(t_acc, 0.0, 0.0, a), (t_cruise, d_acc, v, 0.0),
              (t_acc, length - d_acc, v, -a)]
    for duration, s0, v0, acc in phases:
        if duration <= 1e-12:
            continue
        # position(s) = p0 + u (s0 + v0 s + acc s^2 / 2), per axis in powers of s.
        rows = [[p + k * s0, k * v0, 0.5 * k * acc] for p, k in zip(p0, u)]
        pieces.append({"duration": duration, "coefficients": rows})
    return pieces


def corners(path):
    """The path without the points where it goes straight on (the corridor splits long
    segments): the tracker stops at every point it keeps."""
    kept = [path[0]]
    for here, after in zip(path[1:], path[2:]):
        d1 = [b - a for a, b in zip(kept[-1], here)]
        d2 = [b - a for a, b in zip(here, after)]
        cross = [d1[1] * d2[2] - d1[2] * d2[1], d1[2] * d2[0] - d1[0] * d2[2],
                 d1[0] * d2[1] - d1[1] * d2[0]]
        dot = sum(x * y for x, y in zip(d1, d2))
        if math.sqrt(sum(c * c for c in cross)) > 1e-9 * (1 + abs(dot)) or dot <= 0:
            kept.append(here)
    kept.append(path[-1])
    return kept


def optimize(msg):
    started = time.process_time()
    params = msg["params"]
    limits = msg["limits"]
    v = params["speed_fraction"] * limits["v_max"]
    a = params["accel_fraction"] * limits["a_max"]
    corridor = msg.get("corridor")
    path = corridor["path"] if corridor and corridor.get("path") else msg["path"]
    # The corridor's path ends where the front-end's does; begin exactly at the start.
    path = corners([msg["start"]] + path[1:])
    pieces = []
    for p0, p1 in zip(path, path[1:]):
        pieces += segment_pieces(p0, p1, v, a)
    answer = {"type": "result", "id": msg["id"],
              "time_ms": 1000.0 * (time.process_time() - started),
              "iterations": len(path) - 1, "cost": sum(p["duration"] for p in pieces)}
    if not pieces:
        answer.update(status="invalid_input", reason="the path has no length")
    else:
        answer.update(status="solved", trajectory={"pieces": pieces})
    return answer


def main():
    for line in sys.stdin:
        msg = json.loads(line)
        kind = msg.get("type")
        if kind == "hello":
            send({"type": "hello", "protocol": 1, "name": "trapezoid_tracker"})
        elif kind == "map":  # the map is not needed: the corridor's path is free
            send({"type": "map_ok", "map_id": msg["map_id"]})
        elif kind == "optimize":
            send(optimize(msg))
        # other message types are ignored, as the protocol asks


if __name__ == "__main__":
    main()
