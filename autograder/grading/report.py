"""What a grading run reports: the rows' columns, its summary (:class:`GradeReport`) and its errors."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..safe_text import printable_name

__all__ = ["CSV_COLUMNS", "NOT_GRADED", "GradeReport", "GraderBusy", "InfrastructureError"]


CSV_COLUMNS = ["student_id", "assignment", "notebook", "exercise", "score", "max_score", "status", "message"]
NOT_GRADED = "not graded"
"""Status of the rows of a submission the grading machinery failed on (it is graded on the next run)."""


class InfrastructureError(RuntimeError):
    """The grading machinery failed on a submission (the sandbox did not start): not the student's result."""


class GraderBusy(RuntimeError):
    """Another grader holds the output folder."""


@dataclass
class GradeReport:
    """Summary of a grading run."""

    assignment: str
    out: Path
    graded: list[str] = field(default_factory=list)
    resumed: list[str] = field(default_factory=list)
    rows: list[dict] = field(default_factory=list)
    seconds: float = 0.0
    not_graded: list[str] = field(default_factory=list)
    """Submissions recorded as not graded (grading machinery failed, or the grader erred): rerun to grade."""
    refused: list[str] = field(default_factory=list)
    """Submission folders refused unread (their name cannot be a student id), as printable names."""

    @property
    def done(self) -> int:
        """Submissions accounted for in this run: graded, unchanged, refused or not graded."""
        return len(self.graded) + len(self.resumed) + len(self.not_graded) + len(self.refused)

    def summary(self) -> str:
        """One line for the end of ``dyncourse grade``: counts, time, rate, and what is left to do."""
        rate = len(self.graded) / self.seconds * 60 if self.seconds and self.graded else 0.0
        text = (f"{self.done} submissions ({len(self.resumed)} unchanged, skipped) in {self.seconds:.1f} s"
                + (f", {rate:.0f} per minute" if rate else "") + f"; grades in {self.out / 'grades.csv'}")
        if self.refused:
            text += (f"\n{len(self.refused)} folder(s) refused (the name is not a usable student id): "
                     + ", ".join(self.refused))
        if self.not_graded:
            text += (f"\n{len(self.not_graded)} submission(s) NOT GRADED (the grading machinery failed on "
                     f"them; see their rows): " + ", ".join(printable_name(s) for s in self.not_graded)
                     + "; run `dyncourse grade` again to grade them")
        return text

    def totals(self) -> dict[str, tuple[float, float]]:
        """Student -> (auto score, max auto score) over the auto-graded exercises."""
        out: dict[str, list[float]] = {}
        for row in self.rows:
            acc = out.setdefault(row["student_id"], [0.0, 0.0])
            if row["status"] != "manual":
                acc[0] += float(row["score"] or 0)
                acc[1] += float(row["max_score"])
        return {k: (v[0], v[1]) for k, v in out.items()}
