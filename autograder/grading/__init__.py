"""The grading pipeline: a folder of submissions in, gradebook, ``grades.csv`` and feedback out.

``grade_assignment`` takes nbgrader's layout (``SUBMISSIONS/<student_id>/<assignment>/<nb>.ipynb``) and
an output folder that it makes into an nbgrader course root (``source/``, ``release/``,
``submitted/``, ``autograded/``, ``feedback/``, ``gradebook.db``).  Submissions are graded in parallel,
each in a worker process of its own (forked for it, so a worker that dies is known to have died on
that submission); each worker runs the student's code sealed (:mod:`autograder.sandbox`) and judges
the outputs (:mod:`autograder.checks`).  A worker that dies is retried once, then its submission is
marked ``crashed``; a worker that fails with an error marks its submission ``error`` and leaves it
to be graded again on the next run.  Only the main process writes: the autograded notebooks, then
the gradebook (one transaction per submission), then a ledger entry.  A rerun after an interruption
skips submissions whose ledger entry matches their files, so it finishes the rest and gives the same
grades.  A second grader on the same output folder is refused while the first holds the lock.

No submission can stop the run: a commit that fails records that submission as ``error`` (to be
graded again), a folder whose name is not UTF-8 is refused with an error row, and a failure of the
grading machinery itself (the sandbox did not start, a worker could not be started) is retried and
then recorded as ``not graded``, never as the student's result.  Workers have a memory limit of
their own (:data:`WORKER_MEMORY_BYTES`).  Ids and messages are printed and written through
:mod:`autograder.safe_text`.

The package, one idea a module: :mod:`~autograder.grading.run` (a run), :mod:`~autograder.grading.pool`
(the worker processes), :mod:`~autograder.grading.dask_pool` (the same workers on a Dask cluster,
``grade_assignment(..., scheduler=ADDRESS)``), :mod:`~autograder.grading.one_submission` (what a worker does),
:mod:`~autograder.grading.autograded` (the notebook feedback and formgrader show),
:mod:`~autograder.grading.ledger` (recording), :mod:`~autograder.grading.feedback` (the pages),
:mod:`~autograder.grading.output_course` (the output folder as a course), :mod:`~autograder.grading.report`
(what a run reports) and :mod:`~autograder.grading.faults` (faults injected by the robustness tests).
"""

from __future__ import annotations

from .ledger import ledger_rows
from .one_submission import grade_submission
from .output_course import prepare_course
from .pool import WORKER_MEMORY_BYTES
from .report import CSV_COLUMNS, NOT_GRADED, GraderBusy, GradeReport, InfrastructureError
from .run import grade_assignment

__all__ = ["CSV_COLUMNS", "NOT_GRADED", "WORKER_MEMORY_BYTES", "GradeReport", "GraderBusy", "InfrastructureError",
           "grade_assignment", "grade_submission", "ledger_rows", "prepare_course"]
