#!/usr/bin/python3
"""Bayesian tuning of one planner's parameters, as the paper tuned each method (Optuna's TPE).

The study drives `mpbench run` on the map sets of a tuning spec, and reports the best parameters'
success on a held-out spec beside the defaults'. Example (docs/frontends-sampling.md, "Tuning"):

    scripts/tune.py --mpbench build/mpbench --spec docs/tuning/tune-obstacle.json \
        --held-out docs/tuning/heldout-obstacle.json --planner sst \
        --param selection_radius=2:40:log --param pruning_radius=1:20:log --param goal_bias \
        --trials 40 --seed 1 --threads 2 --out /tmp/sst-study.json

A study may tune a front-end and the back-end it is judged with in one joint space, the
back-end's parameters prefixed by its name (docs/tuning.md, "Several planners"):

    scripts/tune.py --spec SPEC --planner rrtstar --stage gcopter \
        --param range=0.1:6:log --param gcopter.rho=1:10000:log --trials 30

The core (everything above `main`) is meant to be reused by `mpbench tune` (issue 15):
  - `search_space(specs, requests)`: tunable parameters from the planner's ParamSpecs (the JSON of
    `mpbench frontend --params NAME` / `GET /api/planners`), ranges narrowed by the request;
    `joint_space` over a front-end's and a back-end's, names prefixed by planner;
  - `suggest(trial, space)`: one parameter set from an Optuna trial;
  - `score_lines(lines, planner, stage)` and `objective(score, budget_ms)`: success rate first,
    then compute time, folded into one number that no time saving can lift above one more success;
  - `trial_spec(base, planner, params, stage)`: the experiment a parameter set is judged on;
  - `run_study(evaluate, space, defaults, trials, seed)`: TPE with a fixed seed, the defaults
    enqueued as trial 0 so the study starts from them and can only report an improvement.
`--serve` is the server's tuning child (docs/tuning.md, "Studies in the server"): the same TPE
study over JSON lines on stdin/stdout, where the server judges each parameter set (`serve`).
Runs are deterministic for a seed when the spec budgets iterations (`budget_iters`); with the
paper's wall-clock budget the objective carries the machine's load as noise.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field

# ---------------------------------------------------------------------------------------------
# Core


@dataclass
class Param:
    """One tunable parameter: a float or integer range, or a set of choices."""

    name: str
    low: float = 0.0
    high: float = 0.0
    integer: bool = False
    log: bool = False
    choices: list = field(default_factory=list)
    default: object = None


def parse_request(text):
    """'name', 'name=lo:hi', 'name=lo:hi:log' or 'name=a|b|c' -> (name, overrides dict)."""
    name, _, rest = text.partition("=")
    name = name.strip()
    if not name:
        raise ValueError(f"parameter request '{text}' has no name")
    if not rest:
        return name, {}
    parts = rest.split(":")
    try:
        numbers = [float(x) for x in parts[:2]]
    except ValueError:
        numbers = None
    if "|" in rest or numbers is None:
        return name, {"choices": rest.split("|")}
    if len(parts) not in (2, 3) or (len(parts) == 3 and parts[2] != "log"):
        raise ValueError(f"parameter request '{text}': expected name=lo:hi or name=lo:hi:log")
    low, high = numbers
    if not low < high:
        raise ValueError(f"parameter request '{text}': low must be below high")
    return name, {"low": low, "high": high, "log": len(parts) == 3}


def search_space(specs, requests):
    """The requested parameters, checked against the planner's ParamSpecs; a range may only
    narrow the declared one, so every suggestion is a value the planner accepts."""
    by_name = {s["name"]: s for s in specs}
    space = []
    for text in requests:
        name, over = parse_request(text)
        if name not in by_name:
            known = ", ".join(sorted(by_name))
            raise ValueError(f"unknown parameter '{name}' (known: {known})")
        s = by_name[name]
        if "choices" in s:
            choices = over.get("choices", s["choices"])
            bad = [c for c in choices if c not in s["choices"]]
            if bad:
                raise ValueError(f"'{name}': unknown choice(s) {bad} (known: {s['choices']})")
            space.append(Param(name, choices=choices, default=s["default"]))
            continue
        if "choices" in over:
            raise ValueError(f"'{name}' is numeric; give a range lo:hi")
        low, high = over.get("low", s["min"]), over.get("high", s["max"])
        if low < s["min"] or high > s["max"]:
            raise ValueError(f"'{name}': range [{low}, {high}] leaves [{s['min']}, {s['max']}]")
        log = over.get("log", False)
        if log and low <= 0:
            raise ValueError(f"'{name}': a log range needs low > 0")
        space.append(Param(name, low, high, bool(s["integer"]), log, default=s["default"]))
    return space


def split_name(name, frontend, backend):
    """A tuned name -> (planner, its parameter, is the back-end's). 'range' is the front-end's;
    'PLANNER.range' names one of the study's pair (the back-end only when it is judged)."""
    planner, dot, param = name.partition(".")
    if not dot:
        return frontend, name, False
    if planner == frontend:
        return frontend, param, False
    if backend and planner == backend:
        return backend, param, True
    pair = f"front-end '{frontend}'" + (f", back-end '{backend}'" if backend else "")
    raise ValueError(f"'{name}': '{planner}' is not a planner of this study ({pair}); tuning a "
                     "back-end's parameters needs it as --stage")


def joint_space(specs_of, requests, frontend, backend=None):
    """One search space over the parameters of a front-end and (optionally) the judged back-end:
    `specs_of(planner)` gives a planner's ParamSpecs; a request 'gcopter.rho=1:1e4:log' tunes
    the back-end's, 'range' (or 'rrtstar.range') the front-end's. Names stay as requested."""
    space, seen = [], {}
    for text in requests:
        name = text.partition("=")[0].strip()
        planner, param, _ = split_name(name, frontend, backend)
        if (planner, param) in seen:
            raise ValueError(f"'{name}': {planner}'s '{param}' is already tuned as "
                             f"'{seen[(planner, param)]}'")
        seen[(planner, param)] = name
        rest = text[len(text.partition("=")[0]):]
        try:
            [p] = search_space(specs_of(planner), [param + rest])
        except ValueError as e:
            raise ValueError(f"'{name}' ({planner}): {e}") from None
        p.name = name
        space.append(p)
    return space


def suggest(trial, space):
    """One parameter set for an Optuna trial (integers as int, choices as strings)."""
    params = {}
    for p in space:
        if p.choices:
            params[p.name] = trial.suggest_categorical(p.name, p.choices)
        elif p.integer:
            params[p.name] = trial.suggest_int(p.name, int(math.ceil(p.low)),
                                               int(math.floor(p.high)), log=p.log)
        else:
            params[p.name] = trial.suggest_float(p.name, p.low, p.high, log=p.log)
    return params


def defaults_of(space):
    """The planner's defaults for the tuned parameters, clipped into the tuned ranges."""
    out = {}
    for p in space:
        if p.choices:
            out[p.name] = p.default if p.default in p.choices else p.choices[0]
        else:
            v = min(max(p.default, p.low), p.high)
            out[p.name] = int(round(v)) if p.integer else float(v)
    return out


@dataclass
class Score:
    trials: int = 0
    successes: int = 0
    mean_ms: float = 0.0  # mean compute time of the judged stage(s) over all trials

    @property
    def rate(self):
        return self.successes / self.trials if self.trials else 0.0


def score_lines(lines, planner, stage):
    """Success and time of `planner`'s trials. stage 'frontend': front-end success and time
    (one line per task: the first back-end's); otherwise the back-end named `stage`: total
    success (collision-free, within limits) and front-end + corridor + back-end time."""
    s = Score()
    total_ms = 0.0
    for line in lines:
        if line.get("frontend") != planner:
            continue
        if stage == "frontend":
            if line.get("backend_index", 0) != 0:
                continue
            ok = bool(line.get("frontend_success"))
            ms = line.get("frontend_ms") or 0.0
        else:
            if line.get("backend") != stage:
                continue
            ok = bool(line.get("success"))
            ms = sum(line.get(k) or 0.0 for k in ("frontend_ms", "corridor_ms", "backend_ms"))
        s.trials += 1
        s.successes += ok
        total_ms += ms
    s.mean_ms = total_ms / s.trials if s.trials else 0.0
    return s


def objective(score, budget_ms):
    """Success rate, then time: rate + (1 - t / t_ref) / (n + 1). The time term lies in [0, 1/(n+1)),
    below the 1/n one more success adds, so the order is lexicographic."""
    if score.trials == 0:
        return 0.0
    t = min(max(score.mean_ms, 0.0), budget_ms)
    return score.rate + (1.0 - t / budget_ms) / (score.trials + 1)


def trial_spec(base, planner, params, stage):
    """The base spec with only `planner` as front-end, the back-end judged (stage 'frontend':
    GCOPTER, the cheapest; the simulator off: it decides nothing) and each tuned value given to
    its planner (`split_name`: 'gcopter.rho' is the back-end's rho)."""
    spec = json.loads(json.dumps(base))
    backend = None if stage == "frontend" else stage
    spec["frontends"] = [planner]
    spec["backends"] = [backend or "gcopter"]
    if not backend:
        spec.pop("backend_params", None)
    for name, value in params.items():
        owner, param, of_backend = split_name(name, planner, backend)
        group = spec.setdefault("backend_params" if of_backend else "frontend_params", {})
        group[owner] = {**group.get(owner, {}), param: value}
    spec.setdefault("frontend_params", {}).setdefault(planner, {})
    spec["simulate"] = False
    return spec


def run_study(evaluate, space, defaults, trials, seed, storage=None, name=None):
    """TPE with a fixed seed; trial 0 evaluates the defaults. `evaluate(params) -> (value, info)`
    (info is stored as user attributes). Returns the Optuna study."""
    import optuna  # Debian: python3-optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    sampler = optuna.samplers.TPESampler(seed=seed, n_startup_trials=min(10, max(1, trials // 4)))
    study = optuna.create_study(direction="maximize", sampler=sampler, storage=storage,
                                study_name=name, load_if_exists=bool(storage))
    study.enqueue_trial(defaults)

    def wrapped(trial):
        params = suggest(trial, space)
        value, info = evaluate(params)
        for k, v in info.items():
            trial.set_user_attr(k, v)
        return value

    study.optimize(wrapped, n_trials=trials)
    return study


def param_from_json(entry):
    """A Param from the server's space entry: {name, low, high, integer, log} or {name, choices}."""
    if "choices" in entry:
        return Param(entry["name"], choices=list(entry["choices"]))
    return Param(entry["name"], float(entry["low"]), float(entry["high"]),
                 bool(entry.get("integer")), bool(entry.get("log")))


def distributions_of(space):
    """Optuna distributions of the space, as `suggest` draws them."""
    from optuna.distributions import (CategoricalDistribution, FloatDistribution,
                                      IntDistribution)
    out = {}
    for p in space:
        if p.choices:
            out[p.name] = CategoricalDistribution(p.choices)
        elif p.integer:
            out[p.name] = IntDistribution(int(math.ceil(p.low)), int(math.floor(p.high)), log=p.log)
        else:
            out[p.name] = FloatDistribution(p.low, p.high, log=p.log)
    return out


def typed(space, params):
    """Parameter values as the distributions hold them (integers as int)."""
    kinds = {p.name: p for p in space}
    return {k: (int(round(v)) if kinds[k].integer and not kinds[k].choices else v)
            for k, v in params.items() if k in kinds}


def importances(trials, space):
    """Each parameter's share of the objective's variance, summing to 1: Optuna's fANOVA
    (`fanova_importances`) when scikit-learn is installed (scripts/setup.sh installs Debian's
    python3-sklearn), else the one-way ANOVA share (`anova_importances`). Pairs `(params, value)`
    in; {} while fewer than 3 trials, all 0 when the objective never varied."""
    return (fanova_importances if importance_method() == "fanova" else anova_importances)(
        trials, space)


def importance_method():
    """'fanova' when Optuna's FanovaImportanceEvaluator can run (it needs scikit-learn)."""
    try:
        import sklearn.ensemble  # noqa: F401  (Debian: python3-sklearn)
        return "fanova"
    except ImportError:
        return "anova"


def fanova_importances(trials, space, seed=0):
    """Optuna's FanovaImportanceEvaluator (a random forest fitted to the trials, its variance
    decomposed into each parameter's main effect; seeded, so a study's importances are
    reproducible) over the given trials."""
    if len(trials) < 3:
        return {}
    import optuna
    from optuna.importance import FanovaImportanceEvaluator, get_param_importances

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    dists = distributions_of(space)
    study = optuna.create_study(direction="maximize")
    for params, value in trials:
        study.add_trial(optuna.trial.create_trial(params=typed(space, params), distributions=dists,
                                                  value=value))
    try:
        shares = get_param_importances(study, evaluator=FanovaImportanceEvaluator(seed=seed))
    except RuntimeError:  # "zero total variance in all trees": the objective never varied
        return {p.name: 0.0 for p in space}
    return {p.name: round(float(shares.get(p.name, 0.0)), 6) for p in space}


def anova_importances(trials, space, bins=4):
    """Each parameter's share of the objective's variance: a one-way ANOVA (eta squared) of the
    objective over the parameter's choices, or over `bins` equal-count bins of its sorted values;
    the shares are normalised to sum to 1. This is the first-order term fANOVA estimates, taken
    from the trials directly instead of a random-forest surrogate: the fallback where
    scikit-learn is missing. Pairs `(params, value)` in; {} while fewer than 3 trials or no
    variance."""
    values = [v for _, v in trials]
    n = len(values)
    if n < 3:
        return {}
    mean = sum(values) / n
    total = sum((v - mean) ** 2 for v in values)
    if total <= 0:
        return {p.name: 0.0 for p in space}
    raw = {}
    for p in space:
        pairs = [(params[p.name], v) for params, v in trials if p.name in params]
        groups = {}
        if p.choices:
            for x, v in pairs:
                groups.setdefault(x, []).append(v)
        else:
            pairs.sort(key=lambda xv: xv[0])
            k = max(2, min(bins, len(pairs) // 2))
            for i, (_, v) in enumerate(pairs):
                groups.setdefault(i * k // len(pairs), []).append(v)
        between = sum(len(g) * (sum(g) / len(g) - mean) ** 2 for g in groups.values())
        raw[p.name] = between / total
    norm = sum(raw.values())
    return {k: round(v / norm, 6) if norm > 0 else 0.0 for k, v in raw.items()}


# ---------------------------------------------------------------------------------------------
# Driving mpbench


# Extra arguments of every mpbench call: ["--planners", FILE] for external planners.
MPBENCH_ARGS = []


def planner_specs(mpbench, planner):
    out = subprocess.run([mpbench, "frontend", "--params", planner, *MPBENCH_ARGS], check=True,
                         capture_output=True, text=True)
    return json.loads(out.stdout)


def run_mpbench(mpbench, spec, threads, keep=None):
    """Runs the spec; returns its result lines. `keep`: a path to copy the lines to."""
    with tempfile.TemporaryDirectory(prefix="mpbench-tune-") as tmp:
        spec_path = os.path.join(tmp, "spec.json")
        out_path = keep or os.path.join(tmp, "results.jsonl")
        with open(spec_path, "w") as f:
            json.dump(spec, f)
        subprocess.run([mpbench, "run", spec_path, "--out", out_path, "--threads", str(threads),
                        "--quiet", *MPBENCH_ARGS], check=True)
        with open(out_path) as f:
            return [json.loads(line) for line in f if line.strip()]


def budget_of(spec):
    return float(spec.get("budget_ms", 200.0))


def evaluate_on(mpbench, base, planner, stage, threads):
    budget = budget_of(base)

    def evaluate(params):
        lines = run_mpbench(mpbench, trial_spec(base, planner, params, stage), threads)
        s = score_lines(lines, planner, stage)
        return objective(s, budget), {"trials": s.trials, "successes": s.successes,
                                      "mean_ms": round(s.mean_ms, 3)}

    return evaluate


def wilson(successes, n, z=1.96):
    if n == 0:
        return (0.0, 0.0)
    p = successes / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (max(0.0, c - h), min(1.0, c + h))


def load_json(path):
    with open(path) as f:
        return json.load(f)


# ---------------------------------------------------------------------------------------------
# The server's tuning child


def serve(inp, out):
    """Ask/tell over JSON lines (docs/tuning.md). In: {"setup": {space, seed, n_trials, start,
    done: [{number, params, value}], pending: [{number, params}]}}, then one {"tell": {number,
    trials, successes, cost, cost_ref}} per ask. Out: {"ask": {number, params}}, {"told":
    {number, value, importances, importance_method}}, and last {"best": {number, params,
    value}}; {"error": text}
    on failure. `done` and `pending` resume a study after a server restart."""

    def send(message):
        out.write(json.dumps(message) + "\n")
        out.flush()

    def receive():
        line = inp.readline()
        if not line:
            raise EOFError("the server closed the pipe")
        return json.loads(line)

    try:
        import optuna  # Debian: python3-optuna
    except ImportError as e:
        send({"error": f"python3-optuna is not installed ({e})"})
        return 1
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    setup = receive()["setup"]
    space = [param_from_json(e) for e in setup["space"]]
    dists = distributions_of(space)
    n = int(setup["n_trials"])
    sampler = optuna.samplers.TPESampler(seed=int(setup["seed"]),
                                         n_startup_trials=min(10, max(1, n // 4)))
    study = optuna.create_study(direction="maximize", sampler=sampler)
    for t in setup.get("done", []):
        study.add_trial(optuna.trial.create_trial(params=typed(space, t["params"]),
                                                  distributions=dists, value=t["value"]))
    if not setup.get("done") and not setup.get("pending"):
        study.enqueue_trial(typed(space, setup["start"]))
    for t in setup.get("pending", []):
        study.enqueue_trial(typed(space, t["params"]))
    method = importance_method()
    while len(study.trials) < n:
        trial = study.ask(dists)
        send({"ask": {"number": trial.number, "params": trial.params}})
        tell = receive()["tell"]
        ref = float(tell["cost_ref"])
        cost = tell.get("cost")
        score = Score(int(tell["trials"]), int(tell["successes"]),
                      ref if cost is None else float(cost))
        value = objective(score, ref)
        study.tell(trial, value)
        done = [(t.params, t.value) for t in study.trials if t.value is not None]
        send({"told": {"number": trial.number, "value": value,
                       "importances": importances(done, space), "importance_method": method}})
    best = study.best_trial
    send({"best": {"number": best.number, "params": best.params, "value": best.value}})
    return 0


def main(argv=None):
    if (argv if argv is not None else sys.argv[1:]) == ["--serve"]:
        try:
            return serve(sys.stdin, sys.stdout)
        except (EOFError, BrokenPipeError):
            return 0  # the server stopped the study (cancel, delete, shutdown)
        except Exception as e:  # the server shows this as the study's error
            try:
                sys.stdout.write(json.dumps({"error": f"{type(e).__name__}: {e}"}) + "\n")
                sys.stdout.flush()
            except BrokenPipeError:
                pass
            return 1
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mpbench", default="build/mpbench")
    ap.add_argument("--spec", required=True, help="tuning experiment spec (its map sets)")
    ap.add_argument("--held-out", help="spec of held-out maps: tuned vs default success")
    ap.add_argument("--planner", required=True, help="front-end to tune")
    ap.add_argument("--param", action="append", required=True,
                    help="name | name=lo:hi | name=lo:hi:log | name=a|b (repeatable); the "
                    "back-end's of --stage prefixed by it: gcopter.rho=1:1e4:log")
    ap.add_argument("--stage", default="frontend",
                    help="'frontend' (front-end success) or a back-end name (total success)")
    ap.add_argument("--fixed", default="{}", help="JSON object of parameters held fixed")
    ap.add_argument("--trials", type=int, default=30)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--storage", help="Optuna storage URL, e.g. sqlite:///study.db")
    ap.add_argument("--out", help="write the study (trials, best, held-out) as JSON here")
    ap.add_argument("--planners", help="planners file of external planners (docs/planners.md)")
    args = ap.parse_args(argv)
    if args.planners:
        MPBENCH_ARGS[:] = ["--planners", args.planners]

    backend = None if args.stage == "frontend" else args.stage
    space = joint_space(lambda name: planner_specs(args.mpbench, name), args.param, args.planner,
                        backend)
    fixed = json.loads(args.fixed)
    base = load_json(args.spec)
    base.setdefault("frontend_params", {})[args.planner] = {
        **base.get("frontend_params", {}).get(args.planner, {}), **fixed}
    evaluate = evaluate_on(args.mpbench, base, args.planner, args.stage, args.threads)

    def logged(params):
        value, info = evaluate(params)
        print(f"  {json.dumps(params)} -> {info['successes']}/{info['trials']}, "
              f"{info['mean_ms']} ms, objective {value:.4f}", flush=True)
        return value, info

    defaults = defaults_of(space)
    study = run_study(logged, space, defaults, args.trials, args.seed, args.storage,
                      f"{args.planner}-{args.stage}-{args.seed}")
    best = study.best_trial
    report = {
        "planner": args.planner, "stage": args.stage, "seed": args.seed, "spec": args.spec,
        "params": args.param, "fixed": fixed, "defaults": defaults,
        "best": {"params": best.params, "value": best.value, **best.user_attrs},
        "trials": [{"number": t.number, "params": t.params, "value": t.value, **t.user_attrs}
                   for t in study.trials],
    }
    finished = [(t.params, t.value) for t in study.trials if t.value is not None]
    report["importances"] = importances(finished, space)
    report["importance_method"] = importance_method()
    print(f"best: {json.dumps(best.params)} ({best.user_attrs})")
    print(f"importances ({report['importance_method']}): {json.dumps(report['importances'])}")
    if args.held_out:
        held = load_json(args.held_out)
        held.setdefault("frontend_params", {})[args.planner] = {
            **held.get("frontend_params", {}).get(args.planner, {}), **fixed}
        report["held_out"] = {"spec": args.held_out}
        for label, params in (("defaults", defaults), ("tuned", best.params)):
            lines = run_mpbench(args.mpbench, trial_spec(held, args.planner, params, args.stage),
                                args.threads)
            s = score_lines(lines, args.planner, args.stage)
            lo, hi = wilson(s.successes, s.trials)
            report["held_out"][label] = {"params": params, "trials": s.trials,
                                         "successes": s.successes, "mean_ms": s.mean_ms,
                                         "wilson95": [lo, hi]}
            print(f"held-out {label}: {s.successes}/{s.trials} = {100 * s.rate:.1f}% "
                  f"[{100 * lo:.1f}, {100 * hi:.1f}], {s.mean_ms:.1f} ms")
    if args.out:
        with open(args.out, "w") as f:
            json.dump(report, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
