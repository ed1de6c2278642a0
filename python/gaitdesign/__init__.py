"""gaitdesign: natural gaits for a biped robot with compliant feet, from Python.

    import gaitdesign
    res = gaitdesign.run("configs/paper.yaml")        # a path, YAML text or a dict
    res["walk_F100"]["omega_opt"]                       # a summary cell (rad/s)
    res.column("omega_opt")                             # one number per gait (numpy)
    res.tables["walk_F100"]["cycle"]["q1"]              # the optimal cycle (numpy, rad)

The solves run in libgaitdesign with the GIL released; Ctrl-C stops a run (within a
second) and raises KeyboardInterrupt. A bad config raises ConfigError with the command
line's message (file, line, key); a run that cannot be done raises SolveError. A gait that
failed is a row whose "status" says why, never an exception.
"""

import json
import os

from ._gaitdesign import ConfigError, SolveError, _run, version

__all__ = ["run", "analyze", "Results", "ConfigError", "SolveError", "version"]


class Results:
    """What a run returned: the summary (one row per gait) and each gait's tables.

    columns    the summary's column names, in summary.csv's order
    units      {column: unit} ("" for none)
    gaits      the gait names, in order
    rows       one dict per gait: {column: value} (float, int or str)
    text       one list per gait: the cells as summary.csv writes them
    numbers    numpy array (gaits x columns), NaN where a cell is not a number
    ran        one bool per gait: it ran in this run
    tables     {gait: {table: {column: numpy array (a text column: list of str)}}}:
               "cycle" (t s, q1 q2 rad, dq1 dq2 rad/s, u1 u2 N m, phi1 phi2 N),
               "track", "track_cycles", "resonance", "floquet", "margins", ...
    controllers {gait: the text of its exported controller header (<gait>_ctl.h)}
    """

    def __init__(self, raw):
        (self.columns, units, is_number, self.text, self.numbers, self.ran, tables,
         ctl) = raw
        self.units = dict(zip(self.columns, units))
        self._is_number = dict(zip(self.columns, is_number))
        self.gaits = [row[self.columns.index("gait")] for row in self.text]
        self.rows = [{c: _value(t, n) for c, t, n in zip(self.columns, row, is_number)}
                     for row in self.text]
        self.tables = dict(zip(self.gaits, tables))
        self.controllers = {g: h for g, h in zip(self.gaits, ctl) if h is not None}

    def __len__(self):
        return len(self.gaits)

    def __getitem__(self, gait):
        """The row of a gait, by name or index."""
        return self.rows[gait if isinstance(gait, int) else self.gaits.index(gait)]

    def column(self, name):
        """One column over the gaits: a numpy array of numbers, or a list of str."""
        j = self.columns.index(name)
        if self._is_number[name]:
            return self.numbers[:, j].copy()
        return [row[j] for row in self.text]


def _value(text, is_number):
    if not is_number:
        return text
    try:
        return int(text)
    except ValueError:
        return float(text)


def _plain(value):
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError("config: %s is not a YAML value" % type(value).__name__)


def _config(config):
    """(kind, text, source) for _run: a path, YAML text, a dict, or None (the built-in)."""
    if config is None:
        return "builtin", "", "<built-in configs/paper.yaml>"
    if isinstance(config, dict):
        # JSON is YAML; one key a line, so that a message's line names it. Numbers of
        # numpy (a sweep's values) are written as Python's.
        return "text", json.dumps(config, indent=1, default=_plain), "<dict>"
    if isinstance(config, os.PathLike):
        return "file", os.fspath(config), ""
    if isinstance(config, str):
        # A path is a file that exists or a name ending in .yaml; anything else is YAML.
        if "\n" not in config and (os.path.exists(config) or config.endswith((".yaml", ".yml"))):
            return "file", config, ""
        return "text", config, "<text>"
    raise TypeError("config: a path, YAML text, a dict or None, not %s" % type(config).__name__)


def _call(config, out, jobs, analyze):
    kind, text, source = _config(config)
    if out is not None:
        out = os.fspath(out)
    return Results(_run(kind, text, source, out, 0 if jobs is None else int(jobs), analyze))


def run(config=None, out=None, jobs=None):
    """Designs the gaits of a library (the whole pipeline of `gaitdesign run`).

    config  a path, YAML text, a dict (the YAML's structure) or None (the built-in library)
    out     an output directory, written and published as the command line does, or None:
            no file is written
    jobs    worker processes (None: one per CPU)
    """
    return _call(config, out, jobs, False)


def analyze(config=None, out=None):
    """The natural frequencies alone (`gaitdesign analyze`): rows of analysis.csv's columns."""
    return _call(config, out, 1, True)
