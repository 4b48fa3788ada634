#!/usr/bin/python3
"""Tests of scripts/tune.py's core: search spaces from ParamSpecs, the lexicographic objective,
scoring result lines, trial specs, and a seeded TPE study that is reproducible and improves a
deliberately bad start. Run: python3 -m unittest scripts/tune_test.py (ctest: scripts.tune)."""

import json
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tune  # noqa: E402

SPECS = [
    {"name": "range", "default": 1.5, "min": 0.1, "max": 20.0, "integer": False, "help": ""},
    {"name": "max_steps", "default": 40, "min": 1, "max": 1000, "integer": True, "help": ""},
    {"name": "input", "default": "acceleration", "choices": ["acceleration", "jerk"],
     "integer": True, "help": ""},
]


class SearchSpace(unittest.TestCase):
    def test_ranges_default_to_the_declared_ones_and_may_narrow_them(self):
        space = tune.search_space(SPECS, ["range", "max_steps=10:80:log", "input"])
        r, m, i = space
        self.assertEqual((r.low, r.high, r.integer, r.log), (0.1, 20.0, False, False))
        self.assertEqual((m.low, m.high, m.integer, m.log), (10, 80, True, True))
        self.assertEqual(i.choices, ["acceleration", "jerk"])
        self.assertEqual(tune.defaults_of(space),
                         {"range": 1.5, "max_steps": 40, "input": "acceleration"})

    def test_bad_requests_are_refused_with_the_reason(self):
        for bad, words in [("rang", "unknown parameter"), ("range=0:30", "leaves"),
                           ("range=5:1", "below"), ("input=snap", "unknown choice"),
                           ("range=a|b", "numeric"), ("range=0:1:log", "leaves"),
                           ("range=0.1:1:log2", "expected")]:
            with self.assertRaises(ValueError) as e:
                tune.search_space(SPECS, [bad])
            self.assertIn(words.split()[0], str(e.exception), bad)

    def test_defaults_are_clipped_into_a_narrowed_range(self):
        space = tune.search_space(SPECS, ["range=3:6"])
        self.assertEqual(tune.defaults_of(space), {"range": 3.0})


