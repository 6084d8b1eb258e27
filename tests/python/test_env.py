"""cera.Env (python/cera/__init__.py, python/src/cera_module.cpp): an episode stepped from
Python, one core-layer period a step, that writes the folder and the trace `cera run` writes."""

import json
import os
import pathlib
import subprocess

import pytest

import cera
import cera_test_models as models
from interrupting import interrupt_episode

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]
OFFICE = SOURCE_DIR / "models/mjcf/worlds/office.xml"
MODELS_FILE = pathlib.Path(models.__file__).resolve()
SETTINGS = {"run.duration_s": 4, "video.enabled": False, "trace.level": "standard", "trace.format": "jsonl"}


def scenario_xml():
    return f'<scenario name="py">\n  <world mjcf="{OFFICE}"/>\n</scenario>\n'


def test_env_steps_reproduce_cera_runs_trace_for_the_same_commands(tmp_path):
    (tmp_path / "s.xml").write_text(scenario_xml())
    flags = [a for path, value in SETTINGS.items() for a in ("--set", f"{path}={str(value).lower()}")]
    done = subprocess.run([os.environ["CERA_BINARY"], "run", str(tmp_path / "s.xml"), "--out", str(tmp_path / "cli"),
                           "--model", f"python:{MODELS_FILE}:Scripted", *flags], capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr

    env = cera.Env(scenario_xml(), **SETTINGS)
    obs, info = env.reset(seed=1, options={"out_dir": tmp_path / "env"})
    assert isinstance(obs, cera.CoreInput) and obs.now_ms == 0
    assert 0.0 <= info["coverage"] < 0.05 and info["out_dir"] == tmp_path / "env"  # what the first cycle mapped
    first_coverage = info["coverage"]
    steps, rewards, times = 0, [], [obs.now_ms]
    while True:
        obs, reward, terminated, truncated, info = env.step(models.scripted_commands(obs))
        steps += 1
        rewards.append(reward)
        if terminated or truncated:
            break
        times.append(obs.now_ms)
    assert (terminated, truncated) == (False, True)  # ran for its duration
    assert info["status"] == "completed"
    assert times == list(range(0, 100 * len(times), 100)) and len(times) in (40, 41)  # a step a core period
    assert steps == len(times)
    assert first_coverage + sum(rewards) == pytest.approx(info["metrics"]["coverage_final"])  # reward: coverage gained
    assert info["metrics"]["coverage_final"] == json.loads((tmp_path / "env/metrics.json").read_text())["coverage_final"]
    # the folder as `cera run` writes it, and the same trace, byte for byte
    written = sorted(p.name for p in (tmp_path / "env").iterdir())
    assert written == sorted(p.name for p in (tmp_path / "cli").iterdir())
    for name in ("scenario.xml", "coverage.csv", "map.png", "trace.jsonl", "trace.index.json", "report.html",
                 "metrics.json"):
        assert name in written, name
    env_trace = (tmp_path / "env/trace.jsonl").read_bytes()
    assert b'"reason":"scripted"' in env_trace and b'"physical_params":true' in env_trace
    assert env_trace == (tmp_path / "cli/trace.jsonl").read_bytes()
    with pytest.raises(RuntimeError, match="no episode is running"):
        env.step(cera.CoreCommands())

    # a second reset starts the same episode again: the same trace
    obs, _ = env.reset(seed=1, options={"out_dir": tmp_path / "again"})
    while True:
        obs, _, terminated, truncated, _ = env.step(models.scripted_commands(obs))
        if terminated or truncated:
            break
    assert (tmp_path / "again/trace.jsonl").read_bytes() == env_trace
    env.close()


def test_env_rewards_are_coverage_gained_each_step(tmp_path):
    with cera.Env(scenario_xml(), **dict(SETTINGS, **{"run.duration_s": 3})) as env:
        obs, info = env.reset(seed=3, options={"out_dir": tmp_path / "ep"})
        coverage = [info["coverage"]]
        for _ in range(10):
            obs, reward, terminated, truncated, info = env.step(cera.CoreCommands())
            assert reward == pytest.approx(info["coverage"] - coverage[-1])
            coverage.append(info["coverage"])
            assert not (terminated or truncated)
        assert coverage[-1] > 0.0 and info["time_s"] == pytest.approx(1.0)


def test_closing_an_env_mid_episode_writes_its_folder_as_interrupted(tmp_path):
    env = cera.Env(scenario_xml(), **SETTINGS)
    obs, _ = env.reset(seed=1, options={"out_dir": tmp_path / "ep"})
    for _ in range(5):
        obs, *_ = env.step(cera.CoreCommands())
    env.close()
    metrics = json.loads((tmp_path / "ep/metrics.json").read_text())
    assert metrics["status"] == "interrupted"
    assert metrics["sim_time_s"] == pytest.approx(0.5, abs=0.11)


def test_env_refuses_bad_input_and_bad_commands(tmp_path):
    with pytest.raises(cera.ScenarioError, match="expected lockstep"):
        cera.Env(scenario_xml(), **{"run.mode": "fast"})
    with pytest.raises(cera.ScenarioError, match="unknown parameter 'run.speed'"):
        cera.Env(scenario_xml(), **{"run.speed": 1})
    env = cera.Env(scenario_xml(), **SETTINGS)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(cera.CoreCommands())
    env.reset(seed=1, options={"out_dir": tmp_path / "ep"})
    with pytest.raises(TypeError, match="expected a cera.OdometryPoint"):
        env.step(cera.CoreCommands(attention=cera.Attention(target=cera.RobotPoint(1, 0))))
    obs, reward, terminated, truncated, info = env.step(cera.CoreCommands())  # the episode waited
    assert obs.now_ms == 100 and not (terminated or truncated)
    env.close()


def test_ctrl_c_while_stepping_ends_the_episode_as_interrupted_with_its_folder(tmp_path):
    metrics = interrupt_episode(f"""
        with cera.Env({scenario_xml()!r}, **{{"run.duration_s": 300, "video.enabled": False, "trace.level": "none"}}) as env:
            obs, _ = env.reset(seed=1, options={{"out_dir": {str(tmp_path / "ep")!r}}})
            while True:
                env.step(cera.CoreCommands())
    """, tmp_path / "ep")
    assert metrics["status"] == "interrupted"
    assert 0 < metrics["sim_time_s"] < 300
