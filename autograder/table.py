"""Plain-text tables of grades for the terminal."""

from __future__ import annotations

__all__ = ["grade_table"]


def grade_table(rows: list[dict]) -> str:
    """Students down, assignments across: auto-graded score / maximum, and ``*`` where work is manual."""
    students = sorted({r["student_id"] for r in rows})
    assignments = sorted({r["assignment"] for r in rows})
    cells: dict[tuple[str, str], list] = {}
    for r in rows:
        acc = cells.setdefault((r["student_id"], r["assignment"]), [0.0, 0.0, False, set()])
        if r["status"] == "manual":
            acc[2] = True
            continue
        acc[0] += float(r["score"] or 0)
        acc[1] += float(r["max_score"])
        if r["status"] not in ("passed", "partial", "failed"):
            acc[3].add(r["status"])
    header = ["student"] + assignments + ["total"]
    body = []
    for s in students:
        line, got, top = [s], 0.0, 0.0
        for a in assignments:
            if (s, a) not in cells:
                line.append("-")
                continue
            g, t, manual, odd = cells[(s, a)]
            got, top = got + g, top + t
            line.append(f"{g:g}/{t:g}" + ("*" if manual else "") + (f" ({','.join(sorted(odd))})" if odd else ""))
        line.append(f"{got:g}/{top:g}")
        body.append(line)
    widths = [max(len(row[i]) for row in [header, *body]) for i in range(len(header))]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths)
    out = [fmt.format(*header), fmt.format(*["-" * w for w in widths])]
    out += [fmt.format(*row) for row in body]
    out.append("* written answers wait for a person (formgrader); statuses in brackets: error, missing, "
               "timeout, crashed, tampered")
    return "\n".join(out)
