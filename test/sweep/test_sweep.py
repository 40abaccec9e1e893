"""scripts/sweep: bad grids refused with the key named, an existing output folder refused
unless --resume/--force, and a hanging run reported as failed (timeout) while the sweep goes
on; run with a fake scenario command (test/sweep/fake_scenario.py), not a mock of ROS."""
import csv
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SWEEP = os.path.join(ROOT, "scripts", "sweep")
FAKE = os.path.join(ROOT, "test", "sweep", "fake_scenario.py")
sys.path.insert(0, os.path.join(ROOT, "scripts"))

from sweep_lib import grid as gridlib  # noqa: E402
from sweep_lib import aggregate as agg  # noqa: E402


def sweep(*args, timeout=240):
    return subprocess.run(["/usr/bin/python3", SWEEP] + list(args), capture_output=True, text=True,
                          timeout=timeout)


class SweepTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="pfc_sweep_test_")
        self.dir = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def grid(self, text, name="grid.yaml"):
        path = os.path.join(self.dir, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def fake_grid(self, seeds="[1, 2, 3, 4]", timeout=3, extra=""):
        return self.grid("scenarios: [fake]\nseeds: %s\naxes: {mismatch: [0.0, 0.5]}\n"
                         "timeout: %s\njobs: 2\ncommand: [/usr/bin/python3, %s, '{out_dir}', '{args}']\n"
                         "success: {fake: {value: {at_most: 4.5}}}\n%s" % (seeds, timeout, FAKE, extra))

    # -- bad grids -------------------------------------------------------------------------------
    def refused(self, text, *expected):
        r = sweep("plan", self.grid(text), "-o", os.path.join(self.dir, "out"))
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        for e in expected:
            self.assertIn(e, r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.dir, "out")), "a refused grid wrote output")

    def test_unknown_top_level_key_is_refused(self):
        self.refused("scenarios: [transport]\nseed: [1]\n", "'seed' is not a grid key")

    def test_unknown_axis_is_refused(self):
        self.refused("scenarios: [transport]\naxes: {wind: [1, 2]}\n", "'axes.wind' is not an axis")

    def test_empty_axis_is_refused(self):
        self.refused("scenarios: [transport]\naxes: {mismatch: []}\n", "'axes.mismatch' is empty")

    def test_empty_scenarios_and_seeds_are_refused(self):
        self.refused("scenarios: []\n", "'scenarios' is empty")
        self.refused("scenarios: [transport]\nseeds: []\n", "'seeds' is empty")
        self.refused("scenarios: [transport]\nseeds: {first: 1, count: 0}\n", "'seeds'")

    def test_axis_the_launch_file_lacks_is_refused(self):
        # sim_leash.launch has no approach_speed arg: roslaunch would silently ignore it.
        self.refused("scenarios: [leash]\naxes: {approach_speed: [1.0]}\n",
                     "'approach_speed'", "sim_leash.launch does not declare")

    def test_unknown_scenario_is_refused(self):
        self.refused("scenarios: [nope]\n", "sim_nope.launch does not exist")

    def test_unknown_success_scenario_and_bad_bounds_are_refused(self):
        self.refused("scenarios: [leash]\nsuccess: {transport: {x: {at_most: 1}}}\n",
                     "'success.transport'")
        self.refused("scenarios: [leash]\nsuccess: {leash: {x: {below: 1}}}\n", "'success.leash.x'")

    def test_reserved_launch_arg_is_refused(self):
        self.refused("scenarios: [leash]\nlaunch_args: {seed: 3}\n", "'launch_args.seed'")

    def test_a_real_grid_is_accepted(self):
        g = gridlib.load_grid(os.path.join(ROOT, "config", "sweeps", "smoke.yaml"), ROOT)
        runs = gridlib.plan_runs(g)
        self.assertEqual(len(runs), len(g["scenarios"]) * len(g["seeds"]) *
                         len(g["axes"]["estimate_source"]))
        self.assertEqual(len({r["id"] for r in runs}), len(runs))

    def test_run_ids_keep_the_sign_of_an_axis_value(self):
        g = gridlib.load_grid(os.path.join(ROOT, "config", "sweeps", "transport_leash.yaml"), ROOT)
        names = {r["id"].split("_", 1)[1] for r in gridlib.plan_runs(g)}
        self.assertIn("transport_s1_mismatch-m0.05", names)
        self.assertIn("transport_s1_mismatch-0.05", names)
        self.assertEqual(len(names), len(gridlib.plan_runs(g)))

    def test_bad_cases_are_refused(self):
        self.refused("scenarios: [hover]\ncases: {a: {fault_startt: 1}}\n",
                     "'cases.a.fault_startt'", "sim_hover.launch")
        self.refused("scenarios: [hover]\ncases: {a: {seed: 3}}\n", "'cases.a.seed'")
        self.refused("scenarios: [hover]\ncases: {a: {fault_start: {leash: 1}}}\n",
                     "'cases.a.fault_start.leash'")
        self.refused("scenarios: [hover]\ncases: {a: {only: [transport]}}\n", "'cases.a.only'")
        self.refused("scenarios: [hover]\ncases: {'a b': {}}\n", "'cases.a b'")
        self.refused("scenarios: [hover]\ncases: []\n", "'cases'")

    def test_the_fault_matrix_grid_plans_each_case_with_its_scenario_values(self):
        g = gridlib.load_grid(os.path.join(ROOT, "config", "sweeps", "faults.yaml"), ROOT)
        runs = gridlib.plan_runs(g)
        only = {c for c, a in g["cases"].items() if a.get("only")}
        self.assertEqual(len(runs), sum(len(gridlib.case_scenarios(g, c)) for c in g["cases"]))
        self.assertEqual(len({r["id"] for r in runs}), len(runs))
        self.assertIn("wire_break", only)
        self.assertNotIn(("wire_break", "hover"), {(r["case"], r["scenario"]) for r in runs})
        a = gridlib.case_arguments(g, "odometry_dropout_1s", "hover")
        b = gridlib.case_arguments(g, "odometry_dropout_1s", "transport")
        self.assertEqual((a["fault"], a["fault_start"], a["fault_target"]),
                         ("odometry_dropout", 7.0, "firefly1"))
        self.assertEqual((b["fault_start"], b["fault_target"]), (10.5, "firefly2"))
        self.assertNotIn("scenario_config", a)
        self.assertTrue(os.path.isfile(b["scenario_config"]), b["scenario_config"])
        self.assertNotIn("only", gridlib.case_arguments(g, "wire_break", "transport"))

    def test_fault_matrix_table_names_each_case_and_a_missing_run(self):
        plan = {"grid": {"scenarios": ["hover"], "seeds": [1],
                         "cases": {"gust": {}, "lost": {}}}}
        results = [{"case": "gust", "scenario": "hover", "seed": 1, "status": "ok", "note": "",
                    "metrics": {"recovered": 1.0, "vehicle_crashed": 0.0, "payload_dropped": 0.0,
                                "max_deviation_m": 0.05, "recovery_time_s": 0.5,
                                "log_truth_max_gap_s": 0.01,
                                "log_odometry_max_gap_outside_fault_s": 0.017}},
                   {"case": "old", "scenario": "hover", "seed": 1, "status": "ok", "note": "",
                    "metrics": {"recovered": 0.0, "vehicle_crashed": 1.0, "payload_dropped": 0.0,
                                "max_deviation_m": 0.2}}]
        plan["grid"]["cases"]["old"] = {}
        md = agg.fault_matrix_markdown(results, plan)
        self.assertIn("| gust | hover | 1 | yes | no | n/a | 0.050 | 0.500 | 10 / 17 |  |", md)
        # A run without the log metrics (an older judge) says so rather than showing nothing.
        self.assertIn("| old | hover | 1 | no | yes | n/a | 0.200 |  | ? / ? |  |", md)
        self.assertIn("| lost | hover | 1 | | | | | | | not run |", md)

    # -- the output folder -------------------------------------------------------------------------
    def test_existing_output_folder_is_refused_without_resume_or_force(self):
        out = os.path.join(self.dir, "out")
        os.makedirs(out)
        with open(os.path.join(out, "keep.txt"), "w") as f:
            f.write("mine\n")
        g = self.fake_grid(seeds="[1]")
        r = sweep("run", g, "-o", out)
        self.assertEqual(r.returncode, 2)
        self.assertIn("exists: --resume", r.stderr)
        # --force deletes only a sweep's folder, never someone's files.
        r = sweep("run", g, "-o", out, "--force")
        self.assertEqual(r.returncode, 2)
        self.assertIn("not a sweep folder", r.stderr)
        self.assertTrue(os.path.exists(os.path.join(out, "keep.txt")))

    def test_resume_skips_done_runs_and_refuses_another_grid(self):
        out = os.path.join(self.dir, "out")
        g = self.fake_grid(seeds="[1, 4]")
        self.assertEqual(sweep("run", g, "-o", out).returncode, 0)
        first = os.path.getmtime(os.path.join(out, "runs", "0000_fake_s1_mismatch-0.0", "result.json"))
        r = sweep("run", g, "-o", out, "--resume")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("(0 to do)", r.stderr)
        self.assertEqual(first, os.path.getmtime(
            os.path.join(out, "runs", "0000_fake_s1_mismatch-0.0", "result.json")))
        other = self.fake_grid(seeds="[1, 5]")
        r = sweep("run", other, "-o", out, "--resume")
        self.assertEqual(r.returncode, 2)
        self.assertIn("different grid", r.stderr)
        r = sweep("run", other, "-o", out, "--force")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(os.path.isdir(os.path.join(out, "runs", "0001_fake_s5_mismatch-0.0")))

    # -- a run whose roslaunch master never came up -----------------------------------------------
    def test_a_run_whose_master_never_came_up_is_started_again_and_only_that(self):
        out = os.path.join(self.dir, "out")
        r = sweep("run", self.fake_grid(seeds="[5, 6, 7, 3]", extra=""), "-o", out)
        self.assertEqual(r.returncode, 0, r.stderr)

        def result(seed):
            with open(os.path.join(out, "runs", "%04d_fake_s%d_mismatch-0.0" % (
                    [5, 6, 7, 3].index(seed), seed), "result.json")) as f:
                return json.load(f)

        def starts(seed):
            with open(os.path.join(out, "runs", "%04d_fake_s%d_mismatch-0.0" % (
                    [5, 6, 7, 3].index(seed), seed), "out", "starts")) as f:
                return len(f.read().splitlines())

        # Seed 5: failed at the first start only; the second start ran it to its end.
        self.assertEqual(result(5)["status"], "ok")
        self.assertEqual(result(5)["attempts"], 2)
        self.assertIn("2 attempts", result(5)["note"])
        self.assertEqual(starts(5), 2)
        # Seed 6: never came up: three starts, then failed with the reason.
        self.assertEqual(result(6)["status"], "failed")
        self.assertEqual(result(6)["attempts"], 3)
        self.assertIn("could not contact its own master", result(6)["note"])
        # Seed 7 wrote metrics (it began): never repeated. Seed 3 failed otherwise: never repeated.
        self.assertEqual(result(7)["attempts"], 1)
        self.assertEqual(starts(7), 1)
        self.assertEqual(result(3)["attempts"], 1)
        with open(os.path.join(out, "runs", "0000_fake_s5_mismatch-0.0", "log.txt")) as f:
            self.assertIn("starting the run again", f.read())

    # -- a hanging run -----------------------------------------------------------------------------
    def test_hanging_run_times_out_and_the_sweep_goes_on(self):
        out = os.path.join(self.dir, "out")
        r = sweep("run", self.fake_grid(), "-o", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("[sweep] 8/8 done", r.stderr)  # the progress line reached the end
        self.assertIn("ETA", r.stderr)
        with open(os.path.join(out, "results.csv")) as f:
            rows = {(row["seed"], row["mismatch"]): row for row in csv.DictReader(f)}
        self.assertEqual(len(rows), 8)
        for m in ("0.0", "0.5"):
            self.assertEqual(rows[("2", m)]["status"], "timeout")
            self.assertEqual(rows[("2", m)]["success"], "0")
            self.assertEqual(rows[("3", m)]["status"], "failed")
            self.assertEqual(rows[("1", m)]["status"], "ok")
            self.assertEqual(rows[("4", m)]["status"], "ok")  # after the hang: the sweep went on
        self.assertAlmostEqual(float(rows[("4", "0.5")]["value"]), 6.0)
        self.assertEqual(rows[("4", "0.0")]["success"], "1")   # 4.0 <= 4.5
        self.assertEqual(rows[("4", "0.5")]["success"], "0")   # 6.0 >  4.5
        # Each run had its own ROS_HOME, master URI or network namespace, and an LCM URL, ttl=0.
        envs = []
        for run in os.listdir(os.path.join(out, "runs")):
            p = os.path.join(out, "runs", run, "out", "env.json")
            if os.path.exists(p):
                with open(p) as f:
                    envs.append(json.load(f))
        self.assertEqual(len(envs), 4)
        self.assertEqual(len({e["ROS_HOME"] for e in envs}), 4)
        for e in envs:
            self.assertTrue(e["lcm_url_arg"].endswith("?ttl=0"), e)
            self.assertEqual(e["lcm_url_arg"], e["PFC_LCM_URL"])
        with open(os.path.join(out, "summary.md")) as f:
            md = f.read()
        self.assertIn("| fake mismatch=0.0 | 4 | 2 | 1 | 50 % |", md)
        self.assertIn("| fake mismatch=0.5 | 4 | 2 | 1 | 25 % |", md)
        self.assertIn("| fake mismatch=0.5 | value | 2 |", md)
        self.assertTrue(os.path.getsize(os.path.join(out, "sweep.png")) > 1000)
        with open(os.path.join(out, "jobs.txt")) as f:
            self.assertEqual(len(f.read().splitlines()), 8)

    def test_job_list_line_runs_one_run(self):
        out = os.path.join(self.dir, "out")
        self.assertEqual(sweep("plan", self.fake_grid(seeds="[1]"), "-o", out).returncode, 0)
        with open(os.path.join(out, "jobs.txt")) as f:
            line = f.readline()
        r = subprocess.run(["bash", "-c", line], capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("0000_fake_s1_mismatch-0.0 ok", r.stdout)
        r = sweep("aggregate", out)
        self.assertIn("1 of 2 planned runs reported", r.stdout)

    def test_percentile_matches_linear_interpolation(self):
        self.assertEqual(agg.percentile([3, 1, 2], 50), 2)
        self.assertAlmostEqual(agg.percentile([0, 10], 10), 1.0)
        self.assertEqual(agg.percentile([5], 90), 5)


if __name__ == "__main__":
    unittest.main()
