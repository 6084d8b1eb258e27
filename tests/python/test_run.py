"""cera.run and cera.load (python/cera/__init__.py): episodes run from Python write the folder
`cera run` writes, settings take the scenario's parameter paths, bad input is one line."""

import concurrent.futures
import json
import os
import pathlib
import subprocess

import numpy
import pytest

import cera
from interrupting import interrupt_episode

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]
OFFICE = SOURCE_DIR / "models/mjcf/worlds/office.xml"
# short and quiet: no video, no trace where the trace is not what is tested
QUICK = {"run.duration_s": 2, "video.enabled": False, "trace.level": "none"}


def scenario_xml(extra=""):
    return f'<scenario name="py">\n  <world mjcf="{OFFICE}"/>\n{extra}</scenario>\n'


def test_run_completes_an_episode_and_returns_its_metrics(tmp_path):
    r = cera.run(scenario_xml(), out_dir=tmp_path / "ep", **QUICK)
    assert r.status == "completed"
    assert r.out_dir == tmp_path / "ep"
    assert r.metrics == json.loads((tmp_path / "ep/metrics.json").read_text())
    assert r.metrics["sim_time_s"] == pytest.approx(2.0)
    assert r.metrics["scenario"] == "py"
    assert 0.0 < r.metrics["coverage_final"] <= 1.0
    for name in ("scenario.xml", "coverage.csv", "map.png", "report.html"):  # as `cera run` writes them
        assert (r.out_dir / name).is_file(), name
    assert not (r.out_dir / "video.mp4").exists()
    quiet = cera.run(scenario_xml(), out_dir=tmp_path / "quiet", report=False, **QUICK)
    assert quiet.status == "completed" and not (quiet.out_dir / "report.html").exists()


def test_settings_use_the_scenario_parameter_paths(tmp_path):
    r = cera.run(str(SOURCE_DIR / "scenarios/default.xml"), out_dir=tmp_path / "ep",
                 **QUICK, **{"run.seed": 7, "model.name": "null", "noise.sonar.range_sd_m": 0.02})
    assert (r.metrics["seed"], r.metrics["model"]) == (7, "null")
    assert r.metrics["sim_time_s"] == pytest.approx(2.0)
    resolved = (r.out_dir / "scenario.xml").read_text()
    assert 'range_sd_m="0.02"' in resolved


def test_numpy_numbers_are_settings(tmp_path):
    r = cera.run(scenario_xml(), out_dir=tmp_path / "ep", **QUICK,
                 **{"run.seed": numpy.uint32(5), "noise.sonar.range_sd_m": numpy.float32(0.25)})
    assert r.metrics["seed"] == 5
    assert 'range_sd_m="0.25"' in (r.out_dir / "scenario.xml").read_text()


def test_the_same_seed_gives_the_same_trace_also_from_two_threads_at_once(tmp_path):
    settings = dict(QUICK, **{"trace.level": "standard", "trace.format": "jsonl"})
    a = cera.run(scenario_xml(), out_dir=tmp_path / "a", **settings)
    trace_a = (a.out_dir / "trace.jsonl").read_bytes()
    assert len(trace_a) > 0
    # the GIL is released while an episode runs: two episodes share the process
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        runs = [pool.submit(cera.run, scenario_xml(), out_dir=tmp_path / name, **settings) for name in ("b", "c")]
        results = [run.result(timeout=300) for run in runs]
    for r in results:
        assert r.status == "completed"
        assert (r.out_dir / "trace.jsonl").read_bytes() == trace_a


