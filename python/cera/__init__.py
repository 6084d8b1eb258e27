"""CERA-CRANIUM episodes from Python.

    import cera
    r = cera.run("scenarios/default.xml", **{"run.duration_s": 5, "noise.sonar.range_sd_m": 0.02})
    r.status, r.metrics["coverage_final"], r.out_dir
    e = cera.load(r.out_dir)
    e.coverage            # pandas DataFrame: time_s, coverage
    next(e.trace())       # the trace's first line as a dict
    s = cera.load_sweep("results/sweep-sonar_noise")
    s.summary, s.aggregate, s.paired  # pandas DataFrames of summary.csv, aggregate.csv, paired.csv

Settings are the scenario's parameter paths (`cera run --help` lists them), with the values a
scenario file would hold. An episode runs in this process, as `cera run` runs it, and writes the
same folder.

Cognitive models in Python (cera.model: CognitiveModel, CoreInput, CoreCommands, ...):

    r = cera.run("scenarios/default.xml", model=MyModel)        # a cera.CognitiveModel subclass
    env = cera.Env("scenarios/default.xml")                     # stepped from Python
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(cera.CoreCommands())

The episode extension (cera._cera) is loaded on first use: `cera run --model python:FILE:CLASS`
imports the model's types into the interpreter the program embeds, without it.
"""

import json
import math
import numbers
import pathlib
from dataclasses import dataclass

import importlib
import inspect
import os
import sys

from .model import *  # noqa: F403 (the model's view and answer: cera.CognitiveModel, cera.CoreCommands, ...)
from .model import CognitiveModel
from .model import __all__ as _model_names

_EXTENSION_NAMES = ("OutputError", "ScenarioError", "TraceError", "default_scenario_path")

__all__ = ["Env", "Episode", "Result", "Sweep", "load", "load_sweep", "run", *_EXTENSION_NAMES, *_model_names]


def _extension():
    """cera._cera, loaded on first use (the episode runner: the project's C++ libraries)."""
    ext = sys.modules.get(__name__ + "._cera")
    if ext is None:
        # an installed package carries the video module beside the extension (the build tree's
        # is where the extension was built to look)
        video_module = pathlib.Path(__file__).with_name("libcera_render_video.so")
        if video_module.is_file():
            os.environ.setdefault("CERA_RENDER_VIDEO_MODULE", str(video_module))
        ext = importlib.import_module("._cera", __name__)
        for name in ("ScenarioError", "OutputError", "TraceError"):
            getattr(ext, name).__module__ = "cera"  # as users name them
    return ext


def __getattr__(name):
    if name in _EXTENSION_NAMES:
        return getattr(_extension(), name)
    raise AttributeError(f"module 'cera' has no attribute {name!r}")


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
            raise _extension().ScenarioError(f"cera.run({path}): expected a finite number, got {value!r}")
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


def _scenario_text(scenario, caller):
    if scenario is None:
        return ""
    if isinstance(scenario, pathlib.PurePath):
        return str(scenario)
    if not isinstance(scenario, str):
        raise TypeError(f"{caller}: expected a scenario path or XML text, got {type(scenario).__name__}")
    return scenario


def _model_name(cls):
    """model.name for a Python class: python:FILE:CLASS when its file defines it at the top
    (`cera run --model` can then run the resolved scenario.xml), else python:CLASS."""
    try:
        file = inspect.getsourcefile(cls)
    except TypeError:
        file = None
    module = sys.modules.get(cls.__module__)
    if file and os.path.isfile(file) and getattr(module, cls.__qualname__, None) is cls:
        return f"python:{os.path.abspath(file)}:{cls.__qualname__}"
    return f"python:{cls.__qualname__}"


def run(scenario=None, *, out_dir=None, model=None, report=True, **settings):
    """Runs one episode and returns its Result.

    scenario: a scenario file's path, or its XML text; None runs scenarios/default.xml.
    out_dir: the episode's folder; by default results/<scenario>-<model>-seed<N> here.
    model: a cera.CognitiveModel subclass (it runs in the core layer; its parameters are the
        scenario's <params>), or a model's name; None keeps the scenario's model.
    report: write report.html, as `cera run` does (False: as `cera run --no-report`).
    settings: parameter paths and values, e.g. **{"run.seed": 3, "model.name": "null"}.

    Raises ScenarioError (one line naming the file and line, or the setting) for bad input,
    before anything is written. Ctrl-C stops the episode at its next cycle; its folder is
    written (status interrupted) before KeyboardInterrupt is raised. A model that raises ends
    the episode as model_error (the traceback on sys.stderr); one that blocks for longer than
    run.watchdog_ms ends as model_hung, and that ends this process, as it ends `cera run`.
    """
    scenario = _scenario_text(scenario, "cera.run")
    pairs = [(path, _setting_text(path, value)) for path, value in settings.items()]
    given = None
    if isinstance(model, type):
        if not issubclass(model, CognitiveModel):
            raise TypeError(f"cera.run(model=...): {model.__qualname__} is not a cera.CognitiveModel subclass")
        given = (_model_name(model), model)
    elif isinstance(model, str):
        pairs.append(("model.name", model))
    elif model is not None:
        raise TypeError(f"cera.run(model=...): expected a cera.CognitiveModel subclass or a model's name, "
                        f"got {type(model).__name__}")
    status, folder = _extension().run_episode(scenario, pairs, "" if out_dir is None else str(out_dir), given,
                                              bool(report))
    return Result(status, _read_metrics(folder), pathlib.Path(folder))


