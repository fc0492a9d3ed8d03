"""Tests of scripts/placement_report on synthetic optimise output folders."""

import csv
import json
import os
import subprocess
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "scripts", "placement_report")
PYTHON = "/usr/bin/python3"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
PLOTS = ["runs_sorted.png", "good_configurations.png", "top_configurations.png", "convergence.png",
         "objective_histogram.png"]
THRESHOLD = 13.0
FOOTPRINT = [[-0.5, -0.325], [0.7, -0.325], [0.7, 0.325], [-0.5, 0.325]]
# The dissertation's 0.89 x 0.72 m rectangle centred on (0.1, 0), from the front-right corner.
PERIMETER = [[0.545, -0.36], [0.545, 0.36], [-0.345, 0.36], [-0.345, -0.36]]


def perimeter_xy(s):
    """(x, y) of perimeter coordinate s, walking counter-clockwise from the front-right corner."""
    for (x0, y0), (x1, y1) in zip(PERIMETER, PERIMETER[1:] + PERIMETER[:1]):
        length = abs(x1 - x0) + abs(y1 - y0)
        if s <= length:
            t = s / length
            return x0 + t * (x1 - x0), y0 + t * (y1 - y0)
        s -= length
    return tuple(PERIMETER[0])


def sensor_genes(genes, sensors):
    """CSV cells of [(s, yaw, fov, range)] sensors: s, yaw, fov, range, z, beams_per_deg, x, y each;
    empty cells for the sensors a state does not have, as the optimise tool writes them."""
    cells = []
    for s, yaw, fov, rng in genes:
        x, y = perimeter_xy(s)
        cells += [s, yaw, fov, rng, 0.24, 2.0, round(x, 4), round(y, 4)]
    return cells + [""] * 8 * (sensors - len(genes))


def state_key(genes):
    return ";".join(f"{s:.6f},{yaw:.6f},{fov:.6f},{rng:.6f},0.240000,2.000000" for s, yaw, fov, rng in genes)


def gene_header(sensors):
    return [c.format(i) for i in range(sensors) for c in ("s{}", "yaw{}_deg", "fov{}_deg", "range{}_m", "z{}_m",
                                                          "beams_per_deg{}", "x{}", "y{}")]


def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(header)
        writer.writerows(rows)


def sensor_json(name, genes):
    s, yaw, fov, rng = genes
    x, y = perimeter_xy(s)
    return {"name": name, "x": x, "y": y, "yaw_deg": yaw, "fov_deg": fov, "range_m": rng, "z_m": 0.24}


def result_json(optimiser, value, genes):
    return {"optimiser": optimiser, "value": value, "ci95": 0.25, "rpe_trans": 0.0412, "rpe_rot_deg": 1.5,
            "ate_rmse": 0.1234, "state": state_key(genes), "describe": "a description",
            "sensors": [sensor_json(f"laser{i}", g) for i, g in enumerate(genes)]}


