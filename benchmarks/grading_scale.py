"""Grading at scale: a class of N submissions (default 2,000) on one worker, two workers and a Dask cluster.

Run as a script: ``python benchmarks/grading_scale.py [--students 2000] [--assignment 00-simulation]``
(``--configs two`` runs some of the three: ``one``, ``two``, ``dask``).  It makes the class from the
shipped samples (``assignments/samples/*/ASSIGNMENT``), cycling through
them with a variation per student (a comment naming the student in each solution cell, so that every
submission's digest is its own and nothing is served from the ledger), and grades it three times from
the same prepared output folder, sealed, without feedback:

1. one local worker (``workers=1``);
2. two local workers (``workers=2``);
3. a Dask ``LocalCluster`` of two worker processes (one thread each), through ``scheduler=``.

For each it reports submissions per minute, the peak resident memory of the grader's own process (with
the cluster: the scheduler too, which runs in it) and of the largest worker, the instructor process's
CPU seconds per submission (what it spends recording results: the ledger, the gradebook's writes, the
scheduling; the memory sampler's own thread taken off), and the scaling efficiency against one
worker.  Feedback, which stays on the instructor's machine, is timed on a sample of the graded
students (``--feedback-sample``).  From these it projects the hours for 12,000 submissions on N
machines of this kind and says what binds first.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import sys
import tempfile
import threading
import time
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "benchmarks")]

SAMPLES = ROOT / "assignments" / "samples"
COURSE_SUBMISSIONS = 12_000


def build_class(assignment: str, subs: Path, n: int) -> list[str]:
    """``n`` submissions of ``assignment`` under ``subs``, each a sample with its own variation."""
    samples = sorted(p for p in SAMPLES.glob(f"*/{assignment}") if p.is_dir())
    if not samples:
        raise SystemExit(f"no shipped samples of {assignment} under {SAMPLES}")
    files = {s: {p.name: p.read_bytes() for p in sorted(s.iterdir()) if p.is_file()} for s in samples}
    students = []
    for i in range(n):
        sample = samples[i % len(samples)]
        student = f"s{i:05d}-{sample.parent.name}"
        folder = subs / student / assignment
        folder.mkdir(parents=True)
        for name, data in files[sample].items():
            (folder / name).write_bytes(_varied(data, student) if name.endswith(".ipynb") else data)
        students.append(student)
    return students


def _varied(data: bytes, student: str) -> bytes:
    """A notebook with a comment naming ``student`` in each solution cell; a sample that is not JSON stays broken."""
    try:
        nb = nbformat.reads(data.decode("utf-8"), as_version=4)
    except Exception:  # noqa: BLE001 - a broken notebook among the samples: the class keeps it, varied
        return data + f"\n# submitted by {student}\n".encode()
    for cell in nb.cells:
        if cell.cell_type == "code" and cell.metadata.get("nbgrader", {}).get("solution"):
            cell.source = f"{cell.source}\n# submitted by {student}"
    return nbformat.writes(nb).encode("utf-8")


class Sampler(threading.Thread):
    """Peak resident memory of this process and of its direct children (the grading workers), sampled.

    Only resident sizes (``/proc/PID/statm``), a few reads per sample: the tree-wide PSS of
    ``grading_under_load.py`` walks every process's page tables, and sampled five times a second it
    took a fifth of a core from a class of thousands.  The thread's own CPU time is kept, to take off
    the grader's.
    """

    def __init__(self, period: float = 0.2):
        super().__init__(daemon=True)
        import psutil

        self.me = psutil.Process()
        self.period = period
        self.peak_self = self.peak_worker = 0
        self.cpu = 0.0
        self.done = threading.Event()

    def run(self):
        import psutil

        try:
            while not self.done.is_set():
                try:
                    self.peak_self = max(self.peak_self, self.me.memory_info().rss)
                    workers = self.me.children(recursive=False)
                except psutil.Error:
                    workers = []
                for worker in workers:
                    try:
                        self.peak_worker = max(self.peak_worker, worker.memory_info().rss)
                    except psutil.Error:
                        pass
                self.done.wait(self.period)
        finally:
            self.cpu = time.thread_time()


def grade(assignment: str, subs: Path, out: Path, *, workers: int | None = None, scheduler: str | None = None,
          cluster=None) -> dict:
    from autograder.grading import grade_assignment

    sampler = Sampler()
    sampler.start()
    cpu0 = resource.getrusage(resource.RUSAGE_SELF)
    t0 = time.monotonic()
    report = grade_assignment(assignment, subs, out, workers=workers, scheduler=scheduler, feedback=False)
    seconds = time.monotonic() - t0
    cpu1 = resource.getrusage(resource.RUSAGE_SELF)
    sampler.done.set()
    sampler.join()
    cpu = (cpu1.ru_utime + cpu1.ru_stime) - (cpu0.ru_utime + cpu0.ru_stime) - sampler.cpu
    n = len(report.graded) + len(report.not_graded)
    worker_rss = sampler.peak_worker
    if cluster is not None:  # the cluster's workers are the nanny's children, not the grader's
        worker_rss = max([worker_rss, *_peak_of(cluster)])
    return {"n": n, "graded": len(report.graded), "seconds": seconds, "per_minute": n / seconds * 60,
            "grader_rss": sampler.peak_self, "worker_rss": worker_rss,
            "grader_cpu_per_submission": cpu / max(n, 1)}


def _peak_of(cluster) -> list[int]:
    """Peak resident memory of each Dask worker process (the kernel keeps it: VmHWM)."""
    peaks = []
    for info in cluster.scheduler_info["workers"].values():
        pid = info.get("pid")
        try:
            with open(f"/proc/{pid}/status") as fh:
                for line in fh:
                    if line.startswith("VmHWM:"):
                        peaks.append(int(line.split()[1]) * 1024)
        except (OSError, TypeError, ValueError):
            continue
    return peaks


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--students", type=int, default=2000)
    parser.add_argument("--assignment", default="00-simulation")
    parser.add_argument("--feedback-sample", type=int, default=40, help="students whose feedback is timed")
    parser.add_argument("--configs", default="one,two,dask",
                        help="which of the three to run, comma-separated: one, two (local workers), dask")
    parser.add_argument("--keep", action="store_true")
    args = parser.parse_args(argv)
    configs = {c.strip() for c in args.configs.split(",") if c.strip()}
    if not configs or configs - {"one", "two", "dask"}:
        parser.error("--configs takes one, two and dask")
    os.environ.setdefault("MPLBACKEND", "Agg")

    from autograder.grading import prepare_course
    from autograder.grading.feedback import write_feedback

    work = Path(tempfile.mkdtemp(prefix="dyncourse-scale-"))
    try:
        subs = work / "submissions"
        t0 = time.monotonic()
        students = build_class(args.assignment, subs, args.students)
        print(f"{len(students)} submissions of {args.assignment} from {len({s.rsplit('-', 1)[1] for s in students})} "
              f"samples, made in {time.monotonic() - t0:.0f} s; {os.cpu_count()} cores; "
              f"load average {os.getloadavg()[0]:.1f}")
        template = work / "template"
        prepare_course(args.assignment, template)

        def fresh(name: str) -> Path:
            out = work / name
            shutil.copytree(template, out, symlinks=True)
            return out

        results = {}
        if "one" in configs:
            results["1 local worker"] = grade(args.assignment, subs, fresh("out-1"), workers=1)
        if "two" in configs:
            results["2 local workers"] = grade(args.assignment, subs, fresh("out-2"), workers=2)
        if "dask" in configs:
            from distributed import LocalCluster

            with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                              dashboard_address=None) as cluster:
                results["LocalCluster, 2 processes"] = grade(args.assignment, subs, fresh("out-dask"),
                                                             scheduler=cluster.scheduler_address, cluster=cluster)
        out_fb = next(work / name for name in ("out-2", "out-1", "out-dask") if (work / name).is_dir())
        sample = students[: args.feedback_sample]
        t0 = time.monotonic()
        write_feedback(out_fb, args.assignment, sample, f"sqlite:///{out_fb / 'gradebook.db'}", 2)
        feedback_per_minute = len(sample) / (time.monotonic() - t0) * 60

        one = results.get("1 local worker", {}).get("per_minute")
        print(f"\n  {'':<28}{'per minute':>11}{'efficiency':>12}{'grader MiB':>12}{'worker MiB':>12}"
              f"{'grader CPU/sub':>16}")
        for label, r in results.items():
            k = 1 if label.startswith("1 ") else 2
            efficiency = f"{r['per_minute'] / (k * one):>12.2f}" if one else f"{'(no 1)':>12}"
            print(f"  {label:<28}{r['per_minute']:>11.1f}{efficiency}"
                  f"{r['grader_rss'] / 2**20:>12.0f}{r['worker_rss'] / 2**20:>12.0f}"
                  f"{r['grader_cpu_per_submission'] * 1000:>13.0f} ms")
        print(f"  feedback pages (2 local processes, {len(sample)} students): {feedback_per_minute:.1f} per minute")
        if "2 local workers" not in results:
            print("\n  (no projection: it is made from the two-local-worker run)")
            print("\n" + json.dumps({**results, "feedback_per_minute": feedback_per_minute}))
            return 0

        machine = results["2 local workers"]["per_minute"]  # one 2-core machine, local workers
        cluster_eff = (results["LocalCluster, 2 processes"]["per_minute"] / machine
                       if "LocalCluster, 2 processes" in results else 1.0)
        instructor_cpu = max(r["grader_cpu_per_submission"] for r in results.values())
        instructor_limit = 60.0 / instructor_cpu if instructor_cpu > 0 else float("inf")
        print(f"\n  projection for {COURSE_SUBMISSIONS:,} submissions (machines like this one, on Dask at the "
              f"{'measured' if 'LocalCluster, 2 processes' in results else 'assumed (no cluster run)'} "
              f"{cluster_eff:.2f} of a local run; the instructor's process records at most "
              f"{instructor_limit:.0f} per minute at {instructor_cpu * 1000:.0f} ms of its CPU each):")
        for n_machines in (1, 2, 4, 8, 16, 32, 64):
            rate = machine if n_machines == 1 else min(n_machines * machine * cluster_eff, instructor_limit)
            binds = "the machines" if n_machines * machine * cluster_eff < instructor_limit else \
                "the instructor's process (ledger, gradebook, scheduler)"
            print(f"    {n_machines:>3} machine(s): {COURSE_SUBMISSIONS / rate / 60:6.2f} h grading "
                  f"({rate:7.0f} per minute; bound by {binds}); feedback on the instructor's machine: "
                  f"{COURSE_SUBMISSIONS / feedback_per_minute / 60:.2f} h more unless spread too")
        summary = dict(results)
        summary["feedback_per_minute"] = feedback_per_minute
        print("\n" + json.dumps(summary))
        return 0
    finally:
        if args.keep:
            print(f"kept {work}")
        else:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    raise SystemExit(main())