def test_it_writes_the_trace_and_metrics_cera_run_writes(tmp_path):
    settings = dict(QUICK, **{"trace.level": "standard", "run.seed": 3})
    r = cera.run(scenario_xml(), out_dir=tmp_path / "py", **settings)
    (tmp_path / "s.xml").write_text(scenario_xml())
    flags = [arg for path, value in settings.items() for arg in ("--set", f"{path}={str(value).lower()}")]
    done = subprocess.run([os.environ["CERA_BINARY"], "run", str(tmp_path / "s.xml"), "--out", str(tmp_path / "cli"),
                           *flags], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert (r.out_dir / "trace.jsonl.zst").read_bytes() == (tmp_path / "cli/trace.jsonl.zst").read_bytes()
    cli_metrics = json.loads((tmp_path / "cli/metrics.json").read_text())
    for m in (r.metrics, cli_metrics):
        m.pop("wall_time_s")
    assert r.metrics == cli_metrics


def test_without_out_dir_it_writes_under_results_in_the_current_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    r = cera.run(scenario_xml(), **QUICK)
    assert r.out_dir == tmp_path / "results/py-curiosity-seed1"
    assert (r.out_dir / "metrics.json").is_file()


def test_a_bad_setting_is_one_line_naming_it_and_nothing_is_written(tmp_path):
    with pytest.raises(cera.ScenarioError) as e:
        cera.run(scenario_xml(), out_dir=tmp_path / "ep", **QUICK, **{"run.seed": -1})
    assert str(e.value).startswith("cera.run(run.seed): run.seed: expected a non-negative integer")
    assert "\n" not in str(e.value)
    with pytest.raises(cera.ScenarioError, match=r"^cera.run\(run.speed\): unknown parameter 'run.speed'"):
        cera.run(scenario_xml(), out_dir=tmp_path / "ep", **{"run.speed": 1})
    with pytest.raises(cera.ScenarioError, match=r"expected a finite number"):
        cera.run(scenario_xml(), out_dir=tmp_path / "ep", **{"run.duration_s": float("nan")})
    with pytest.raises(TypeError, match=r"cera.run\(run.seed\): expected a number"):
        cera.run(scenario_xml(), out_dir=tmp_path / "ep", **{"run.seed": [1]})
    assert not (tmp_path / "ep").exists()


def test_a_bad_scenario_names_the_file_and_line(tmp_path):
    bad = tmp_path / "bad.xml"
    bad.write_text('<scenario>\n  <world mjcf="nowhere.xml"/>\n</scenario>\n')
    with pytest.raises(cera.ScenarioError, match=rf"^{bad}:2: "):
        cera.run(bad, out_dir=tmp_path / "ep")
    with pytest.raises(cera.ScenarioError, match=r"^<scenario text>:3: model.name: unknown cognitive model 'hal'"):
        cera.run(scenario_xml('  <model name="hal"/>\n'), out_dir=tmp_path / "ep")
    with pytest.raises(cera.ScenarioError, match=str(tmp_path / "missing.xml")):
        cera.run(tmp_path / "missing.xml", out_dir=tmp_path / "ep")
    with pytest.raises(TypeError):
        cera.run(42)
    assert not (tmp_path / "ep").exists()


def test_a_folder_holding_other_files_is_refused_untouched(tmp_path):
    (tmp_path / "notes.txt").write_text("mine\n")
    with pytest.raises(cera.ScenarioError, match=r"the folder holds files that cera did not write \('notes.txt'\)"):
        cera.run(scenario_xml(), out_dir=tmp_path, **QUICK)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]
    assert cera.ScenarioError.__module__ == "cera" and issubclass(cera.ScenarioError, ValueError)


def test_load_reads_a_finished_episode(tmp_path):
    r = cera.run(scenario_xml(), out_dir=tmp_path / "ep", **QUICK)
    e = cera.load(r.out_dir)
    assert e.metrics == r.metrics
    coverage = e.coverage
    assert list(coverage.columns) == ["time_s", "coverage"]
    assert list(coverage["time_s"]) == [0, 1, 2]
    assert coverage["coverage"].iloc[-1] == pytest.approx(r.metrics["coverage_final"])
    assert coverage["coverage"].is_monotonic_increasing


def test_load_iterates_the_trace_compressed_or_not(tmp_path):
    settings = dict(QUICK, **{"trace.level": "standard"})
    zst = cera.run(scenario_xml(), out_dir=tmp_path / "zst", **settings)
    plain = cera.run(scenario_xml(), out_dir=tmp_path / "plain", **settings, **{"trace.format": "jsonl"})
    expected = [json.loads(line) for line in (plain.out_dir / "trace.jsonl").read_text().splitlines()]
    assert len(expected) > 100
    assert list(cera.load(zst.out_dir).trace()) == expected
    assert list(cera.load(plain.out_dir).trace()) == expected
    quiet = cera.run(scenario_xml(), out_dir=tmp_path / "none", **QUICK)
    with pytest.raises(cera.TraceError, match=str(tmp_path / "none")):
        next(cera.load(quiet.out_dir).trace())
    # a trace cut short no longer matches its index
    trace = zst.out_dir / "trace.jsonl.zst"
    trace.write_bytes(trace.read_bytes()[:-10])
    with pytest.raises(cera.TraceError, match="trace.jsonl.zst"):
        list(cera.load(zst.out_dir).trace())


def test_load_refuses_what_is_no_finished_episode(tmp_path):
    with pytest.raises(FileNotFoundError, match="not a folder"):
        cera.load(tmp_path / "nowhere")
    (tmp_path / "half").mkdir()
    (tmp_path / "half/coverage.csv").write_text("time_s,coverage\n0,0.1\n")
    with pytest.raises(FileNotFoundError, match=r"metrics.json: missing"):
        cera.load(tmp_path / "half")
    (tmp_path / "half/metrics.json").write_text('{"status": "completed",\n')
    with pytest.raises(ValueError, match=r"metrics.json:2: expected JSON"):
        cera.load(tmp_path / "half")


def test_ctrl_c_stops_the_episode_and_keeps_its_data(tmp_path):
    # a long episode in a child python; SIGINT once it has started
    metrics = interrupt_episode(f"""
        cera.run({str(SOURCE_DIR / "scenarios/default.xml")!r}, out_dir={str(tmp_path / "ep")!r},
                 **{{"run.duration_s": 300, "video.enabled": False, "trace.level": "none"}})
    """, tmp_path / "ep")
    assert metrics["status"] == "interrupted"
    assert metrics["sim_time_s"] < 300
