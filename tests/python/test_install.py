"""`cmake --install` of the package (python/CMakeLists.txt): into a prefix of its own, it imports
from there alone and runs an episode, video included."""

import json
import os
import pathlib
import subprocess
import sys
import textwrap

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]


def test_the_installed_package_imports_and_runs_an_episode(tmp_path):
    prefix = tmp_path / "prefix"
    done = subprocess.run([os.environ["CERA_CMAKE"], "--install", os.environ["CERA_BUILD_DIR"], "--prefix", str(prefix),
                           "--component", "python"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    package = prefix / "lib/python3/dist-packages/cera"
    installed = sorted(p.name for p in package.iterdir())
    assert "__init__.py" in installed and "model.py" in installed and "libcera_render_video.so" in installed
    assert any(name.startswith("_cera.") and name.endswith(".so") for name in installed)

    script = textwrap.dedent(f"""
        import json, sys, cera
        print(cera.__file__)
        r = cera.run({str(SOURCE_DIR / "scenarios/default.xml")!r}, out_dir={str(tmp_path / "ep")!r},
                     **{{"run.duration_s": 1, "trace.level": "none"}})
        print(r.status, r.metrics["video"]["frames"])
        # the video module the package carries, not the build tree's
        print(open("/proc/self/maps").read().count({str(tmp_path / "prefix/lib/python3/dist-packages/cera/libcera_render_video.so")!r}) > 0)
    """)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "CERA_RENDER_VIDEO_MODULE")}
    env["PYTHONPATH"] = str(package.parent)  # the prefix alone: not the build tree
    child = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300, env=env,
                           cwd=tmp_path)
    assert child.returncode == 0, child.stderr
    file, result, own_video_module = child.stdout.splitlines()
    assert pathlib.Path(file) == package / "__init__.py"
    assert result.split()[0] == "completed" and int(result.split()[1]) >= 30  # 30 frames a simulated second
    assert own_video_module == "True"
    assert (tmp_path / "ep/video.mp4").stat().st_size > 0
    metrics = json.loads((tmp_path / "ep/metrics.json").read_text())
    assert metrics["status"] == "completed"
