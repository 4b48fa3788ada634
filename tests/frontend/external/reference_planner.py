#!/usr/bin/env python3
"""A reference planner for the protocol tests (docs/planners.md, protocol 1).

It checks every message mpbench sends against the protocol and answers "invalid_input" with
the reason when one is wrong, so a conformance test fails with a message. The request's "mode"
parameter makes it misbehave on purpose: crash, hang, garbage, through (a straight line, even
through obstacles), wrong_id; "ok" answers the straight line start-goal and reports in
"expansions" how many map messages this process has received (a map is sent once per map).
"""
import json
import sys
import time

maps_received = 0
the_map = None


def send(obj):
    sys.stdout.write(json.dumps(obj) + "\n")
    sys.stdout.flush()


def point(v):
    return isinstance(v, list) and len(v) == 3 and all(isinstance(x, (int, float)) for x in v)


def check_plan(msg):
    for key in ("id", "map_id", "start", "goal", "goal_threshold", "budget", "seed", "limits",
                "params"):
        if key not in msg:
            return "plan without '%s'" % key
    if the_map is None or msg["map_id"] != the_map["map_id"]:
        return "plan for a map that was not sent"
    if not point(msg["start"]) or not point(msg["goal"]):
        return "start/goal are not points"
    if set(msg["budget"]) != {"time_ms", "iterations"}:
        return "budget has keys %s" % sorted(msg["budget"])
    return None


def check_map(msg):
    dims = msg.get("dims")
    runs = msg.get("runs")
    if not (isinstance(dims, list) and len(dims) == 3 and isinstance(runs, list)):
        return "map without dims or runs"
    if sum(runs) != dims[0] * dims[1] * dims[2]:
        return "runs cover %d cells, dims %s" % (sum(runs), dims)
    if not point(msg.get("origin")) or not msg.get("resolution", 0) > 0:
        return "map without origin or resolution"
    return None


for line in sys.stdin:
    msg = json.loads(line)
    kind = msg.get("type")
    if kind == "hello":
        if msg.get("protocol") != 1 or msg.get("kind") != "frontend":
            send({"type": "hello", "protocol": -1})
        else:
            send({"type": "hello", "protocol": 1, "name": "reference"})
    elif kind == "map":
        maps_received += 1
        bad = check_map(msg)
        the_map = None if bad else msg
        send({"type": "map_ok", "map_id": msg.get("map_id")})
    elif kind == "plan":
        mode = msg.get("params", {}).get("mode", "ok")
        answer = {"type": "result", "id": msg.get("id"), "time_ms": 0.5, "expansions": maps_received}
        bad = check_plan(msg)
        if bad:
            answer.update(status="invalid_input", reason=bad)
        elif mode == "crash":
            sys.exit(3)
        elif mode == "hang":
            while True:
                time.sleep(3600)
        elif mode == "garbage":
            sys.stdout.write("this is not json\n")
            sys.stdout.flush()
            continue
        elif mode == "wrong_id":
            answer.update(id=msg["id"] + 7, status="solved", path=[msg["start"], msg["goal"]])
        else:  # ok, through: the straight line, which mpbench checks against the map
            answer.update(status="solved", path=[msg["start"], msg["goal"]])
        send(answer)
