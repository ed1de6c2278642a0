"""The Python module over an installed gaitdesign: PYTHONPATH holds the package, GD_CLI is
the installed command (.ci/test sets both)."""

import _thread
import csv
import os
import subprocess
import tempfile
import threading
import time
import unittest

import numpy

import gaitdesign

CLI = os.environ.get("GD_CLI", "gaitdesign")

SMALL = {
    "library": "py",
    "ocp": {"intervals": 30},
    "analysis": {"resonance": {"points": 5}, "margins": False},
    "animation": {"cycles": 0},
    "gaits": [{"name": "w%d" % f, "type": "walking", "alpha": 0.4, "F_w": f} for f in (100, 150)],
}


def timing(column):
    return column.endswith("_ms")


class BuiltIn(unittest.TestCase):
    """One run of the built-in library by the module and one by the command."""

    @classmethod
    def setUpClass(cls):
        cls.res = gaitdesign.run()
        cls.tmp = tempfile.TemporaryDirectory()
        subprocess.run([CLI, "run", "--quiet", "--out", cls.tmp.name], check=True,
                       stdout=subprocess.DEVNULL)
        with open(os.path.join(cls.tmp.name, "summary.csv")) as f:
            cls.csv = list(csv.reader(f))

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_run_equals_the_cli_summary_column_for_column(self):
        self.assertEqual(self.csv[0], self.res.columns)
        self.assertEqual(len(self.csv) - 1, len(self.res))
        for j, column in enumerate(self.res.columns):
            if timing(column):
                continue
            with self.subTest(column=column):
                self.assertEqual([row[j] for row in self.csv[1:]],
                                 [row[j] for row in self.res.text])

    def test_cycle_arrays_have_the_documented_shapes(self):
        cycle = self.res.tables["walk_F100"]["cycle"]
        self.assertEqual(list(cycle), ["t", "q1", "q2", "dq1", "dq2", "u1", "u2", "phi1", "phi2"])
        n = len(cycle["t"])
        self.assertGreater(n, 100)
        for name, a in cycle.items():
            self.assertIsInstance(a, numpy.ndarray)
            self.assertEqual(a.shape, (n,), name)
            self.assertEqual(a.dtype, numpy.float64, name)

    def test_cycle_is_in_seconds_and_radians(self):
        row = self.res["walk_F100"]
        cycle = self.res.tables["walk_F100"]["cycle"]
        self.assertEqual(self.res.units["T_opt"], "s")
        self.assertAlmostEqual(cycle["t"][-1], row["T_opt"], delta=1e-9 * row["T_opt"])
        self.assertAlmostEqual(cycle["q1"][0], row["alpha"], delta=1e-9)  # alpha in rad

    def test_numbers_are_a_gaits_by_columns_array(self):
        self.assertEqual(self.res.numbers.shape, (len(self.res), len(self.res.columns)))
        omega = self.res.column("omega_opt")
        self.assertEqual(omega.shape, (len(self.res),))
        self.assertEqual(omega[0], self.res["walk_F100"]["omega_opt"])


class Errors(unittest.TestCase):
    def test_bad_dict_raises_config_error_naming_the_key(self):
        bad = dict(SMALL, gaits=[{"name": "w", "type": "walking", "alpha": 7, "F_w": 100}])
        with self.assertRaises(gaitdesign.ConfigError) as e:
            gaitdesign.run(bad)
        self.assertIn("gaits[0].alpha", str(e.exception))
        self.assertIn("<dict>:", str(e.exception))

    def test_bad_file_message_is_the_cli_message(self):
        with tempfile.NamedTemporaryFile("w", suffix=".yaml") as f:
            f.write("library: x\ngaits:\n  - { name: w, type: walking, alpha: 0.4 }\n")
            f.flush()
            with self.assertRaises(gaitdesign.ConfigError) as e:
                gaitdesign.analyze(f.name)
            cli = subprocess.run([CLI, "analyze", f.name], capture_output=True, text=True)
        self.assertEqual(cli.returncode, 2)
        self.assertEqual(cli.stderr.splitlines()[0], "gaitdesign: " + str(e.exception))


class Runs(unittest.TestCase):
    def test_analyze_gives_the_analysis_columns(self):
        res = gaitdesign.analyze(SMALL)
        self.assertEqual(res.gaits, ["w100", "w150"])
        self.assertIn("omega_ql", res.columns)
        self.assertNotIn("omega_opt", res.columns)

    def test_run_into_a_directory_returns_its_files(self):
        with tempfile.TemporaryDirectory() as d:
            res = gaitdesign.run(SMALL, out=os.path.join(d, "o"), jobs=1)
            with open(os.path.join(d, "o", "w100_resonance.csv")) as f:
                rows = list(csv.reader(f))
        table = res.tables["w100"]["resonance"]
        self.assertEqual(rows[0], list(table))
        self.assertEqual([r[3] for r in rows[1:]], table["status"])

    def test_two_threads_give_what_one_after_the_other_gives(self):
        one = [gaitdesign.run(SMALL, jobs=1), gaitdesign.run(dict(SMALL, library="p2"), jobs=1)]
        got = [None, None]

        def work(k, cfg):
            got[k] = gaitdesign.run(cfg, jobs=1)

        th = [threading.Thread(target=work, args=(0, SMALL)),
              threading.Thread(target=work, args=(1, dict(SMALL, library="p2")))]
        for t in th:
            t.start()
        for t in th:
            t.join()
        for a, b in zip(one, got):
            keep = [j for j, c in enumerate(a.columns) if not timing(c)]
            self.assertEqual([[r[j] for j in keep] for r in a.text],
                             [[r[j] for j in keep] for r in b.text])

    def test_keyboard_interrupt_stops_a_long_solve_within_a_second(self):
        long = dict(SMALL, ocp={"intervals": 3000}, gaits=SMALL["gaits"][:1])
        when = {}

        def interrupt():
            when["t"] = time.monotonic()
            _thread.interrupt_main()

        timer = threading.Timer(1.0, interrupt)
        timer.start()
        with self.assertRaises(KeyboardInterrupt):
            gaitdesign.run(long, jobs=1)
        stopped = time.monotonic() - when["t"]
        timer.cancel()
        self.assertLess(stopped, 1.0)


class Example(unittest.TestCase):
    HERE = os.path.dirname(os.path.abspath(__file__))

    def test_the_guides_example_plots_a_sweep_without_a_file(self):
        script = os.path.join(self.HERE, "example_sweep.py")
        with tempfile.TemporaryDirectory() as d:
            out = subprocess.run(["/usr/bin/python3", script], cwd=d, capture_output=True,
                                 text=True, check=True).stdout
            self.assertEqual(os.listdir(d), [])
        self.assertIn("omega_opt", out)
        self.assertIn("F_w (N)", out)

    def test_the_guide_shows_the_example(self):
        with open(os.path.join(self.HERE, "..", "..", "README.md")) as f:
            guide = f.read()
        block = guide.split("## Use it from Python", 1)[1].split("```python\n", 1)[1]
        with open(os.path.join(self.HERE, "example_sweep.py")) as f:
            self.assertEqual(block.split("```", 1)[0], f.read())


if __name__ == "__main__":
    unittest.main()