def write_run_dir(root, sensors, evaluations, runs, optimisers, extras):
    """An optimise output folder. evaluations: (optimiser, genes, value, ok, reason); runs:
    (optimiser, genes, end value); optimisers: summary entries; extras: optional summary keys and files."""
    rows = []
    for order, (opt, genes, value, ok, reason) in enumerate(evaluations):
        rows.append([opt, order, order + 1, state_key(genes)] + sensor_genes(genes, sensors)
                    + [value, 0.25, 0.04, 1.2, 0.1, 30.0, int(ok), reason])
    write_csv(os.path.join(root, "evaluations.csv"),
              ["optimiser", "order", "evaluations", "state"] + gene_header(sensors)
              + ["value", "ci95", "rpe_trans", "rpe_rot_deg", "ate_rmse", "wall_s", "ok", "reason"], rows)
    rows = [[opt, i, 3, "start", state_key(genes), value, 1] + sensor_genes(genes, sensors)
            for i, (opt, genes, value) in enumerate(runs)]
    write_csv(os.path.join(root, "runs.csv"),
              ["optimiser", "run", "moves", "start_state", "end_state", "end_value", "end_ok"]
              + gene_header(sensors), rows)
    rows = [[opt, 1, 15.0] for opt in {o["name"] for o in optimisers}] + [[optimisers[0]["name"], 4, 10.1]]
    write_csv(os.path.join(root, "convergence.csv"), ["optimiser", "evaluations", "best_value"], rows)
    summary = {"description": "synthetic use case", "config_file": "config/use_case.yaml", "budget": 20,
               "workers": 2, "threshold": THRESHOLD, "sensors": sensors, "wall_s": 3725.0, "metric": "eq411",
               "world": "small_room", "circuit": "back_and_forth", "plugin": "lama_online", "repeats": 3,
               "footprint": FOOTPRINT, "perimeter": PERIMETER, "optimisers": optimisers, "worst": None,
               "baseline": None}
    summary.update(extras.get("summary", {}))
    with open(os.path.join(root, "summary.json"), "w") as f:
        json.dump(summary, f)
    for name in extras.get("files", []):
        with open(os.path.join(root, name), "wb") as f:
            f.write(PNG_SIGNATURE if name.endswith(".png") else b"x\n")


def optimiser_json(name, evaluations, best):
    return {"name": name, "seed": 1, "evaluations": evaluations, "computed": evaluations - 2, "from_store": 2,
            "wall_s": 65.0, "best_value": best, "best_state": "", "runs": None, "runs_below_threshold": None}


def run_report(*args):
    return subprocess.run([PYTHON, SCRIPT] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          text=True)


# One sensor: (s, yaw, fov, range).
ONE_EVALUATIONS = [
    ("hill_climber", [(0.36, 0, 180, 20)], 12.5, True, ""),
    ("hill_climber", [(0.46, 10, 170, 20)], 11.25, True, ""),
    ("hill_climber", [(0.56, 0, 160, 20)], float("inf"), False, "slam lost, diverged at t=12 s"),
    ("hill_climber", [(0.26, -10, 120, 18)], 10.1, True, ""),
    ("hill_climber", [(0.36, 0, 180, 20)], 12.5, True, ""),  # again, from the store: not a second top entry
    ("hill_climber", [(1.0, 90, 180, 20)], 14.2, True, ""),
    ("hill_climber", [(2.0, 180, 100, 12)], 13.75, True, ""),
]
# Run ends: 10.1, 11.25, 12.5, 12.9 below 13; 13.0 (not below), 14.2 -> 4 of 6 = 66.7%, median 12.7.
ONE_RUNS = [("hill_climber", [(0.26, -10, 120, 18)], 10.1), ("hill_climber", [(1.0, 90, 180, 20)], 14.2),
            ("hill_climber", [(0.46, 10, 170, 20)], 11.25), ("hill_climber", [(0.36, 0, 180, 20)], 12.5),
            ("hill_climber", [(0.66, 20, 90, 16)], 12.9), ("hill_climber", [(2.0, 180, 100, 12)], 13.0)]

