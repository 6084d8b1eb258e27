"""CERA-CRANIUM episodes from Python.

    import cera
    r = cera.run("scenarios/default.xml", **{"run.duration_s": 5, "noise.sonar.range_sd_m": 0.02})
    r.status, r.metrics["coverage_final"], r.out_dir
    e = cera.load(r.out_dir)
    e.coverage            # pandas DataFrame: time_s, coverage
    next(e.trace())       # the trace's first line as a dict
    s = cera.load_sweep("results/sweep-sonar_noise")
    s.summary, s.aggregate  # pandas DataFrames of summary.csv and aggregate.csv

Settings are the scenario's parameter paths (`cera run --help` lists them), with the values a
scenario file would hold. An episode runs in this process, as `cera run` runs it, and writes the
same folder.
"""

import json
import math
import numbers
import pathlib
from dataclasses import dataclass

from ._cera import OutputError, ScenarioError, TraceError, default_scenario_path
from ._cera import TraceReader as _TraceReader
from ._cera import run_episode as _run_episode

ScenarioError.__module__ = OutputError.__module__ = TraceError.__module__ = "cera"  # as users name them

__all__ = ["Episode", "OutputError", "Result", "ScenarioError", "Sweep", "TraceError", "default_scenario_path", "load", "load_sweep",
           "run"]


@dataclass(frozen=True)
class Result:
    """How an episode ended: its status (as in metrics.json), its metrics and its folder."""

    status: str
    metrics: dict
    out_dir: pathlib.Path


def _setting_text(path, value):
    """A setting's value as a scenario file writes it."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):  # numpy's integers too
        return str(int(value))
    if isinstance(value, numbers.Real):
        value = float(value)
        if not math.isfinite(value):
            raise ScenarioError(f"cera.run({path}): expected a finite number, got {value!r}")
        return repr(value)
    if isinstance(value, (str, pathlib.PurePath)):
        return str(value)
    raise TypeError(f"cera.run({path}): expected a number, a string or a bool, got {type(value).__name__}")


def _read_metrics(out_dir):
    metrics_file = pathlib.Path(out_dir) / "metrics.json"
    try:
        with open(metrics_file, encoding="utf-8") as f:
            return json.load(f)
    except FileNotFoundError:
        raise FileNotFoundError(
            f"{metrics_file}: missing (the episode did not finish, or this is not an episode folder)") from None
    except json.JSONDecodeError as e:
        raise ValueError(f"{metrics_file}:{e.lineno}: expected JSON ({e.msg})") from None


def run(scenario=None, *, out_dir=None, **settings):
    """Runs one episode and returns its Result.

    scenario: a scenario file's path, or its XML text; None runs scenarios/default.xml.
    out_dir: the episode's folder; by default results/<scenario>-<model>-seed<N> here.
    settings: parameter paths and values, e.g. **{"run.seed": 3, "model.name": "null"}.

    Raises ScenarioError (one line naming the file and line, or the setting) for bad input,
    before anything is written. Ctrl-C stops the episode at its next cycle; its folder is
    written (status interrupted) before KeyboardInterrupt is raised.
    """
    if scenario is None:
        scenario = ""
    elif isinstance(scenario, pathlib.PurePath):
        scenario = str(scenario)
    elif not isinstance(scenario, str):
        raise TypeError(f"cera.run: expected a scenario path or XML text, got {type(scenario).__name__}")
    pairs = [(path, _setting_text(path, value)) for path, value in settings.items()]
    status, folder = _run_episode(scenario, pairs, "" if out_dir is None else str(out_dir))
    return Result(status, _read_metrics(folder), pathlib.Path(folder))


@dataclass(frozen=True)
class Episode:
    """A finished episode's folder, read back."""

    out_dir: pathlib.Path
    metrics: dict

    @property
    def coverage(self):
        """coverage.csv as a pandas DataFrame (time_s, coverage): one row per simulated second."""
        import pandas  # only when asked: importing pandas takes longer than most short episodes

        return pandas.read_csv(self.out_dir / "coverage.csv")

    def trace(self):
        """The trace's lines as dicts, in file order, read a frame at a time through
        trace.index.json (compressed or not). Raises TraceError, naming the file, for a trace
        that is missing (trace.level none) or does not match its index."""
        reader = _TraceReader(self.out_dir)
        for i in range(reader.frames()):
            for line in reader.frame(i).splitlines():
                yield json.loads(line)


def _folder(out_dir):
    folder = pathlib.Path(out_dir)
    if not folder.is_dir():
        raise FileNotFoundError(f"{folder}: not a folder")
    return folder


def load(out_dir):
    """Reads a finished episode's folder (one with metrics.json, which an episode writes last)."""
    folder = _folder(out_dir)
    return Episode(folder, _read_metrics(folder))


@dataclass(frozen=True)
class Sweep:
    """A sweep's or a comparison's folder read back: summary.csv (one row per episode) and
    aggregate.csv (one row per condition: each metric's n, mean, sd and 95% interval)."""

    out_dir: pathlib.Path
    summary: object  # pandas.DataFrame
    aggregate: object  # pandas.DataFrame


def load_sweep(out_dir):
    """Reads the folder of `cera sweep` or `cera compare` once its tables are written."""
    import pandas

    folder = _folder(out_dir)
    tables = {}
    for name in ("summary", "aggregate"):
        table = folder / f"{name}.csv"
        if not table.is_file():
            raise FileNotFoundError(f"{table}: missing (the sweep did not finish, or this is not a sweep folder)")
        # only an empty field is a missing value: pandas' default list takes "null", the null
        # model's name, for one
        tables[name] = pandas.read_csv(table, keep_default_na=False, na_values=[""])
    return Sweep(folder, **tables)
