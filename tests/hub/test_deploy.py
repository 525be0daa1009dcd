"""deploy/ (Zero to JupyterHub): the values parse, name the images the build script makes, and the
student image holds nothing of the instructor side.  Nothing is built or run on a cluster here."""

import re
import tempfile
from pathlib import Path

import yaml

from autograder.hub.config import FORMGRADER, write_jupyter_config
from autograder.hub.settings import DEFAULT_EXCHANGE, HubSettings

ROOT = Path(__file__).resolve().parents[2]
DEPLOY = ROOT / "deploy"
IMAGE = re.compile(r"\b(dyncourse-(?:student|instructor)):([\w.]+)")


def _built():
    """``{image: dockerfile}`` from build-images.sh's ``docker build -f FILE -t NAME:TAG`` lines."""
    text = (DEPLOY / "build-images.sh").read_text()
    tag = re.search(r"^TAG=(\S+)", text, re.M).group(1)
    out = {}
    for dockerfile, name in re.findall(r"docker build -f (\S+) -t \"\$\{REGISTRY\}([\w-]+):\$\{TAG\}\"", text):
        out[f"{name}:{tag}"] = ROOT / dockerfile
    return out


def test_values_parse_and_name_built_images():
    values = yaml.safe_load((DEPLOY / "values.yaml").read_text())
    built = _built()
    assert set(built) == {"dyncourse-student:0.2.0", "dyncourse-instructor:0.2.0"}
    assert all(f.is_file() for f in built.values())
    image = values["singleuser"]["image"]
    assert f"{image['name']}:{image['tag']}" == "dyncourse-student:0.2.0"
    named = {f"{n}:{t}" for n, t in IMAGE.findall((DEPLOY / "values.yaml").read_text())}
    named |= {f"{n}:{t}" for n, t in IMAGE.findall((DEPLOY / "formgrader.yaml").read_text())}
    assert named <= set(built) and "dyncourse-instructor:0.2.0" in named
    compile(values["hub"]["extraConfig"]["dyncourse"], "extraConfig", "exec")
    roles = values["hub"]["loadRoles"]
    assert [r["groups"] for r in roles.values() if f"access:services!service={FORMGRADER}" in r["scopes"]] == \
        [["instructors"]]
    assert FORMGRADER in values["hub"]["services"]
    mounts = values["singleuser"]["storage"]["extraVolumeMounts"]
    assert str(DEFAULT_EXCHANGE) in [m["mountPath"] for m in mounts]
    list(yaml.safe_load_all((DEPLOY / "formgrader.yaml").read_text()))


def _copies(dockerfile):
    sources = []
    for line in dockerfile.read_text().splitlines():
        if line.startswith("COPY "):
            sources += line.split()[1:-1]
    return sources


def test_student_image_copies_no_instructor_side():
    built = _built()
    student = _copies(built["dyncourse-student:0.2.0"])
    assert student and all((ROOT / s).exists() for s in student)
    assert not [s for s in student if s.split("/")[0] in ("course", "autograder", "assignments", "pyproject.toml")]
    instructor = _copies(built["dyncourse-instructor:0.2.0"])
    assert all((ROOT / s).exists() for s in instructor)
    assert {"autograder", "course"} <= set(instructor)


def test_image_jupyter_config_is_what_the_hub_writes():
    with tempfile.TemporaryDirectory() as tmp:
        st = HubSettings(state=Path(tmp), exchange=DEFAULT_EXCHANGE)
        for group in ("students", "instructors"):
            made = write_jupyter_config(st, group)
            for f in (p for p in made.rglob("*") if p.is_file()):
                assert (DEPLOY / "jupyter" / group / f.relative_to(made)).read_text() == f.read_text(), f