# Two sensors, two optimisers.
TWO_EVALUATIONS = [
    ("hill_climber", [(0.36, 0, 120, 20), (2.0, 180, 120, 20)], 11.5, True, ""),
    ("hill_climber", [(0.30, 0, 100, 20), (1.9, 170, 120, 20)], 10.5, True, ""),
    ("hill_climber", [(0.20, -20, 100, 20), (1.2, 90, 40, 20)], float("inf"), False, "crash, no map"),
    ("simulated_annealing", [(0.40, 10, 120, 20), (2.8, 270, 120, 20)], 12.25, True, ""),
    ("simulated_annealing", [(0.50, 0, 180, 20), (1.5, 90, 60, 8)], 15.5, True, ""),
    ("simulated_annealing", [(0.10, 0, 90, 20)], 13.25, True, ""),  # one sensor: the second's cells empty
]
# hill_climber: 10.5, 11.5 below, 14.0 above -> 2 of 3 = 66.7%; simulated_annealing: 12.25 of 1, 15.5 -> 1 of 2 = 50.0%.
TWO_RUNS = [("hill_climber", [(0.30, 0, 100, 20), (1.9, 170, 120, 20)], 10.5),
            ("hill_climber", [(0.36, 0, 120, 20), (2.0, 180, 120, 20)], 11.5),
            ("hill_climber", [(0.8, 45, 100, 20), (2.5, 200, 120, 20)], 14.0),
            ("simulated_annealing", [(0.40, 10, 120, 20), (2.8, 270, 120, 20)], 12.25),
            ("simulated_annealing", [(0.50, 0, 180, 20), (1.5, 90, 60, 8)], 15.5)]


def section(text, heading):
    """The text of the Markdown section that starts with heading."""
    start = text.index(heading)
    end = text.find("\n## ", start + len(heading))
    return text[start:] if end < 0 else text[start:end]