class Objective(unittest.TestCase):
    def test_one_more_success_beats_any_time_saving(self):
        slow_more = tune.objective(tune.Score(100, 51, 199.0), 200.0)
        fast_fewer = tune.objective(tune.Score(100, 50, 0.0), 200.0)
        self.assertGreater(slow_more, fast_fewer)
        self.assertGreater(tune.objective(tune.Score(100, 50, 10.0), 200.0),
                           tune.objective(tune.Score(100, 50, 20.0), 200.0))
        self.assertEqual(tune.objective(tune.Score(), 200.0), 0.0)

    def test_score_lines_counts_front_end_once_per_task_or_a_back_end_pair(self):
        lines = [
            {"frontend": "sst", "backend": "gcopter", "backend_index": 0,
             "frontend_success": True, "frontend_ms": 10, "success": True, "corridor_ms": 1,
             "backend_ms": 2},
            {"frontend": "sst", "backend": "altro", "backend_index": 1,
             "frontend_success": True, "frontend_ms": 10, "success": False, "corridor_ms": 1,
             "backend_ms": 5},
            {"frontend": "sst", "backend": "gcopter", "backend_index": 0,
             "frontend_success": False, "frontend_ms": 30, "success": False,
             "corridor_ms": None, "backend_ms": None},
            {"frontend": "jps", "backend": "gcopter", "backend_index": 0,
             "frontend_success": True, "frontend_ms": 1, "success": True},
        ]
        fe = tune.score_lines(lines, "sst", "frontend")
        self.assertEqual((fe.trials, fe.successes, fe.mean_ms), (2, 1, 20.0))
        al = tune.score_lines(lines, "sst", "altro")
        self.assertEqual((al.trials, al.successes, al.mean_ms), (1, 0, 16.0))

    def test_trial_spec_sets_only_the_tuned_planner_and_keeps_the_maps(self):
        base = {"maps": [{"kind": "maze", "count": 3}], "frontends": ["jps", "sst"],
                "backends": ["gcopter", "altro"], "frontend_params": {"sst": {"goal_bias": 0.2}}}
        spec = tune.trial_spec(base, "sst", {"max_steps": 30}, "altro")
        self.assertEqual(spec["frontends"], ["sst"])
        self.assertEqual(spec["backends"], ["altro"])
        self.assertEqual(spec["frontend_params"]["sst"], {"goal_bias": 0.2, "max_steps": 30})
        self.assertEqual(spec["maps"], base["maps"])
        self.assertFalse(spec["simulate"])
        self.assertEqual(base["frontends"], ["jps", "sst"])  # the base is not modified

    def test_a_joint_space_tunes_a_front_end_and_its_back_end(self):
        backend_specs = [{"name": "rho", "default": 1024.0, "min": 0.0, "max": 1e6,
                          "integer": False, "help": ""}]
        specs_of = {"sst": SPECS, "gcopter": backend_specs}.__getitem__
        space = tune.joint_space(specs_of, ["range=1:6", "gcopter.rho=1:10000:log"], "sst",
                                 "gcopter")
        self.assertEqual([p.name for p in space], ["range", "gcopter.rho"])
        self.assertEqual((space[1].low, space[1].high, space[1].log), (1, 10000, True))
        self.assertEqual(tune.defaults_of(space), {"range": 1.5, "gcopter.rho": 1024.0})
        for bad, words in [(["gcopter.rho"], "not a planner of this study"),  # no back-end
                           (["altro.rho"], "not a planner"), (["gcopter.rhoo"], "unknown parameter"),
                           (["gcopter.rho=-1:5"], "leaves"), (["range", "sst.range"], "already")]:
            with self.assertRaises(ValueError) as e:
                tune.joint_space(specs_of, bad, "sst", "gcopter" if bad != ["gcopter.rho"] else None)
            self.assertIn(words, str(e.exception), bad)

    def test_trial_spec_gives_each_planner_its_own_parameters(self):
        base = {"maps": [], "frontend_params": {"sst": {"goal_bias": 0.2}},
                "backend_params": {"gcopter": {"memory": 8}}}
        spec = tune.trial_spec(base, "sst", {"range": 2.0, "gcopter.rho": 50.0}, "gcopter")
        self.assertEqual(spec["frontend_params"], {"sst": {"goal_bias": 0.2, "range": 2.0}})
        self.assertEqual(spec["backend_params"], {"gcopter": {"memory": 8, "rho": 50.0}})
        self.assertEqual(spec["backends"], ["gcopter"])
        # Judged on the front-end alone, the spec's back-end parameters are dropped.
        self.assertNotIn("backend_params", tune.trial_spec(base, "sst", {"range": 2.0}, "frontend"))

    def test_wilson_interval(self):
        lo, hi = tune.wilson(297, 300)
        self.assertAlmostEqual(lo, 0.9710, places=3)
        self.assertAlmostEqual(hi, 0.9966, places=3)


class Study(unittest.TestCase):
    """A synthetic planner whose success rate peaks at range 6 (and is poor at the default 1.5)."""

    @staticmethod
    def evaluate(params):
        n = 100
        successes = max(0, n - int(round(8 * abs(params["range"] - 6.0))))
        s = tune.Score(n, successes, 100.0)
        return tune.objective(s, 200.0), {"successes": successes, "trials": n}

    def test_a_seeded_study_is_reproducible_and_improves_the_bad_default(self):
        space = tune.search_space(SPECS, ["range"])
        defaults = tune.defaults_of(space)
        a = tune.run_study(self.evaluate, space, defaults, 25, seed=3)
        b = tune.run_study(self.evaluate, space, defaults, 25, seed=3)
        self.assertEqual([t.params for t in a.trials], [t.params for t in b.trials])
        self.assertEqual(a.trials[0].params, defaults)  # trial 0: the defaults
        self.assertGreater(a.best_trial.user_attrs["successes"],
                           a.trials[0].user_attrs["successes"] + 20)
        c = tune.run_study(self.evaluate, space, defaults, 25, seed=4)
        self.assertNotEqual([t.params for t in a.trials], [t.params for t in c.trials])


