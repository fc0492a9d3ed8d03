"""Tests of scripts/slam_compare on the small room: the report's tables, the
route replayed bit for bit from the exploration, and bad arguments."""

import json
import os
import subprocess
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "scripts", "slam_compare")
PYTHON = "/usr/bin/python3"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def read_tum(path, offset=0.0):
    """{stamp - offset rounded to 10 ms: (x, y)} of a TUM file."""
    poses = {}
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            fields = line.split()
            poses[round(float(fields[0]) - offset, 2)] = (float(fields[1]), float(fields[2]))
    return poses


class SlamCompareTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.out = os.path.join(cls.tmp.name, "out")
        cls.proc = subprocess.run([PYTHON, SCRIPT, "--worlds", "small_room", "--backends",
                                   "likelihood_field,graph", "--route-from", "likelihood_field",
                                   "--time-scale", "0.5", "--out", cls.out], stdout=subprocess.PIPE,
                                  stderr=subprocess.PIPE, text=True, timeout=900)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_every_run_succeeds_and_the_report_has_the_four_tables(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr + self.proc.stdout)
        summary = json.loads(self.proc.stdout.strip().splitlines()[-1])
        self.assertEqual(summary["runs"], 4)
        self.assertEqual(summary["failed"], 0)
        with open(os.path.join(self.out, "report.md")) as f:
            report = f.read()
        for title in ["Table 5.1: exploration, relative translation", "Table 5.1: exploration, relative rotation",
                      "Table 5.2: exploration, global x", "Table 5.2: exploration, global y",
                      "Table 5.3: route, relative translation", "Table 5.4: route, global y",
                      "share of the reachable free area mapped"]:
            self.assertIn(title, report)
        self.assertNotIn("failed", report)
        with open(os.path.join(self.out, "results.json")) as f:
            results = json.load(f)
        explored = results["exploration"]["likelihood_field/small_room"]
        self.assertGreater(explored["coverage"], 0.9)  # the room explored within 150 sim-s
        self.assertLess(explored["global_x_mean"], 0.2)
        self.assertLess(results["route"]["graph/small_room"]["trans_mean"], 0.1)

    def test_maps_paths_and_resource_plots_are_pngs(self):
        for rel in ["exploration/small_room/graph/map.png", "exploration/small_room/graph/path.png",
                    "exploration/small_room/graph/coverage.png",
                    "route/small_room/likelihood_field/map.png", "route/small_room/graph/path.png",
                    "resources_exploration_small_room.png", "resources_route_small_room.png"]:
            with open(os.path.join(self.out, rel), "rb") as f:
                self.assertEqual(f.read(8), PNG_SIGNATURE, rel)
        with open(os.path.join(self.out, "report.md")) as f:
            self.assertIn("![coverage](exploration/small_room/graph/coverage.png)", f.read())

    def test_the_route_is_the_exploration_drive_replayed_exactly(self):
        explored = read_tum(os.path.join(self.out, "exploration/small_room/likelihood_field/ground_truth.tum"))
        replayed_raw = read_tum(os.path.join(self.out, "route/small_room/drive/ground_truth.tum"))
        # run_circuit's clock starts at 1000 s.
        replayed = {round(t - 1000.0, 2): p for t, p in replayed_raw.items()}
        common = sorted(set(explored) & set(replayed))
        self.assertGreater(len(common), 0.95 * len(explored))
        far = max(abs(explored[t][0] - replayed[t][0]) + abs(explored[t][1] - replayed[t][1]) for t in common)
        self.assertLess(far, 1e-6)
        moved = max(abs(p[0] - explored[common[0]][0]) for p in explored.values())
        self.assertGreater(moved, 0.3)  # it is a drive, not a chair standing still

    def test_bad_arguments_exit_2_naming_them(self):
        for args, named in [(["--worlds", "atlantis"], "atlantis"), (["--backends", "magic"], "magic"),
                            (["--backends", "graph", "--route-from", "particle_filter"], "--route-from"),
                            (["--time-scale", "-1"], "--time-scale"), (["--planner", "magic"], "--planner")]:
            p = subprocess.run([PYTHON, SCRIPT, "--out", os.path.join(self.tmp.name, "bad")] + args,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            self.assertEqual(p.returncode, 2, args)
            self.assertIn(named, p.stderr)


if __name__ == "__main__":
    unittest.main()