class OneSensorReport(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = os.path.join(cls.tmp.name, "run")
        os.mkdir(cls.dir)
        baseline_genes = [(0.12, 193.5, 270, 15), (1.9, 0, 270, 15)]
        baseline = dict(result_json("", 12.0, baseline_genes), name="Intellwheels two RPLidars", ok=True, reason="")
        extras = {"summary": {"best": result_json("hill_climber", 10.1, [(0.26, -10, 120, 18)]),
                              "worst": result_json("", 14.2, [(1.0, 90, 180, 20)]),  # as optimise writes it
                              "baseline": baseline},
                  "files": ["best.png", "worst.png", "best.yaml", "best.urdf", "evaluations.sqlite"]}
        optimisers = [dict(optimiser_json("hill_climber", 7, 10.1), runs=6, runs_below_threshold=4)]
        write_run_dir(cls.dir, 1, ONE_EVALUATIONS, ONE_RUNS, optimisers, extras)
        cls.proc = run_report(cls.dir, "--top", "3")
        with open(os.path.join(cls.dir, "report.md")) as f:
            cls.report = f.read()

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_exits_0_and_prints_the_report_path(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        self.assertEqual(self.proc.stdout.strip().splitlines()[-1], os.path.join(self.dir, "report.md"))
        self.assertEqual(self.proc.stderr, "")  # the summary's run counts agree with runs.csv

    def test_best_configuration_and_baseline(self):
        best = section(self.report, "## Best configuration")
        self.assertIn("**10.100 ± 0.250**", best)
        self.assertIn("| laser0 | 0.545 | -0.100 | 0.24 | -10.0 | 120.0 | 18.0 |", best)
        self.assertIn("| Intellwheels two RPLidars (baseline) | 12.000 ± 0.250 |", best)
        self.assertIn("best / baseline = 0.842", best)  # 10.1 / 12
        for link in ("[best.yaml](best.yaml)", "[best.urdf](best.urdf)", "[best.png](best.png)"):
            self.assertIn(link, best)
        self.assertIn("| worst | 14.200 ± 0.250 | 0.0412 | 1.500 | 0.1234 |", best)
        self.assertIn("### Worst configuration", best)

    def test_use_case_row(self):
        # 4 of the 6 run ends are below 13 (13.0 is not); median of 10.1, 11.25, 12.5, 12.9, 13.0, 14.2 is 12.7.
        self.assertIn("| hill_climber | 6 | 4 (66.7%) | 10.100 | 12.700 | 7 | 5 / 2 | 1 min 5 s |", self.report)
        self.assertIn("| optimiser | runs | < 13 |", self.report)

    def test_top_entries_in_order_without_repeats_or_failures(self):
        top = section(self.report, "## Top 3 distinct configurations")
        rows = [line for line in top.splitlines() if line.startswith("| ") and line[2].isdigit()]
        self.assertEqual([r.split(" | ")[1] for r in rows], ["10.100 ± 0.250", "11.250 ± 0.250", "12.500 ± 0.250"])
        self.assertTrue(rows[0].startswith("| 1 | 10.100 ± 0.250 | hill_climber | 0.26 | (0.55, -0.10) | -10 | 120 |"))

    def test_failed_evaluation_and_its_quoted_reason(self):
        self.assertIn("1 of 7 evaluations failed (slam lost, diverged at t=12 s ×1)", self.report)
        self.assertNotIn("inf", section(self.report, "## Top"))

    def test_parameters_and_links(self):
        self.assertIn("# LiDAR placement optimisation: synthetic use case", self.report)
        for text in ("`config/use_case.yaml`", "small_room", "back_and_forth", "lama_online", "repeats per "
                     "evaluation: 3", "budget: 20", "workers: 2", "1 h 02 min", "below it): 13"):
            self.assertIn(text, self.report)
        self.assertIn("![best map](best.png)", self.report)
        self.assertIn("![worst map](worst.png)", self.report)
        self.assertIn("`evaluations.sqlite`", self.report)
        self.assertIn("4 run ends below 13", self.report)

    def test_every_plot_is_a_png(self):
        for name in PLOTS:
            self.assertIn(f"(plots/{name})", self.report)
            with open(os.path.join(self.dir, "plots", name), "rb") as f:
                data = f.read()
            self.assertGreater(len(data), 1000, name)
            self.assertEqual(data[:8], PNG_SIGNATURE, name)


class TwoSensorReport(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = cls.tmp.name
        best_genes = [(0.30, 0, 100, 20), (1.9, 170, 120, 20)]
        extras = {"summary": {"best": result_json("hill_climber", 10.5, best_genes)}}
        optimisers = [optimiser_json("hill_climber", 3, 10.5), optimiser_json("simulated_annealing", 2, 12.25)]
        write_run_dir(cls.dir, 2, TWO_EVALUATIONS, TWO_RUNS, optimisers, extras)
        cls.proc = run_report(cls.dir)
        with open(os.path.join(cls.dir, "report.md")) as f:
            cls.report = f.read()

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_exits_0(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        self.assertEqual(self.proc.stdout.strip().splitlines()[-1], os.path.join(self.dir, "report.md"))

    def test_use_case_rows(self):
        # hill_climber: 10.5 and 11.5 of 10.5, 11.5, 14.0; simulated_annealing: 12.25 of 12.25, 15.5.
        self.assertIn("| hill_climber | 3 | 2 (66.7%) | 10.500 | 11.500 | 3 | 1 / 2 |", self.report)
        self.assertIn("| simulated_annealing | 2 | 1 (50.0%) | 12.250 | 13.875 | 2 | 0 / 2 |", self.report)

    def test_top_entries_in_order(self):
        top = section(self.report, "## Top 10 distinct configurations")
        values = [line.split(" | ")[1] for line in top.splitlines() if line.startswith("| ") and line[2].isdigit()]
        self.assertEqual(values, ["10.500 ± 0.250", "11.500 ± 0.250", "12.250 ± 0.250", "13.250 ± 0.250",
                                  "15.500 ± 0.250"])
        self.assertIn("| s1 (m) |", top)
        self.assertIn("| 4 | 13.250 ± 0.250 | simulated_annealing | 0.10 | (0.55, -0.26) | 0 | 90 | 20.0 | 0.24 "
                      "| 2.0 | – | – | – | – | – | – | – |", top)

    def test_optional_sections_omitted(self):
        self.assertNotIn("baseline", self.report.lower())
        self.assertNotIn("Worst", self.report)
        self.assertNotIn("best.yaml", self.report)
        self.assertNotIn("map](", self.report)
        self.assertNotIn("evaluations.sqlite`", self.report)

    def test_every_plot_is_a_png(self):
        for name in PLOTS:
            with open(os.path.join(self.dir, "plots", name), "rb") as f:
                self.assertEqual(f.read(8), PNG_SIGNATURE, name)


class NoGoodRun(unittest.TestCase):
    def test_best_ten_drawn_and_said(self):
        with tempfile.TemporaryDirectory() as d:
            runs = [("hill_climber", [(0.1 * k, 0, 180, 20)], 13.5 + k) for k in range(12)]
            optimisers = [dict(optimiser_json("hill_climber", 7, 10.1), runs=12, runs_below_threshold=1)]
            write_run_dir(d, 1, ONE_EVALUATIONS, runs, optimisers, {})
            proc = run_report(d)
            self.assertEqual(proc.returncode, 0, proc.stderr)
            # The summary's count disagrees with runs.csv: a warning, not an error.
            self.assertIn("warning: summary.json gives hill_climber 12 runs, 1 below", proc.stderr)
            with open(os.path.join(d, "report.md")) as f:
                report = f.read()
            self.assertIn("No run ended below 13: the best 10 run ends", report)
            self.assertIn("| hill_climber | 12 | 0 (0.0%) |", report)
            self.assertIn("No evaluation succeeded.", section(report, "## Best configuration"))


class BadInput(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        write_run_dir(self.dir, 1, ONE_EVALUATIONS, ONE_RUNS, [optimiser_json("hill_climber", 7, 10.1)], {})

    def tearDown(self):
        self.tmp.cleanup()

    def assert_fails(self, *needles):
        proc = run_report(self.dir)
        self.assertEqual(proc.returncode, 2, proc.stderr)
        self.assertNotIn("Traceback", proc.stderr)
        for needle in needles:
            self.assertIn(needle, proc.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.dir, "report.md")))

    def replace_line(self, name, line_number, edit):
        path = os.path.join(self.dir, name)
        with open(path) as f:
            lines = f.read().splitlines()
        lines[line_number - 1] = edit(lines[line_number - 1])
        with open(path, "w") as f:
            f.write("\n".join(lines) + "\n")

    def test_missing_dir(self):
        self.dir = os.path.join(self.tmp.name, "nowhere")
        self.assert_fails(self.dir, "no such directory")

    def test_missing_summary(self):
        os.remove(os.path.join(self.dir, "summary.json"))
        self.assert_fails("summary.json", "file not found")

    def test_missing_runs(self):
        os.remove(os.path.join(self.dir, "runs.csv"))
        self.assert_fails("runs.csv", "file not found")

    def test_malformed_summary(self):
        with open(os.path.join(self.dir, "summary.json"), "w") as f:
            f.write('{"sensors": 1,\n "threshold": }')
        self.assert_fails("summary.json", "line 2", "malformed JSON")

    def test_summary_field_of_the_wrong_type(self):
        path = os.path.join(self.dir, "summary.json")
        with open(path) as f:
            summary = json.load(f)
        summary["optimisers"][0]["evaluations"] = "many"
        with open(path, "w") as f:
            json.dump(summary, f)
        self.assert_fails("summary.json", "optimisers[0].evaluations", "integer")

    def test_non_numeric_value(self):
        # Line 3 is the second evaluation; its value column is the 13th.
        self.replace_line("evaluations.csv", 3, lambda line: line.replace(",11.25,", ",eleven,"))
        self.assert_fails("evaluations.csv", "line 3", "column value", "'eleven' is not a number")

    def test_short_row(self):
        self.replace_line("runs.csv", 2, lambda line: line.rsplit(",", 1)[0])
        self.assert_fails("runs.csv", "line 2", "fields")

    def test_missing_column(self):
        self.replace_line("convergence.csv", 1, lambda line: line.replace("best_value", "best"))
        self.assert_fails("convergence.csv", "best_value")


if __name__ == "__main__":
    unittest.main()
