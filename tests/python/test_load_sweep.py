"""cera.load_sweep (python/cera/__init__.py): a sweep's tables (summary, aggregate, paired), written by `cera sweep`, as
pandas DataFrames that agree with the episodes' own folders."""

import os
import pathlib
import subprocess

import pytest

import cera

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]


def test_load_sweep_reads_the_summary_and_the_aggregate(tmp_path):
    sweep = tmp_path / "tiny.xml"
    sweep.write_text(f"""<sweep name="tiny">
  <scenario file="{SOURCE_DIR / 'scenarios/default.xml'}"/>
  <seeds values="1-2"/>
  <set path="run.duration_s" value="2"/>
  <set path="video.enabled" value="false"/>
  <set path="trace.level" value="none"/>
  <vary path="model.name" values="null, frontier"/>
</sweep>
""")
    done = subprocess.run([os.environ["CERA_BINARY"], "sweep", str(sweep), "--out", str(tmp_path / "out"), "-j", "2"],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    s = cera.load_sweep(tmp_path / "out")
    assert list(s.summary["model.name"]) == ["null", "null", "frontier", "frontier"]
    assert list(s.summary["seed"]) == [1, 2, 1, 2]
    assert set(s.summary["status"]) == {"completed"}
    assert s.summary["time_to_coverage_0.5_s"].isna().all()  # an empty field: not reached in 2 s
    for _, row in s.summary.iterrows():
        episode = cera.load(tmp_path / "out" / row["episode"])
        assert row["coverage_final"] == pytest.approx(episode.metrics["coverage_final"])
    assert sorted(s.aggregate["model.name"]) == ["frontier", "null"]
    assert list(s.aggregate["episodes"]) == [2, 2]
    # frontier against null (the first model), seed by seed
    assert list(s.paired["model.name"]) == ["frontier"] and list(s.paired["reference"]) == ["null"]
    assert list(s.paired["pairs"]) == [2]
    by_seed = s.summary.pivot(index="seed", columns="model.name", values="path_length_m")
    assert s.paired["path_length_m_diff_mean"][0] == pytest.approx((by_seed["frontier"] - by_seed["null"]).mean())


def test_load_sweep_refuses_what_is_no_finished_sweep(tmp_path):
    with pytest.raises(FileNotFoundError, match="not a folder"):
        cera.load_sweep(tmp_path / "nowhere")
    (tmp_path / "summary.csv").write_text("episode,status\n")
    with pytest.raises(FileNotFoundError, match=r"aggregate.csv: missing"):
        cera.load_sweep(tmp_path)
