"""Cognitive models in Python (python/cera/model.py, python/src/python_models.cpp): from
cera.run(..., model=Class) and from `cera run --model python:FILE:CLASS`, with the view C++
models get, deterministic in lockstep, and their failures as the episode's status."""

import json
import math
import os
import pathlib
import subprocess
import sys
import textwrap

import numpy
import pytest

import cera
import cera_test_models as models

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]
OFFICE = SOURCE_DIR / "models/mjcf/worlds/office.xml"
MODELS_FILE = pathlib.Path(models.__file__).resolve()
QUICK = {"run.duration_s": 2, "video.enabled": False, "trace.level": "none"}
CERA = os.environ["CERA_BINARY"]


def scenario_xml(model="", params=""):
    model_line = f'  <model name="{model}">{params}</model>\n' if model else ""
    return f'<scenario name="py">\n  <world mjcf="{OFFICE}"/>\n{model_line}</scenario>\n'


def cera_run(*args, timeout=300):
    return subprocess.run([CERA, "run", *args], capture_output=True, text=True, timeout=timeout)


def model_arg(name):
    return f"python:{MODELS_FILE}:{name}"


def quick_flags(**extra):
    settings = dict(QUICK, **extra)
    return [a for path, value in settings.items() for a in ("--set", f"{path}={str(value).lower()}")]


def test_a_python_model_completes_an_episode(tmp_path):
    r = cera.run(scenario_xml(), out_dir=tmp_path / "ep", model=models.Wanderlust, **dict(QUICK, **{"run.duration_s": 10}))
    assert r.status == "completed", r.metrics["message"]
    assert r.metrics["model"] == f"python:{MODELS_FILE}:Wanderlust"
    assert r.metrics["sim_time_s"] == pytest.approx(10.0)
    assert r.metrics["counts"]["core_cycles"] == 100  # one step a core period (100 ms)
    assert r.metrics["counts"]["context_commands"] > 0  # it attended to novelty
    assert 0.0 < r.metrics["coverage_final"] <= 1.0
    e = cera.load(r.out_dir)  # a finished episode read back
    assert e.metrics == r.metrics
    assert e.coverage["coverage"].iloc[-1] == pytest.approx(r.metrics["coverage_final"])
    resolved = (r.out_dir / "scenario.xml").read_text()
    assert f'name="python:{MODELS_FILE}:Wanderlust"' in resolved
    assert 'reach_m="3"' in resolved  # the parameters the model read, with its defaults


