"""Both distributions install from wheels, without a checkout, and the instructor's CLI runs from them.

A server installs the student runtime and the instructor side with ``pip install``; nothing may then
point back into this checkout.  The test builds both wheels, unpacks them into a folder of their own
(``pip install --no-deps --target``; their dependencies are this environment's), and from a folder
outside the checkout runs ``dyncourse release`` on a copy of one assignment, with the course
directory given by ``$DYNCOURSE_COURSE``.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _pip(*args, cwd: Path) -> None:
    subprocess.run([sys.executable, "-m", "pip", *args], check=True, capture_output=True, text=True, cwd=cwd,
                   timeout=600)


@pytest.mark.slow
def test_wheels_install_and_release_without_the_checkout(tmp_path):
    wheels, target, course = tmp_path / "wheels", tmp_path / "site", tmp_path / "course"
    build = tmp_path / "build"
    # build from copies, so that no build folder or egg-info lands in the checkout
    shutil.copytree(ROOT, build, ignore=shutil.ignore_patterns(".venv*", ".git", "work", "demo-output", "build",
                                                               "*.egg-info", "__pycache__", "release", "samples"))
    _pip("wheel", "-q", "--no-deps", str(build / "runtime"), str(build), "-w", str(wheels), cwd=tmp_path)
    built = sorted(p.name.split("-")[0] for p in wheels.glob("*.whl"))
    assert built == ["dyncourse", "dyncourse_instructor"], built
    _pip("install", "-q", "--no-deps", "--target", str(target), *map(str, wheels.glob("*.whl")), cwd=tmp_path)

    (course / "source").mkdir(parents=True)
    shutil.copytree(ROOT / "assignments" / "source" / "00-simulation", course / "source" / "00-simulation")
    shutil.copy(ROOT / "assignments" / "nbgrader_config.py", course / "nbgrader_config.py")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "DYNCOURSE_CHECK_DATA")}
    env.update(PYTHONPATH=str(target), DYNCOURSE_COURSE=str(course),
               PATH=f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}")
    where = subprocess.run(
        [sys.executable, "-c", "import course, autograder, dyncourse; print(course.__file__, autograder.__file__, "
                               "dyncourse.__file__)"], capture_output=True, text=True, cwd=tmp_path, env=env)
    assert where.returncode == 0, where.stderr
    assert all(Path(p).is_relative_to(target) for p in where.stdout.split()), where.stdout

    ran = subprocess.run([sys.executable, "-m", "autograder.cli", "release", "00-simulation"], capture_output=True,
                         text=True, cwd=tmp_path, env=env, timeout=600)
    assert ran.returncode == 0, ran.stdout + ran.stderr
    released = course / "release" / "00-simulation"
    assert (released / "dyncourse-checks.json").is_file()
    assert (released / "00-simulation.ipynb").is_file()
