#!/usr/bin/env python3
"""An external mpbench front-end in Python: RRT with goal bias and path shortcutting.

It speaks the mpbench planner protocol 1 (docs/planners.md): one JSON object per line on stdin,
one answer per line on stdout. Segments are checked by an exact voxel traversal (Amanatides and
Woo), as mpbench checks the answer, so a returned path never crosses an occupied cell. Only the
standard library is used.
"""
import json
import math
import random
import sys
import time


class Grid:
    def __init__(self, msg):
        self.id = msg["map_id"]
        self.origin = msg["origin"]
        self.res = msg["resolution"]
        self.dims = msg["dims"]
        cells = bytearray()
        occupied = False  # runs alternate free, occupied, free, ...
        for run in msg["runs"]:
            cells += (b"\x01" if occupied else b"\x00") * run
            occupied = not occupied
        self.cells = cells
        self.upper = [o + d * self.res for o, d in zip(self.origin, self.dims)]

    def cell(self, p):
        return [math.floor((p[k] - self.origin[k]) / self.res) for k in range(3)]

    def free_cell(self, c):
        nx, ny, nz = self.dims
        if not (0 <= c[0] < nx and 0 <= c[1] < ny and 0 <= c[2] < nz):
            return False
        return not self.cells[c[0] + nx * (c[1] + ny * c[2])]

    def segment_free(self, a, b):
        """Every cell the segment a-b passes through is free; at a tie (the segment crosses an
        edge or a corner) both neighbours are checked, so no diagonal squeezes through."""
        c = self.cell(a)
        end = self.cell(b)
        if not self.free_cell(c):
            return False
        d = [b[k] - a[k] for k in range(3)]
        step, t_max, t_delta = [0] * 3, [math.inf] * 3, [math.inf] * 3
        for k in range(3):
            if d[k] > 0:
                step[k] = 1
                t_max[k] = (self.origin[k] + (c[k] + 1) * self.res - a[k]) / d[k]
                t_delta[k] = self.res / d[k]
            elif d[k] < 0:
                step[k] = -1
                t_max[k] = (self.origin[k] + c[k] * self.res - a[k]) / d[k]
                t_delta[k] = -self.res / d[k]
        for _ in range(sum(abs(end[k] - c[k]) for k in range(3)) + 3):
            if c == end:
                return True
            t = min(t_max)
            if t > 1.0:
                return True
            axes = [k for k in range(3) if t_max[k] - t <= 1e-12]
            for k in axes:  # the cells beside a crossed edge or corner
                side = list(c)
                side[k] += step[k]
                if not self.free_cell(side):
                    return False
            for k in axes:
                c[k] += step[k]
                t_max[k] += t_delta[k]
            if not self.free_cell(c):
                return False
        return c == end


def plan(grid, req):
    started = time.perf_counter()
    params = req["params"]
    step = params.get("range", 1.0)
    goal_bias = params.get("goal_bias", 0.1)
    budget = req["budget"]
    start, goal = req["start"], req["goal"]
    rng = random.Random(req["seed"])
    answer = {"type": "result", "id": req["id"], "path": []}

    def elapsed_ms():
        return (time.perf_counter() - started) * 1000.0

    def out_of_budget(samples):
        if budget["iterations"] is not None:
            return samples >= budget["iterations"]
        return elapsed_ms() > budget["time_ms"]

    nodes, parents = [start], [-1]
    samples, reached = 0, -1
    while reached < 0 and not out_of_budget(samples):
        samples += 1
        if rng.random() < goal_bias:
            q = goal
        else:
            q = [rng.uniform(grid.origin[k], grid.upper[k]) for k in range(3)]
        near = min(range(len(nodes)), key=lambda i: math.dist(nodes[i], q))
        d = math.dist(nodes[near], q)
        if d > step:
            q = [nodes[near][k] + (q[k] - nodes[near][k]) * step / d for k in range(3)]
        if not grid.segment_free(nodes[near], q):
            continue
        nodes.append(q)
        parents.append(near)
        if math.dist(q, goal) <= step and grid.segment_free(q, goal):
            nodes.append(goal)
            parents.append(len(nodes) - 2)
            reached = len(nodes) - 1
    answer["expansions"] = samples
    if reached < 0:
        answer.update(status="timeout", time_ms=elapsed_ms())
        return answer
    path = []
    i = reached
    while i >= 0:
        path.append(nodes[i])
        i = parents[i]
    path.reverse()
    # Shortcutting: from each point, jump to the farthest later point in sight.
    short, i = [path[0]], 0
    while i < len(path) - 1:
        j = len(path) - 1
        while j > i + 1 and not grid.segment_free(path[i], path[j]):
            j -= 1
        short.append(path[j])
        i = j
    answer.update(status="solved", path=short, time_ms=elapsed_ms())
    return answer


def main():
    grid = None
    for line in sys.stdin:
        msg = json.loads(line)
        kind = msg.get("type")
        if kind == "hello":
            answer = {"type": "hello", "protocol": 1, "name": "python_rrt"}
        elif kind == "map":
            grid = Grid(msg)
            answer = {"type": "map_ok", "map_id": grid.id}
        elif kind == "plan":
            answer = plan(grid, msg)
        else:
            continue  # a message of a later protocol version: not for us
        sys.stdout.write(json.dumps(answer) + "\n")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