class Serve(unittest.TestCase):
    """The server's tuning child (`--serve`): ask/tell over JSON lines, as studies_runner.cpp
    speaks it, against the same synthetic planner."""

    SPACE = [{"name": "range", "low": 0.1, "high": 20.0, "integer": False, "log": True}]

    class Pipe:
        """stdin and stdout of the child at once: each tell answers the last ask."""

        def __init__(self, setup):
            self.setup, self.sent, self.messages = setup, False, []

        def write(self, text):
            self.messages.append(json.loads(text))

        def flush(self):
            pass

        def readline(self):
            if not self.sent:
                self.sent = True
                return json.dumps({"setup": self.setup}) + "\n"
            ask = self.messages[-1]["ask"]
            n = 100
            ok = max(0, n - int(round(8 * abs(ask["params"]["range"] - 6.0))))
            return json.dumps({"tell": {"number": ask["number"], "trials": n, "successes": ok,
                                        "cost": 100.0, "cost_ref": 200.0}}) + "\n"

    def serve(self, seed, n=12, done=(), pending=()):
        pipe = self.Pipe({"space": self.SPACE, "seed": seed, "n_trials": n,
                          "start": {"range": 0.1}, "done": list(done), "pending": list(pending)})
        self.assertEqual(tune.serve(pipe, pipe), 0)
        return pipe.messages

    def test_asks_are_reproducible_start_from_the_start_and_improve_it(self):
        a, b = self.serve(3), self.serve(3)
        self.assertEqual(a, b)
        asks = [m["ask"] for m in a if "ask" in m]
        told = [m["told"] for m in a if "told" in m]
        self.assertEqual(len(asks), 12)
        self.assertEqual(asks[0], {"number": 0, "params": {"range": 0.1}})
        best = a[-1]["best"]
        self.assertGreater(best["value"], told[0]["value"] + 0.2)
        self.assertEqual(told[-1]["importances"], {"range": 1.0})
        self.assertNotEqual(self.serve(4), a)

    def test_a_resumed_study_keeps_its_history_and_asks_the_pending_set_again(self):
        first = self.serve(3, n=12)
        asks = [m["ask"] for m in first if "ask" in m]
        values = [m["told"]["value"] for m in first if "told" in m]
        done = [{"number": i, "params": asks[i]["params"], "value": values[i]} for i in range(3)]
        resumed = self.serve(3, n=12, done=done, pending=[{"number": 3, "params": asks[3]["params"]}])
        again = [m["ask"] for m in resumed if "ask" in m]
        self.assertEqual(again[0], asks[3])  # the unfinished one, under its number
        self.assertEqual([a["number"] for a in again], list(range(3, 12)))


class Importances(unittest.TestCase):
    """A hand-made study where one parameter dominates: the objective is a's square plus a small
    ripple in b; c (a choice) does nothing."""

    SPACE = [tune.Param("a", 0, 1), tune.Param("b", 0, 1), tune.Param("c", choices=["x", "y"])]
    TRIALS = [({"a": i / 20, "b": (i * 7 % 20) / 20, "c": "xy"[i % 2]},
               (i / 20) ** 2 + 0.01 * ((i * 7 % 20) / 20)) for i in range(20)]

    def check(self, estimator, ratio):
        imp = estimator(self.TRIALS, self.SPACE)
        self.assertEqual(set(imp), {"a", "b", "c"})
        self.assertAlmostEqual(sum(imp.values()), 1.0, places=5)
        self.assertGreater(imp["a"], 0.8)
        self.assertGreater(imp["a"], ratio * max(imp["b"], imp["c"]))
        self.assertEqual(estimator(self.TRIALS[:2], self.SPACE), {})
        flat = [(p, 1.0) for p, _ in self.TRIALS]
        self.assertEqual(estimator(flat, self.SPACE), {"a": 0.0, "b": 0.0, "c": 0.0})
        return imp

    def test_fanova_is_the_estimator_where_setup_installed_sklearn(self):
        self.assertEqual(tune.importance_method(), "fanova")  # scripts/setup.sh: python3-sklearn
        self.assertEqual(tune.importances(self.TRIALS, self.SPACE),
                         tune.fanova_importances(self.TRIALS, self.SPACE))

    def test_fanova_finds_the_parameter_that_dominates_and_is_reproducible(self):
        imp = self.check(tune.fanova_importances, 10)
        self.assertEqual(imp, tune.fanova_importances(self.TRIALS, self.SPACE))

    def test_the_anova_share_finds_it_too(self):
        self.check(tune.anova_importances, 5)  # a blunter estimator on 20 trials

    def test_fanova_swaps_with_the_parameters(self):
        """The same study with the roles of a and b exchanged moves the importance with them."""
        swapped = [({"a": p["b"], "b": p["a"], "c": p["c"]}, v) for p, v in self.TRIALS]
        imp = tune.fanova_importances(swapped, self.SPACE)
        self.assertGreater(imp["b"], 0.8)


if __name__ == "__main__":
    unittest.main()
