"""The output folder as an nbgrader course: the assignment released into it, and its private seed."""

from __future__ import annotations

import hashlib
import os
import secrets
import shutil
from pathlib import Path

from ..errors import NotFound, StepFailed
from ..gradebook_db import display_url
from ..nbgrader_course import COURSE_ROOT, api, db_url_for, write_output_config
from ..safe_text import scrub_surrogates

__all__ = ["atomic_write", "prepare_course", "private_seed"]


def _digest_dir(path: Path) -> str:
    h = hashlib.sha256()
    for f in sorted(p for p in Path(path).rglob("*") if p.is_file()):
        h.update(str(f.relative_to(path)).encode())
        h.update(f.read_bytes())
    return h.hexdigest()


def prepare_course(assignment: str, out: Path, *, source_root: Path = COURSE_ROOT,
                   db_url: str | None = None) -> Path:
    """Make ``out`` an nbgrader course holding ``assignment``, released and in the gradebook.

    Returns the folder of released notebooks.
    """
    src = Path(source_root) / "source" / assignment
    if not src.is_dir():
        raise NotFound(f"no source for assignment {assignment!r} in {src.parent}")
    state = out / ".dyncourse"
    state.mkdir(parents=True, exist_ok=True)
    write_output_config(out, db_url)  # so that `nbgrader export` there keeps off our grades.csv
    # A release is made into one gradebook: another (a new --db) needs the assignment put into it too.  The
    # folder's own SQLite gradebook is named as such, not by path, so a copied output folder stays released.
    url = db_url or db_url_for(out)
    digest = f"{_digest_dir(src)} {'own gradebook' if url == db_url_for(out) else display_url(url)}"
    stamp = state / f"{assignment}.source-sha256"
    release = out / "release" / assignment
    if stamp.exists() and stamp.read_text() == digest and release.is_dir():
        return release
    dest = out / "source" / assignment
    if dest.exists():
        shutil.rmtree(dest)
    shutil.copytree(src, dest, ignore=shutil.ignore_patterns(".ipynb_checkpoints", "__pycache__"))
    result = api(out, db_url).generate_assignment(assignment, force=True, create=True)
    if not result.get("success"):
        raise StepFailed(f"nbgrader generate_assignment failed for {assignment}:\n{result.get('log', '')}"
                           f"\n{result.get('error', '')}")
    from ..release import finish_release  # the same release files as `dyncourse release` writes

    finish_release(release)
    stamp.write_text(digest)
    return release


def private_seed(out: Path) -> int:
    path = out / ".dyncourse" / "seed"
    if not path.exists():
        from ..public_checks import PUBLIC_SEED

        seed = PUBLIC_SEED
        while seed == PUBLIC_SEED:  # the private cases must never be the public ones students have
            seed = secrets.randbelow(2**31)
        atomic_write(path, str(seed))
    return int(path.read_text())


def atomic_write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(tmp, "w", encoding="utf-8") as fh:
        # a lone surrogate (a notebook can hold "\udcff") has no UTF-8 form: U+FFFD takes its place
        fh.write(scrub_surrogates(text))
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)
