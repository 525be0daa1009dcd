"""What one sealed run may use (:class:`Limits`) and what it produced (:class:`SandboxOutcome`)."""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["Limits", "SandboxOutcome"]


@dataclass(frozen=True)
class Limits:
    """Resource limits of one sandbox run (seconds, bytes).

    ``cell_seconds`` and ``call_seconds`` bound one cell and one exercise's calls; ``total_seconds``
    is the notebook's budget over all attempts (a rerun after a skipped cell gets what is left);
    ``disk_bytes`` is the size of the sandbox's private writable folder; ``processes`` counts
    threads too.
    """

    boot_seconds: float = 60.0
    cell_seconds: float = 20.0
    call_seconds: float = 30.0
    total_seconds: float = 120.0
    cpu_seconds: int = 150
    memory_bytes: int = 3 * 1024**3
    file_bytes: int = 32 * 1024**2
    disk_bytes: int = 64 * 1024**2
    processes: int = 256
    open_files: int = 256
    max_reruns: int = 4
    allow_unsealed: bool = False
    """Run with resource limits only where no isolation can be had (the instructor's explicit choice)."""


@dataclass
class SandboxOutcome:
    """What a sealed run produced: outputs per exercise and what went wrong where.

    Attributes
    ----------
    outputs : dict
        Exercise id -> list of per-case outputs (``{"ok": value tree}`` or ``{"error": text}``).
    missing : set
        Exercises whose function was not defined by the student's code.
    failures : dict
        Exercise id -> (status, message) for exercises that hung or crashed the interpreter.
    cell_errors : dict
        Cell index -> error text, for cells that raised.
    skipped_cells : dict
        Cell index -> why (a statement of) it was skipped: it hung or killed the interpreter.  Cells
        run statement by statement, so only the offending top-level statement is left out.
    isolation : str
        What sealed the run: see :func:`isolation_level`.
    boot_error : str or None
        Why the sandbox never got as far as the student's first cell (the interpreter or the seal failed
        to start), with the tail of what it printed; the grader reports it as an infrastructure error.
    figures : dict
        Cell index -> PNG images (bytes) of the figures the cell left open, for feedback only: checked
        as real, bounded PNGs (see :class:`FigureBox`) and never read by any check.
    figure_notes : dict
        Cell index -> why some of its figures were left out.
    """

    outputs: dict[str, list] = field(default_factory=dict)
    missing: set[str] = field(default_factory=set)
    failures: dict[str, tuple[str, str]] = field(default_factory=dict)
    cell_errors: dict[int, str] = field(default_factory=dict)
    skipped_cells: dict[int, str] = field(default_factory=dict)
    isolation: str = "none"
    boot_error: str | None = None
    figures: dict[int, list[bytes]] = field(default_factory=dict)
    figure_notes: dict[int, list[str]] = field(default_factory=dict)
