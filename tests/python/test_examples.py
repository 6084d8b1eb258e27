"""python/examples/: the README's wanderlust model in Python, a model that reads the numpy map,
and compare.py (a small comparison drawn with matplotlib from cera.load_sweep)."""

import json
import os
import pathlib
import subprocess
import sys

import cera

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = SOURCE_DIR / "python/examples"
CERA = os.environ["CERA_BINARY"]
QUICK = ["--duration", "6", "--no-video", "--trace", "none"]


def test_the_examples_run_from_the_program_and_attend(tmp_path):
    for model, reason in (("wanderlust.py:Wanderlust", "wanderlust"), ("map_frontier.py:MapFrontier", "map frontier")):
        out = tmp_path / reason.replace(" ", "_")
        done = subprocess.run([CERA, "run", "--model", f"python:{EXAMPLES / model}", "--out", str(out), *QUICK,
                               "--trace", "commands", "--trace-format", "jsonl"], capture_output=True, text=True,
                              timeout=300)
        assert done.returncode == 0, done.stderr
        metrics = json.loads((out / "metrics.json").read_text())
        assert metrics["status"] == "completed"
        assert metrics["counts"]["context_commands"] > 0, model
        reasons = {line.get("reason") for line in cera.load(out).trace() if line.get("ev") == "attention"}
        assert reasons == {reason}


def test_map_frontier_takes_its_parameters(tmp_path):
    done = subprocess.run([CERA, "run", "--model", f"python:{EXAMPLES / 'map_frontier.py'}:MapFrontier", "--out",
                           str(tmp_path / "ep"), *QUICK, "--set", "model.params.unknown_weight=0"],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert 'unknown_weight="0"' in (tmp_path / "ep/scenario.xml").read_text()


def test_wanderlust_runs_as_a_script(tmp_path):
    done = subprocess.run([sys.executable, str(EXAMPLES / "wanderlust.py"), "5"], capture_output=True, text=True,
                          timeout=300, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    status, coverage, out_dir = done.stdout.split()
    assert status == "completed" and 0.0 < float(coverage) <= 1.0
    assert pathlib.Path(out_dir) == tmp_path / "results/default-wanderlust.Wanderlust-seed1"


def test_compare_draws_coverage_against_time_for_each_model(tmp_path):
    out = tmp_path / "cmp"
    done = subprocess.run([sys.executable, str(EXAMPLES / "compare.py"), "--seeds", "1-2", "--duration", "3",
                           "--out", str(out), "--cera", CERA], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[-1] == str(out / "coverage_by_model.png")
    rows = {line.split()[0]: line.split()[1:] for line in lines[1:-1]}
    assert list(rows) == ["null", "frontier", "wanderlust.Wanderlust", "map_frontier.MapFrontier"]
    summary = cera.load_sweep(out).summary
    for model, (episodes, coverage) in zip(sorted(set(summary["model.name"]), key=list(summary["model.name"]).index),
                                           rows.values()):
        rows_of = summary[summary["model.name"] == model]
        assert int(episodes) == 2 and abs(float(coverage) - rows_of["coverage_final"].mean()) < 5e-4
    png = (out / "coverage_by_model.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10000