def test_the_cli_runs_a_python_model_and_its_resolved_scenario_reruns_it(tmp_path):
    done = cera_run("--model", model_arg("Wanderlust"), "--out", str(tmp_path / "ep"), *quick_flags(**{"trace.level": "standard"}))
    assert done.returncode == 0, done.stderr
    metrics = json.loads((tmp_path / "ep/metrics.json").read_text())
    assert metrics["status"] == "completed"
    assert metrics["model"] == f"python:{MODELS_FILE}:Wanderlust"
    # a relative path means the file from the folder it was given in; the rerun is the same episode
    rel = os.path.relpath(MODELS_FILE, tmp_path)
    rerun = subprocess.run([CERA, "run", str(tmp_path / "ep/scenario.xml"), "--out", str(tmp_path / "again")],
                           capture_output=True, text=True, timeout=300, cwd="/")
    assert rerun.returncode == 0, rerun.stderr
    assert (tmp_path / "again/trace.jsonl.zst").read_bytes() == (tmp_path / "ep/trace.jsonl.zst").read_bytes()
    relative = subprocess.run([CERA, "run", "--model", f"python:{rel}:Wanderlust", "--out", str(tmp_path / "rel"),
                               *quick_flags()], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert relative.returncode == 0, relative.stderr
    assert json.loads((tmp_path / "rel/metrics.json").read_text())["model"] == f"python:{MODELS_FILE}:Wanderlust"


def test_the_default_folder_names_the_model_by_its_file_and_class(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    r = cera.run(scenario_xml(), model=models.Wanderlust, **QUICK)
    assert r.out_dir == tmp_path / "results/py-cera_test_models.Wanderlust-seed1"


def test_the_model_sees_the_core_layer_as_cpp_models_do(tmp_path):
    r = cera.run(scenario_xml(), out_dir=tmp_path / "ep", model=models.Watcher, **dict(QUICK, **{"run.duration_s": 6}))
    assert r.status == "completed", r.metrics["message"]
    seen = models.Watcher.seen
    assert [i.now_ms for i in seen] == list(range(0, 6001, 100))[: len(seen)] and len(seen) == 60
    last = seen[-1]
    assert isinstance(last, cera.CoreInput) and isinstance(last.pose, cera.Pose2)
    items = [item for obs in seen for item in obs.explicit_content]
    assert items, "no explicit content in 6 s"
    types = {item.type for item in items}
    assert "novelty_mission_percept" in types
    for item in items:
        assert isinstance(item, cera.Item) and item.id > 0 and 0.0 <= item.activation
        assert isinstance(item.index, cera.JIndex)
        assert item.index.frame is cera.OdometryFrame, (item.type, item.index)  # everything in one frame
    novelty = next(i for i in items if isinstance(i.payload, cera.NoveltyPercept))
    assert novelty.signal == "novelty"
    assert isinstance(novelty.payload.target, cera.OdometryPoint)
    j = novelty.index.referent(cera.OdometryFrame)
    assert isinstance(j, cera.OdometryPoint) and j == novelty.payload.target  # J: towards the novelty
    with pytest.raises(ValueError, match="the J-index is in the odometry frame"):
        novelty.index.referent(cera.RobotFrame)
    # signals are the novelty and mismatch winners, the same objects as in the explicit content
    for obs in seen:
        for s in obs.signals:
            assert s.signal in ("novelty", "mismatch") and any(s is c for c in obs.explicit_content)
    # behaviors and goal reports
    behaviors = [b for obs in seen for b in obs.behaviors]
    assert any(isinstance(b.payload, cera.MissionBehavior) for b in behaviors)
    assert any(isinstance(b.payload, cera.SimpleBehavior) and b.index.frame is cera.OdometryFrame for b in behaviors)
    goals = [g for obs in seen for g in obs.goal_reports]
    assert goals and all(isinstance(g.payload, cera.MissionStatus) for g in goals)
    assert {g.payload.outcome for g in goals} <= {"started", "completed", "aborted", "preempted", "failed"}
    # the map: a read-only numpy array over the robot's own grid, shared until it changes
    maps = [obs.map for obs in seen if obs.map is not None]
    assert maps
    m = maps[-1]
    assert isinstance(m.log_odds, numpy.ndarray) and m.log_odds.dtype == numpy.float32 and m.log_odds.ndim == 2
    assert not m.log_odds.flags.writeable
    with pytest.raises(ValueError):
        m.log_odds[0, 0] = 1.0
    assert m.free().sum() * m.resolution ** 2 == pytest.approx(m.known_free_m2)
    assert m.free().sum() > 0 and m.occupied().sum() > 0 and m.unknown().sum() > 0
    assert (m.free() | m.occupied() | m.unknown()).all()
    cell = m.cell_at(last.pose.position)  # the robot stands on free space
    assert cell is not None and m.free()[cell[1], cell[0]]
    assert m.center_of(*cell).distance_to(last.pose.position) <= m.resolution
    assert len({id(obs.map) for obs in seen if obs.map is not None}) < len(maps)  # the same object while unchanged


def test_points_are_typed_by_frame():
    pose = cera.Pose2(1.0, 2.0, math.pi / 2)
    p = pose.to_odometry(cera.RobotPoint(1.0, 0.0))
    assert isinstance(p, cera.OdometryPoint) and p.x == pytest.approx(1.0) and p.y == pytest.approx(3.0)
    back = pose.to_robot(p)
    assert isinstance(back, cera.RobotPoint) and back.x == pytest.approx(1.0) and back.y == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(TypeError, match="different frames"):
        p - cera.RobotPoint(0, 0)
    with pytest.raises(TypeError):
        pose.to_robot(cera.RobotPoint(0, 0))
    assert p + (1.0, 0.0) == cera.OdometryPoint(2.0, 3.0) and isinstance(p + (1, 0), cera.OdometryPoint)
    assert p - cera.OdometryPoint(1.0, 1.0) == pytest.approx((0.0, 2.0))


def test_parameters_come_from_the_scenario_and_unknown_ones_are_bad_input(tmp_path):
    name = f"python:{MODELS_FILE}:Watcher"
    r = cera.run(scenario_xml(name, '<params gain="2.5"/>'), out_dir=tmp_path / "ep", **QUICK)
    assert r.status == "completed", r.metrics["message"]
    assert models.Watcher.params == {"gain": 2.5, "other": 7.0}
    with pytest.raises(cera.ScenarioError, match=r"<scenario text>:3: .*has no parameter.*'loudness'"):
        cera.run(scenario_xml(name, '<params loudness="1"/>'), out_dir=tmp_path / "bad", **QUICK)
    assert not (tmp_path / "bad").exists()


def test_a_scripted_parameter_change_rebuilds_the_python_model(tmp_path):
    name = f"python:{MODELS_FILE}:Watcher"
    xml = scenario_xml(name, '<params gain="2.5"/>').replace(
        "</scenario>", '  <events>\n    <set at_s="1" path="model.params.gain" value="4"/>\n  </events>\n</scenario>')
    r = cera.run(xml, out_dir=tmp_path / "ep", **QUICK)
    assert r.status == "completed", r.metrics["message"]
    assert models.Watcher.params["gain"] == 4.0  # the model built again at t = 1 s, with the new value
    assert models.Watcher.seen[0].now_ms == 1000


def test_randomness_is_the_episodes_seeded_stream(tmp_path):
    cera.run(scenario_xml(), out_dir=tmp_path / "a", model=models.Watcher, **QUICK)
    first = (models.Watcher.seed, models.Watcher.draws)
    cera.run(scenario_xml(), out_dir=tmp_path / "b", model=models.Watcher, **QUICK)
    assert (models.Watcher.seed, models.Watcher.draws) == first
    cera.run(scenario_xml(), out_dir=tmp_path / "c", model=models.Watcher, **dict(QUICK, **{"run.seed": 2}))
    assert models.Watcher.seed != first[0] and models.Watcher.draws != first[1]
    u = first[1][:3]
    assert all(0.0 <= x < 1.0 for x in u) and len(set(u)) == 3 and 0 <= first[1][3] < 10


def trace_of(out_dir):
    return (pathlib.Path(out_dir) / "trace.jsonl").read_bytes()


def test_lockstep_is_deterministic_with_a_python_model(tmp_path):
    settings = dict(QUICK, **{"run.duration_s": 5, "trace.level": "standard", "trace.format": "jsonl"})
    runs = {}
    for name, workers in (("a", 1), ("b", 1), ("c", 2)):
        r = cera.run(scenario_xml(), out_dir=tmp_path / name, model=models.RandomFocus,
                     **dict(settings, **{"cranium.workers": workers}))
        assert r.status == "completed", r.metrics["message"]
        runs[name] = trace_of(r.out_dir)
    assert len(runs["a"]) > 10000 and b'"reason":"random focus"' in runs["a"]
    assert runs["a"] == runs["b"] == runs["c"]
    # the program runs the same model file to the same bytes, with 1 and 2 workers
    for name, workers in (("cli1", 1), ("cli2", 2)):
        done = cera_run("--model", model_arg("RandomFocus"), "--out", str(tmp_path / name), "--workers", str(workers),
                        *quick_flags(**{"run.duration_s": 5, "trace.level": "standard", "trace.format": "jsonl"}))
        assert done.returncode == 0, done.stderr
        assert trace_of(tmp_path / name) == runs["a"]
    other_seed = cera.run(scenario_xml(), out_dir=tmp_path / "d", model=models.RandomFocus,
                          **dict(settings, **{"run.seed": 2}))
    assert trace_of(other_seed.out_dir) != runs["a"]


def test_the_program_fixes_str_hashing_so_that_set_order_repeats(tmp_path):
    def traces(hash_seed):
        env = {k: v for k, v in os.environ.items() if k != "PYTHONHASHSEED"}
        if hash_seed:
            env["PYTHONHASHSEED"] = hash_seed
        out = []
        for i in range(3):
            folder = tmp_path / f"{hash_seed}{i}"
            done = subprocess.run([CERA, "run", "--model", model_arg("SetOrder"), "--out", str(folder),
                                   *quick_flags(**{"trace.level": "standard", "trace.format": "jsonl"})],
                                  capture_output=True, text=True, timeout=300, env=env)
            assert done.returncode == 0, done.stderr
            out.append(trace_of(folder))
        return out

    fixed = traces(None)
    assert b'"reason":"' in fixed[0] and fixed[0] == fixed[1] == fixed[2]
    chosen = traces("random")  # what the caller chooses stays: then the order is str hashing's
    assert len(set(chosen)) > 1


def test_an_exception_ends_the_episode_as_model_error_with_the_traceback_on_stderr(tmp_path, capfd):
    r = cera.run(scenario_xml(), out_dir=tmp_path / "ep", model=models.Raises, **QUICK)
    assert r.status == "model_error"
    message = r.metrics["message"]
    assert message == "python model cera_test_models.py:Raises: ZeroDivisionError: division by zero"
    assert r.metrics["sim_time_s"] == pytest.approx(1.0, abs=0.05)
    err = capfd.readouterr().err
    assert "Traceback (most recent call last)" in err and "in helper_that_fails" in err
    assert "ZeroDivisionError: division by zero" in err
    # from the program: exit 3, the message in metrics.json, the whole traceback on stderr
    done = cera_run("--model", model_arg("Raises"), "--out", str(tmp_path / "cli"), *quick_flags())
    assert done.returncode == 3
    assert json.loads((tmp_path / "cli/metrics.json").read_text())["message"] == message
    assert "Traceback (most recent call last)" in done.stderr
    assert f'File "{MODELS_FILE}", line' in done.stderr and "return now_ms / 0" in done.stderr


def test_wrong_answers_are_model_errors_naming_what_was_expected(tmp_path):
    r = cera.run(scenario_xml(), out_dir=tmp_path / "frame", model=models.WrongFrame, **QUICK)
    assert r.status == "model_error"
    assert r.metrics["message"].endswith("Attention.target: expected a cera.OdometryPoint (the core layer's frame), "
                                         "got RobotPoint")
    r = cera.run(scenario_xml(), out_dir=tmp_path / "int", model=models.NotACommand, **QUICK)
    assert r.status == "model_error"
    assert r.metrics["message"].endswith("step() returned int, expected a cera.CoreCommands")
    with pytest.raises(TypeError, match="not a cera.CognitiveModel subclass"):
        cera.run(scenario_xml(), out_dir=tmp_path / "x", model=models.NotAModel, **QUICK)


@pytest.mark.parametrize("model", ["Sleeps", "Spins"])
def test_a_blocking_model_ends_as_model_hung(tmp_path, model):
    # the watchdog needs no GIL: a model that sleeps (GIL let go) and one that spins (GIL held)
    # both end the process with the folder written, from the program and from cera.run
    done = cera_run("--model", model_arg(model), "--out", str(tmp_path / "cli"), *quick_flags(**{"run.watchdog_ms": 500}),
                    timeout=120)
    assert done.returncode == 3, done.stderr
    metrics = json.loads((tmp_path / "cli/metrics.json").read_text())
    assert metrics["status"] == "model_hung"
    assert "ran for more than 500 ms" in metrics["message"]
    script = textwrap.dedent(f"""
        import sys
        sys.path.insert(0, {str(MODELS_FILE.parent)!r})
        import cera, cera_test_models
        cera.run({scenario_xml()!r}, out_dir={str(tmp_path / "py")!r}, model=cera_test_models.{model},
                 **{{"run.duration_s": 2, "video.enabled": False, "trace.level": "none", "run.watchdog_ms": 500}})
        print("returned")
    """)
    child = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert child.returncode == 3, child.stderr
    assert "returned" not in child.stdout
    assert json.loads((tmp_path / "py/metrics.json").read_text())["status"] == "model_hung"


def test_a_bad_model_path_is_exit_2_with_one_line_naming_the_file(tmp_path):
    not_python = tmp_path / "notes.py"
    not_python.write_text("Just a note, not Python.\n")
    binary = tmp_path / "blob.py"
    binary.write_bytes(b"\x7fELF\x00\x01\x02")
    cases = {
        f"python:{tmp_path}/nowhere.py:Model": (f"{tmp_path}/nowhere.py: no such file", str(tmp_path / "nowhere.py")),
        model_arg("Missing"): ("no class 'Missing' (its cera.CognitiveModel classes: ", str(MODELS_FILE)),
        model_arg("NotAModel"): ("'NotAModel' is not a subclass of cera.CognitiveModel", str(MODELS_FILE)),
        f"python:{not_python}:Model": (f"{not_python}:1: expected a Python file (SyntaxError: invalid syntax)",
                                       str(not_python)),
        f"python:{binary}:Model": ("expected a Python file", str(binary)),
        f"python:{MODELS_FILE}": ("expected python:FILE.py:CLASS", str(MODELS_FILE)),
    }
    for name, (expected, file) in cases.items():
        done = cera_run("--model", name, "--out", str(tmp_path / "ep"), *quick_flags())
        assert done.returncode == 2, (name, done.stderr)
        lines = done.stderr.splitlines()
        assert len(lines) == 1, (name, done.stderr)
        assert lines[0].startswith("--model: model.name: ") and expected in lines[0] and file in lines[0], lines[0]
        assert not (tmp_path / "ep").exists()
    with pytest.raises(cera.ScenarioError, match="nowhere.py: no such file"):
        cera.run(scenario_xml(), out_dir=tmp_path / "ep", model=f"python:{tmp_path}/nowhere.py:Model")


def test_sweeps_and_comparisons_run_python_models(tmp_path):
    done = subprocess.run([CERA, "compare", "--models", f"null,{model_arg('Wanderlust')},{model_arg('Raises')}",
                           "--seeds", "1-2", "--duration", "2", "--no-video", "--trace", "none", "--out",
                           str(tmp_path / "cmp"), "-j", "2"], capture_output=True, text=True, timeout=600)
    assert done.returncode == 3, done.stderr  # the failing model's episodes are recorded, not fatal
    s = cera.load_sweep(tmp_path / "cmp")
    by_model = {name: set(rows["status"]) for name, rows in s.summary.groupby("model.name")}
    assert by_model == {"null": {"completed"}, model_arg("Wanderlust"): {"completed"}, model_arg("Raises"): {"model_error"}}
    failed = s.summary[s.summary["model.name"] == model_arg("Raises")].iloc[0]
    log = (tmp_path / "cmp" / failed["episode"] / "cera.log").read_text()
    assert "Traceback (most recent call last)" in log and "ZeroDivisionError: division by zero" in log
