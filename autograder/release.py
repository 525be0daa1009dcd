"""``dyncourse release``: nbgrader ``generate_assignment`` on the course, into ``release/<assignment>/``."""

from __future__ import annotations

from pathlib import Path

import nbformat

from .authoring import SKIP_TAG
from .errors import StepFailed, UnknownName
from .nbgrader_course import COURSE_ROOT, api, assignment_ids

__all__ = ["finish_release", "release"]

NBCLIENT_SKIP_TAG = "skip-execution"
"""The tag nbclient's executor skips by default, so nbgrader's Validate skips those cells too."""


def _kernel_language_info() -> dict:
    # What the python3 kernel reports when JupyterLab connects: Lab writes it into the notebook's metadata,
    # and any difference from the stored value marks a just-opened notebook as unsaved.
    from ipykernel.ipkernel import IPythonKernel

    return dict(IPythonKernel.language_info)


def finish_release(folder: Path, assignment: str | None = None) -> list[Path]:
    """Make the released notebooks in ``folder`` open clean and validate quickly, and write their check data.

    * ``metadata.language_info`` becomes the one the course's kernel reports, so JupyterLab has
      nothing to write back when the kernel connects and the notebook opens without the unsaved marker;
    * demonstration cells (tagged ``dyncourse:skip``: widgets, animations, long runs) also get
      nbclient's ``skip-execution`` tag, so nbgrader's Validate, which executes the whole notebook,
      skips them as the sealed grader does.  In JupyterLab they still run as usual;
    * the public check data the notebooks' ``check()`` judges from is written beside them
      (:func:`autograder.public_checks.write_check_data`), with the check cells' released points.

    None of this touches what nbgrader checksums (sources, cell types, grade metadata).

    Parameters
    ----------
    folder : Path
        A release folder, ``release/<assignment>/``.
    assignment : str, optional
        The assignment id (default: the folder's name).

    Returns
    -------
    list of Path
        The notebooks rewritten.
    """
    info = _kernel_language_info()
    written = []
    for path in sorted(Path(folder).glob("*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        nb.metadata["language_info"] = info
        for cell in nb.cells:
            tags = cell.metadata.get("tags", [])
            if SKIP_TAG in tags and NBCLIENT_SKIP_TAG not in tags:
                cell.metadata["tags"] = [*tags, NBCLIENT_SKIP_TAG]
        nbformat.write(nb, path)
        written.append(path)
    from .public_checks import write_check_data

    write_check_data(folder, assignment or Path(folder).name)
    return written


def release(assignments=None, root: Path = COURSE_ROOT, db_url: str | None = None) -> list[Path]:
    """Release ``assignments`` (all when none is named); returns the release folders.

    Raises
    ------
    KeyError
        For an assignment that has no source folder.
    RuntimeError
        When nbgrader fails; the message carries nbgrader's log.
    """
    known = assignment_ids(root)
    chosen = list(assignments) if assignments else known
    unknown = [a for a in chosen if a not in known]
    if unknown:
        raise UnknownName(f"no source for {', '.join(unknown)}; the course has: {', '.join(known) or 'nothing'}")
    nb_api = api(root, db_url)
    out = []
    for assignment in chosen:
        result = nb_api.generate_assignment(assignment, force=True, create=True)
        if not result.get("success"):
            raise StepFailed(f"releasing {assignment} failed:\n{result.get('log', '')}\n{result.get('error', '')}")
        folder = Path(root) / "release" / assignment
        finish_release(folder)
        out.append(folder)
    return out