class Env:
    """An episode stepped from Python, Gymnasium-style (without depending on Gymnasium).

        env = cera.Env("scenarios/default.xml", **{"run.duration_s": 20})
        obs, info = env.reset(seed=1)
        while True:
            obs, reward, terminated, truncated, info = env.step(cera.CoreCommands())
            if terminated or truncated:
                break

    One step is one core-layer period (model.period_ms): `obs` is the cera.CoreInput a model
    would see, the commands are what a model would answer, and `reward` is the coverage gained
    since the last step (the fraction of the reachable free area the robot's map marks free, as
    metrics.json measures it). The episode ends `truncated` when it ran for its duration and
    `terminated` when it ended otherwise (info["status"]: diverged, physics_error, ...); info
    then holds its metrics. Each reset starts an episode that writes its folder as `cera run`
    does (out_dir, or results/<scenario>-env-seed<N> here; report=False leaves report.html
    out, as --no-report does); the scenario's model is replaced,
    and the mode must be lockstep. Python calls into the episode for each step; the episode
    waits, without the hang watchdog, until it does.
    """

    def __init__(self, scenario=None, *, out_dir=None, report=True, **settings):
        self._out_dir = out_dir
        pairs = [(path, _setting_text(path, value)) for path, value in settings.items()]
        self._env = _extension().Env(_scenario_text(scenario, "cera.Env"), pairs, bool(report))
        self._coverage = 0.0
        self._obs = None
        self._done = True

    def _info(self, coverage, status, folder):
        info = {"coverage": coverage, "out_dir": pathlib.Path(folder)}
        if self._obs is not None:
            info["time_s"] = self._obs.now_ms / 1000.0
        if status is not None:
            info["status"] = status
            info["metrics"] = _read_metrics(folder)
        return info

    def reset(self, *, seed=None, options=None):
        """Starts an episode (ending the one running): returns (obs, info). seed: run.seed;
        options: {"out_dir": ...} for this episode's folder."""
        out_dir = (options or {}).get("out_dir", self._out_dir)
        if seed is not None and (not isinstance(seed, numbers.Integral) or isinstance(seed, bool) or seed < 0):
            raise ValueError(f"cera.Env.reset: seed: expected a non-negative integer, got {seed!r}")
        self._env.reset(None if seed is None else int(seed), "" if out_dir is None else str(out_dir))
        obs, coverage, status, folder = self._env.first()
        self._obs, self._coverage, self._done = obs, coverage, status is not None
        return obs, self._info(coverage, status, folder)

    def step(self, commands):
        """Answers the current core input with `commands` (a cera.CoreCommands) and runs to the
        next core step: returns (obs, reward, terminated, truncated, info)."""
        if self._done:
            raise RuntimeError("cera.Env.step: no episode is running (reset() starts one)")
        obs, coverage, status, folder = self._env.step(commands)
        if status is not None:  # the episode ended: the last input stays the observation
            self._done = True
            info = self._info(self._coverage, status, folder)
            coverage = info["metrics"]["coverage_final"]
            info["coverage"] = coverage
            reward = coverage - self._coverage
            self._coverage = coverage
            truncated = status in ("completed", "failed_expectations")
            return self._obs, reward, not truncated, truncated, info
        reward = coverage - self._coverage
        self._obs, self._coverage = obs, coverage
        return obs, reward, False, False, self._info(coverage, None, folder)

    def close(self):
        """Ends the running episode (it stops at its next cycle and writes its folder)."""
        self._env.close()
        self._done = True

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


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
        reader = _extension().TraceReader(self.out_dir)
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
    """A sweep's or a comparison's folder read back: summary.csv (one row per episode),
    aggregate.csv (one row per condition: each metric's n, mean, sd and 95% interval) and
    paired.csv (one row per condition off the first value of the first varied parameter: each
    metric's difference from that reference condition, seed by seed, with its 95% interval)."""

    out_dir: pathlib.Path
    summary: object  # pandas.DataFrame
    aggregate: object  # pandas.DataFrame
    paired: object  # pandas.DataFrame


def load_sweep(out_dir):
    """Reads the folder of `cera sweep` or `cera compare` once its tables are written."""
    import pandas

    folder = _folder(out_dir)
    tables = {}
    for name in ("summary", "aggregate", "paired"):
        table = folder / f"{name}.csv"
        if not table.is_file():
            raise FileNotFoundError(f"{table}: missing (the sweep did not finish, or this is not a sweep folder)")
        # only an empty field is a missing value: pandas' default list takes "null", the null
        # model's name, for one
        tables[name] = pandas.read_csv(table, keep_default_na=False, na_values=[""])
    return Sweep(folder, **tables)
