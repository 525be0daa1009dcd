"""The program that runs inside the sealed sandbox: student code in, plain data out.

It is copied into the sandbox's throw-away working directory and run as ``python -I -S child.py`` (the
rest of ``autograder`` is hidden from it).  Before the student's code runs it imports only the standard
library and the student runtime's :mod:`dyncourse.values` (standard library only as well), from the
copy of the runtime staged beside it.

Protocol: the job (JSON) arrives on stdin; reports go out as JSON lines on the file descriptor named in the job::

    {"ev": "ready"}
    {"ev": "cell_start", "i": 2, "j": 0, "line": 1}   (one per top-level statement of the cell)
    {"ev": "figure", "i": 2, "png": "<base64>"}        (one per figure the cell left open; see _send_figures)
    {"ev": "cell_end", "i": 2, "error": null}
    {"ev": "call_start", "ex": "pendulum_rhs"}
    {"ev": "result", "ex": "pendulum_rhs", "outputs": [<value tree>, ...]}
    {"ev": "done"}

Nothing here decides a score: a student who forges these lines can only claim outputs, which the
grader compares with its own reference values.  Values are encoded as *value trees* (see
:func:`encode`) so that foreign objects never leave the sandbox: an object that pretends to be a
number arrives at the grader as ``{"x": "<type name>"}``.
"""

from __future__ import annotations

import json
import os
import sys


def strip_magics(source: str) -> str:
    """Drop IPython magics and shell escapes, which mean nothing outside a kernel."""
    lines = source.splitlines()
    if lines and lines[0].lstrip().startswith("%%"):
        return ""
    kept = []
    for line in lines:
        stripped = line.lstrip()
        if stripped.startswith(("%", "!")) or stripped.endswith("?") and stripped[:-1].isidentifier():
            kept.append(line[: len(line) - len(stripped)] + "pass")
        else:
            kept.append(line)
    return "\n".join(kept)


def _statements(source: str, filename: str) -> list:
    """The cell's top-level statements, each compiled on its own: ``[(line, code), ...]``.

    Run one by one, so that a statement that hangs or kills the interpreter can be skipped alone
    (a ``def`` before a runaway loop in the same cell still counts).  Compiled as the student wrote
    them: with the cell's own ``__future__`` imports and none of this file's.
    """
    import __future__

    import ast

    tree = ast.parse(source, filename)
    flags, out = 0, []
    for node in tree.body:
        if isinstance(node, ast.ImportFrom) and node.module == "__future__":
            for alias in node.names:
                feature = getattr(__future__, alias.name, None)
                flags |= getattr(feature, "compiler_flag", 0)
        module = ast.Module(body=[node], type_ignores=[])
        out.append((node.lineno, compile(module, filename, "exec", flags=flags, dont_inherit=True)))
    return out


def _describe(exc: BaseException) -> str:
    text = str(exc)
    if len(text) > 300:
        text = text[:300] + "..."
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def _send_figures(report: _Reporter, i: int, budget: dict) -> None:
    """Render every figure the student left open in pyplot as PNG, report it for cell ``i``, close it.

    What the inline backend of a kernel does after each cell, with the backend the sandbox sets
    (``MPLBACKEND=Agg``), so that feedback can show the student's plots; nothing is drawn unless the
    student's code imported ``matplotlib.pyplot``.  At most ``budget["left"]`` figures are rendered in a
    notebook (the grader keeps no more), each at ``budget["dpi"]``, no wider or taller than
    ``budget["pixels"]`` and, drawn smaller once if need be, within ``budget["bytes"]``; the rest are
    closed unrendered and reported without an image.  The grader
    checks every image again: these reports are the student's to forge, and never count for a score.
    """
    plt = sys.modules.get("matplotlib.pyplot")
    if plt is None:
        return
    try:
        numbers = list(plt.get_fignums())
    except BaseException:  # noqa: BLE001 - whatever the student did to pyplot, the cells go on
        return
    for number in numbers:
        png = None
        try:
            fig = plt.figure(number)
            if budget["left"] > 0:
                budget["left"] -= 1
                png = _figure_png(fig, budget["dpi"], budget["pixels"], budget["bytes"])
        except BaseException:  # noqa: BLE001 - a figure that cannot be drawn is left out
            png = None
        finally:
            try:
                plt.close(number)
            except BaseException:  # noqa: BLE001
                pass
        report.send(ev="figure", i=i, png=png)


def _figure_png(fig, dpi: float, pixels: int, limit: int) -> str | None:
    """``fig`` as base64 PNG at ``dpi``, scaled down to fit ``pixels`` a side and, once, ``limit`` bytes."""
    import base64
    import io

    width, height = (float(x) for x in fig.get_size_inches())
    largest = max(width, height) * dpi
    if not largest > 0:
        return None
    if largest > pixels:
        dpi = dpi * pixels / largest
    data = b""
    for _ in range(2):  # a dense plot over the size bound is drawn again, smaller
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png", dpi=dpi)
        data = buffer.getvalue()
        if len(data) <= limit:
            break
        dpi *= 0.9 * (limit / len(data)) ** 0.5
    return base64.b64encode(data).decode("ascii")


class _Reporter:
    def __init__(self, fd: int):
        self._fd = fd

    def send(self, **message) -> None:
        data = (json.dumps(message, allow_nan=True) + "\n").encode()
        view = memoryview(data)
        while view:
            n = os.write(self._fd, view)
            view = view[n:]


def _seal(job: dict) -> None:
    """Hide what graded code must not see, give it a private writable folder, drop privileges.

    Hiding and mounting happen only when this process is root of its mount namespace: real root
    under the grader's ``unshare --mount``, or the owner of a fresh user namespace (``unshare --user
    --map-root-user``) for a grader without root.  Then every capability goes (the bounding set
    too), the user id changes where the namespace has one to change to, no-new-privileges is set
    (setuid files and file capabilities grant nothing) and a seccomp filter denies the system calls
    grading never needs, so graded code can neither lift the covers nor reach the kernel's rarer
    interfaces.  After the user id changes the kernel forgets the death signal ``unshare`` gave us,
    so it is set again: if the grader dies, so does this process and with it the whole PID namespace.
    """
    seal = job.get("seal") or {}
    root = os.geteuid() == 0
    if seal.get("hide") is not None and root:
        hide_paths(seal["hide"], seal.get("stash", "/run"), files=seal.get("cover_files", ()))
    scratch = seal.get("scratch")
    if scratch and scratch.get("mount") and root:
        owner = f",uid={seal['uid']},gid={seal['gid']}" if seal.get("uid") is not None else ""
        _mount("none", scratch["path"], "tmpfs", _MS_NOSUID | _MS_NODEV,
               f"size={int(scratch['size'])},nr_inodes=20000,mode=0700{owner}")
    if seal.get("rlimits"):
        import resource

        for name, value in seal["rlimits"].items():
            lim = getattr(resource, name)
            resource.setrlimit(lim, (value, value))
    if seal.get("hide") is not None and root:
        _drop_capabilities(seal.get("uid"), seal.get("gid"))
    _prctl(_PR_SET_NO_NEW_PRIVS, 1)
    install_seccomp_filter()
    if scratch:
        os.chdir(scratch["path"])


_libc_handle = None


def _libc():
    global _libc_handle
    if _libc_handle is None:
        import ctypes

        _libc_handle = ctypes.CDLL(None, use_errno=True)
    return _libc_handle


def _prctl(option: int, arg2: int = 0, arg3: int = 0) -> None:
    import ctypes

    libc = _libc()
    libc.prctl.argtypes = [ctypes.c_int, ctypes.c_ulong, ctypes.c_ulong, ctypes.c_ulong, ctypes.c_ulong]
    if libc.prctl(option, arg2, arg3, 0, 0) != 0:
        err = ctypes.get_errno()
        raise OSError(err, f"prctl({option}): {os.strerror(err)}")


_PR_SET_PDEATHSIG, _PR_SET_SECCOMP, _PR_CAPBSET_DROP, _PR_SET_SECUREBITS = 1, 22, 24, 28
_PR_SET_NO_NEW_PRIVS, _PR_CAP_AMBIENT, _PR_CAP_AMBIENT_CLEAR_ALL = 38, 47, 4
# SECBIT_NOROOT (+ locked): uid 0 gains no capability at execve (the user-namespace case, where the
# sandbox stays uid 0 of its namespace); KEEP_CAPS locked off; no ambient capability can be raised.
_SECUREBITS = (1 << 0) | (1 << 1) | (1 << 5) | (1 << 6) | (1 << 7)


def _drop_capabilities(uid, gid) -> None:
    """Give up every capability for good: bounding set, securebits, ambient, then the user id and the sets."""
    import ctypes

    with open("/proc/sys/kernel/cap_last_cap") as fh:
        last = int(fh.read())
    for cap in range(last + 1):
        _prctl(_PR_CAPBSET_DROP, cap)
    _prctl(_PR_SET_SECUREBITS, _SECUREBITS)
    _prctl(_PR_CAP_AMBIENT, _PR_CAP_AMBIENT_CLEAR_ALL)
    if uid is not None:
        os.setgroups([])
        os.setgid(gid)
        os.setuid(uid)
        _die_with_parent()

    class Header(ctypes.Structure):
        _fields_ = [("version", ctypes.c_uint32), ("pid", ctypes.c_int)]

    class Data(ctypes.Structure):
        _fields_ = [("effective", ctypes.c_uint32), ("permitted", ctypes.c_uint32),
                    ("inheritable", ctypes.c_uint32)]

    header, data = Header(0x20080522, 0), (Data * 2)()  # _LINUX_CAPABILITY_VERSION_3: two 32-bit words
    if _libc().capset(ctypes.byref(header), data) != 0:
        err = ctypes.get_errno()
        raise OSError(err, f"capset: {os.strerror(err)}")


def _die_with_parent() -> None:
    import signal

    _prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL))


# ---------------------------------------------------------------------------------------------
# The seccomp filter: a classic BPF program, built here so that no binding to libseccomp is needed.

_AUDIT_ARCH = {"x86_64": 0xC000003E, "aarch64": 0xC00000B7}
_ARCH_INDEX = {"x86_64": 0, "aarch64": 1}
DENIED_SYSCALLS = {  # name: (x86_64, aarch64) -- none of them is needed to run numpy, scipy and a student's function
    "ptrace": (101, 117), "process_vm_readv": (310, 270), "process_vm_writev": (311, 271),
    "pidfd_getfd": (438, 438), "kcmp": (312, 272),
    "mount": (165, 40), "umount2": (166, 39), "pivot_root": (155, 41), "chroot": (161, 51),
    "mount_setattr": (442, 442), "open_tree": (428, 428), "move_mount": (429, 429), "fsopen": (430, 430),
    "fsconfig": (431, 431), "fsmount": (432, 432), "fspick": (433, 433),
    "unshare": (272, 97), "setns": (308, 268),
    "keyctl": (250, 219), "add_key": (248, 217), "request_key": (249, 218),
    "bpf": (321, 280), "perf_event_open": (298, 241), "userfaultfd": (323, 282),
    "io_uring_setup": (425, 425), "io_uring_enter": (426, 426), "io_uring_register": (427, 427),
    "kexec_load": (246, 104), "kexec_file_load": (320, 294), "init_module": (175, 105),
    "finit_module": (313, 273), "delete_module": (176, 106), "reboot": (169, 142),
    "swapon": (167, 224), "swapoff": (168, 225), "acct": (163, 89), "quotactl": (179, 60),
    "settimeofday": (164, 170), "clock_settime": (227, 112), "clock_adjtime": (305, 266), "adjtimex": (159, 171),
    "sethostname": (170, 161), "setdomainname": (171, 162), "vhangup": (153, 58),
    "open_by_handle_at": (304, 265), "name_to_handle_at": (303, 264), "lookup_dcookie": (212, 18),
    "fanotify_init": (300, 262), "iopl": (172, None), "ioperm": (173, None),
}
_CLONE = (56, 220)
_CLONE3 = 435
# CLONE_NEWNS | NEWCGROUP | NEWUTS | NEWIPC | NEWUSER | NEWPID | NEWNET: clone() may not make namespaces either.
_CLONE_NAMESPACE_FLAGS = 0x00020000 | 0x02000000 | 0x04000000 | 0x08000000 | 0x10000000 | 0x20000000 | 0x40000000
_X32_SYSCALL_BIT = 0x40000000
_RET_ALLOW, _RET_ERRNO = 0x7FFF0000, 0x00050000
_LD_W_ABS, _JEQ_K, _JGE_K, _JSET_K, _RET_K = 0x20, 0x15, 0x35, 0x45, 0x06


def seccomp_program(machine: str) -> list[tuple[int, int, int, int]]:
    """The filter for ``machine`` (``os.uname().machine``) as ``(code, jt, jf, k)`` BPF instructions.

    Denied calls fail with ``EPERM``; ``clone3`` fails with ``ENOSYS`` (its flags sit in memory,
    where a filter cannot read them), so that the C library falls back to ``clone``, whose flags
    are checked: no new namespace.  A call made through another architecture's convention (x86's
    ``int 0x80``, the x32 ABI) is denied as a whole.
    """
    if machine not in _AUDIT_ARCH:
        raise OSError(f"no seccomp filter is defined for the {machine} architecture")
    col = _ARCH_INDEX[machine]
    denied = sorted({nums[col] for nums in DENIED_SYSCALLS.values() if nums[col] is not None})
    # Symbolic program: jumps name labels, resolved to relative offsets below.
    prog = [("ld", 4), ("jeq", _AUDIT_ARCH[machine], None, "deny"), ("ld", 0)]
    if machine == "x86_64":
        prog.append(("jge", _X32_SYSCALL_BIT, "deny", None))
    prog += [("jeq", _CLONE3, "nosys", None), ("jeq", _CLONE[col], "clone", None)]
    prog += [("jeq", nr, "deny", None) for nr in denied]
    prog += [("ret", _RET_ALLOW), ("label", "clone"), ("ld", 16),
             ("jset", _CLONE_NAMESPACE_FLAGS, "deny", None), ("ret", _RET_ALLOW),
             ("label", "deny"), ("ret", _RET_ERRNO | 1), ("label", "nosys"), ("ret", _RET_ERRNO | 38)]
    labels, n = {}, 0
    for ins in prog:
        if ins[0] == "label":
            labels[ins[1]] = n
        else:
            n += 1
    out = []
    for ins in prog:
        if ins[0] == "label":
            continue
        here = len(out)

        def rel(target, here=here):
            return 0 if target is None else labels[target] - here - 1

        if ins[0] == "ld":
            out.append((_LD_W_ABS, 0, 0, ins[1]))
        elif ins[0] == "ret":
            out.append((_RET_K, 0, 0, ins[1]))
        else:
            code = {"jeq": _JEQ_K, "jge": _JGE_K, "jset": _JSET_K}[ins[0]]
            out.append((code, rel(ins[2]), rel(ins[3]), ins[1]))
    assert all(0 <= jt < 256 and 0 <= jf < 256 for _, jt, jf, _ in out)
    return out


def install_seccomp_filter() -> None:
    """Install :func:`seccomp_program` for this machine on this process and everything it starts."""
    import ctypes

    class SockFilter(ctypes.Structure):
        _fields_ = [("code", ctypes.c_uint16), ("jt", ctypes.c_uint8), ("jf", ctypes.c_uint8),
                    ("k", ctypes.c_uint32)]

    class SockFprog(ctypes.Structure):
        _fields_ = [("len", ctypes.c_ushort), ("filter", ctypes.POINTER(SockFilter))]

    program = seccomp_program(os.uname().machine)
    filters = (SockFilter * len(program))(*[SockFilter(*ins) for ins in program])
    fprog = SockFprog(len(program), filters)
    libc = _libc()
    libc.prctl.argtypes = [ctypes.c_int, ctypes.c_ulong, ctypes.c_void_p, ctypes.c_ulong, ctypes.c_ulong]
    if libc.prctl(_PR_SET_SECCOMP, 2, ctypes.addressof(fprog), 0, 0) != 0:  # SECCOMP_MODE_FILTER
        err = ctypes.get_errno()
        raise OSError(err, f"seccomp: {os.strerror(err)}")


_MS_RDONLY, _MS_NOSUID, _MS_NODEV, _MS_NOEXEC, _MS_REMOUNT = 1, 2, 4, 8, 32
_MS_BIND, _MS_MOVE, _MS_REC, _MS_PRIVATE = 4096, 8192, 16384, 1 << 18


def _mount(source, target, fstype, flags, data=""):
    import ctypes

    libc = _libc()
    libc.mount.argtypes = [ctypes.c_char_p] * 3 + [ctypes.c_ulong, ctypes.c_char_p]
    enc = lambda s: None if s is None else s.encode()  # noqa: E731
    if libc.mount(enc(source), enc(target), enc(fstype), flags, enc(data)) != 0:
        err = ctypes.get_errno()
        raise OSError(err, f"mount {source} -> {target}: {os.strerror(err)}")


def _remount_readonly(path: str) -> None:
    """Make the mount at ``path`` read-only and nosuid for this namespace only (a bind remount).

    The flags a user namespace may not clear (nodev, noexec) are carried over; the superblock,
    which the host shares, is never touched.
    """
    kept = os.statvfs(path).f_flag & (_MS_NODEV | _MS_NOEXEC)
    _mount(None, path, None, _MS_REMOUNT | _MS_BIND | _MS_RDONLY | _MS_NOSUID | kept)


def hide_paths(plan, stash_root, files=()):
    """Cover each hidden folder with an empty read-only tmpfs, keeping chosen sub-folders visible.

    ``plan`` is a list of ``[hidden, [exposed, ...]]``; ``files`` are files to cover with an empty,
    unreadable one (setuid programs, the host's top-level files).  The sub-folders kept visible and
    the root filesystem are made read-only (the interpreter's environment may belong to the grader's
    own user, which in a user namespace is the sandbox's too).  Runs in a private mount namespace
    (the grader starts us under ``unshare --mount``), so the host never sees these mounts.
    """
    _mount(None, "/", None, _MS_REC | _MS_PRIVATE)
    _mount("none", stash_root, "tmpfs", 0, "mode=0700,size=1m")
    moved = set()
    for n, (hidden, exposed) in enumerate(plan):
        if not os.path.isdir(hidden) or os.path.islink(hidden):
            continue
        stashed = []
        for k, path in enumerate(exposed):
            if os.path.exists(path):
                slot = os.path.join(stash_root, f"{n}-{k}")
                os.mkdir(slot)
                _mount(path, slot, None, _MS_BIND | _MS_REC)
                stashed.append((slot, path))
        _mount("none", hidden, "tmpfs", 0, "mode=0755,size=1m")
        for slot, path in stashed:
            os.makedirs(path, exist_ok=True)
            _mount(slot, path, None, _MS_MOVE)
            moved.add(path)
        _mount("none", hidden, "tmpfs", _MS_REMOUNT | _MS_RDONLY, "mode=0755,size=1m")
    empty = os.path.join(stash_root, "empty")
    os.close(os.open(empty, os.O_CREAT | os.O_WRONLY, 0o000))
    for path in files:
        if os.path.isfile(path) and not os.path.islink(path):
            _mount(empty, path, None, _MS_BIND)
            _remount_readonly(path)
    _remount_readonly("/")
    for path in sorted(moved):
        _remount_readonly(path)
    # Nothing of the stash is left to see: the covers above hold their own references.
    _mount("none", stash_root, "tmpfs", _MS_RDONLY | _MS_NOSUID | _MS_NODEV, "mode=0755,size=4k")


# ---------------------------------------------------------------------------------------------
# The zygote: the interpreter and the course's libraries loaded once, one sealed child forked per job.

_CLONE_NEWNS, _CLONE_NEWUTS, _CLONE_NEWIPC = 0x00020000, 0x04000000, 0x08000000
_CLONE_NEWPID, _CLONE_NEWNET = 0x20000000, 0x40000000
_SANDBOX_NAMESPACES = _CLONE_NEWNS | _CLONE_NEWUTS | _CLONE_NEWIPC | _CLONE_NEWPID | _CLONE_NEWNET
MAX_JOB = 256 * 1024**2  # bytes of one job (the cells and the calls): more is refused unread


def serve() -> None:
    """Serve sealed runs: load the libraries once, then fork one child per connection, until stdin closes.

    The configuration arrives on stdin as one JSON line (``path``, ``preload``, and ``listen_fd``, the
    listening socket's file descriptor).  ``ready`` goes to stdout once the libraries are loaded.  This process never
    runs student code and never reads a job: each connection is handed, unread, to a fresh fork
    (:func:`_run_connection`), which reads its job there, makes the sandbox's namespaces and forks the
    sealed child, so nothing a student's code does reaches this process or the next child.  When the
    grader closes stdin (or dies), this process exits; running sandboxes end with their connections.
    """
    import select
    import signal
    import socket

    config = json.loads(sys.stdin.readline())
    sys.path[:0] = config["path"]
    loaded = _preload(config.get("preload", []))
    listener = socket.socket(fileno=int(config["listen_fd"]))
    signal.signal(signal.SIGCHLD, signal.SIG_IGN)  # the kernel reaps the forks: none is waited for here
    sys.stdout.write(json.dumps({"ready": loaded}) + "\n")
    sys.stdout.flush()
    while True:
        readable, _, _ = select.select([listener, sys.stdin], [], [])
        if sys.stdin in readable:
            os._exit(0)  # the grader is gone, or done
        try:
            conn, _ = listener.accept()
        except OSError:
            continue
        if _threads() != 1:  # forking a threaded process copies locks held by other threads
            conn.close()
            os._exit(3)
        try:
            pid = os.fork()
        except OSError:
            conn.close()
            continue
        if pid == 0:
            try:
                listener.close()
                _run_connection(conn)
            finally:
                os._exit(70)
        conn.close()


def _threads() -> int:
    try:
        return len(os.listdir("/proc/self/task"))
    except OSError:
        return 1


def _preload(modules: list[str]) -> list[str]:
    """Import ``modules`` (those that exist) and draw one figure if pyplot is among them; returns what loaded.

    The first figure of a process pays for the font cache and the renderer: paid once, here.
    """
    loaded = []
    for name in modules:
        try:
            __import__(name)
            loaded.append(name)
        except Exception:  # noqa: BLE001 - a library this environment lacks is simply not preloaded
            continue
    plt = sys.modules.get("matplotlib.pyplot")
    if plt is not None:
        import io

        try:
            fig = plt.figure(figsize=(1, 1))
            fig.gca().plot([0, 1], [0, 1], label="x")
            fig.gca().set_xlabel("t (s)")
            fig.savefig(io.BytesIO(), format="png", dpi=20)
        except Exception:  # noqa: BLE001 - only a warm-up
            pass
        finally:
            plt.close("all")
    return loaded


def _run_connection(conn) -> None:
    """One job, in a fork of the zygote: read it, make the namespaces, fork the sealed child, and watch it.

    The connection is the sandbox's lifeline: when the grader closes it (or dies), the child is
    killed; with a PID namespace the child is its init, so everything it started dies with it.
    """
    import select
    import signal
    import socket

    signal.signal(signal.SIGCHLD, signal.SIG_DFL)
    conn.settimeout(60)
    header, fds, _, _ = socket.recv_fds(conn, 64, 2)
    head, _, rest = header.partition(b"\n")
    size = int(head)
    if len(fds) != 2 or not 0 < size <= MAX_JOB:
        return
    chunks, got = [rest], len(rest)
    while got < size:
        chunk = conn.recv(min(1 << 20, size - got))
        if not chunk:
            return
        chunks.append(chunk)
        got += len(chunk)
    report_fd, stderr_fd = fds
    try:
        job = json.loads(b"".join(chunks))
        job["fd"] = report_fd
        if job.get("namespaces"):
            _unshare(_SANDBOX_NAMESPACES)
        lifeline = os.pipe()  # open at the watcher's end for as long as it lives
        child = os.fork()
    except BaseException as exc:  # noqa: BLE001 - told to the grader, which starts the run another way
        conn.sendall(f"error {_describe(exc)}\n".encode())
        return
    if child == 0:
        try:
            _become_sandbox(job, conn, lifeline, stderr_fd)
        finally:
            os._exit(71)
    os.close(lifeline[0])
    os.close(report_fd)
    os.close(stderr_fd)
    conn.settimeout(None)
    conn.sendall(f"started {child}\n".encode())
    pidfd = os.pidfd_open(child)
    while True:
        readable, _, _ = select.select([conn, pidfd], [], [])
        if pidfd in readable:
            break
        try:
            if conn.recv(64):
                continue
        except OSError:
            pass
        os.kill(child, signal.SIGKILL)  # the grader hung up: the run is over
        break
    os.waitpid(child, 0)  # for a PID namespace's init, once every process in it is gone
    os._exit(0)


def _become_sandbox(job: dict, conn, lifeline: tuple[int, int], stderr_fd: int) -> None:
    """The sealed child: alone with its descriptors, a fresh /proc, a fresh state, then the job."""
    import select
    import signal

    conn.close()
    os.close(lifeline[1])
    _die_with_parent()
    if select.select([lifeline[0]], [], [], 0)[0]:
        os._exit(72)  # the watcher died before the death signal was set (its parent is outside the PID namespace)
    signal.signal(signal.SIGCHLD, signal.SIG_DFL)
    devnull = os.open(os.devnull, os.O_RDWR)
    os.dup2(devnull, 0)
    os.dup2(devnull, 1)
    os.dup2(stderr_fd, 2)
    keep = sorted({0, 1, 2, int(job["fd"])})
    for low, high in zip(keep, [*keep[1:], 1 << 16], strict=True):
        os.closerange(low + 1, high)  # the zygote's listening socket, pipes and the rest: gone
    if job.get("namespaces"):
        _mount(None, "/", None, _MS_REC | _MS_PRIVATE)
        _mount("proc", "/proc", "proc", _MS_NOSUID | _MS_NODEV | _MS_NOEXEC)
    _fresh_state()
    run_job(job)


def _fresh_state() -> None:
    """What a fresh interpreter would not share with its siblings: random seeds, cached temporary folders."""
    import random
    import tempfile

    random.seed()
    tempfile.tempdir = None
    tempfile._name_sequence = None  # noqa: SLF001 - its random names would repeat in every fork
    np_random = sys.modules.get("numpy.random")
    if np_random is not None:
        try:
            np_random.seed()
        except Exception:  # noqa: BLE001
            pass


def _unshare(flags: int) -> None:
    libc = _libc()
    if libc.unshare(flags) != 0:
        import ctypes

        err = ctypes.get_errno()
        raise OSError(err, f"unshare: {os.strerror(err)}")


def main() -> None:
    """``child.py``: run the job on stdin; ``child.py --zygote``: serve jobs by forking (see :func:`serve`)."""
    if sys.argv[1:] == ["--zygote"]:
        serve()
        return
    job = json.loads(sys.stdin.read())
    sys.path[:0] = job["path"]
    for module in job.get("preload", []):
        __import__(module)
    run_job(job)


def run_job(job: dict) -> None:
    """Seal this process, run the student's cells and the calls of ``job``, report, and exit."""
    report = _Reporter(int(job["fd"]))
    # The runtime's value format (standard library only): a function is called and its answer encoded
    # here exactly as the student's own check() does it.
    from dyncourse.values import call as call_case
    from dyncourse.values import encode
    os.environ.update(job.get("env", {}))
    _seal(job)
    # The student's prints go nowhere: scores never depend on output, and floods cost nothing.
    devnull = os.open(os.devnull, os.O_RDWR)
    os.dup2(devnull, 0)
    os.dup2(devnull, 1)
    os.dup2(devnull, 2)
    report.send(ev="ready")

    namespace = {"__name__": "__main__", "__builtins__": __builtins__}
    figures = {"left": 24, "dpi": 72, "pixels": 4000, "bytes": 512 * 1024, **job.get("figures", {})}
    skip = {(i, j) for i, j in job.get("skip", [])}  # (cell, statement); statement None: the whole cell
    for i, source in enumerate(job["cells"]):
        if (i, None) in skip:
            continue
        error = None
        try:
            statements = _statements(strip_magics(source), f"<cell {i}>")
        except BaseException as exc:  # noqa: BLE001 - a syntax error, or a cell too deep to parse
            report.send(ev="cell_start", i=i, j=None, line=1)
            statements, error = [], _describe(exc)
        for j, (line, code) in enumerate(statements):
            if (i, j) in skip:
                continue
            report.send(ev="cell_start", i=i, j=j, line=line)
            try:
                exec(code, namespace)
            except BaseException as exc:  # noqa: BLE001 - SystemExit and KeyboardInterrupt too
                error = _describe(exc)
                break
        _send_figures(report, i, figures)
        report.send(ev="cell_end", i=i, error=error)

    for call in job["calls"]:
        ex = call["exercise"]
        report.send(ev="call_start", ex=ex)
        fn = namespace.get(call["function"])
        if fn is None or not callable(fn):
            report.send(ev="result", ex=ex, missing=True, outputs=[])
            continue
        outputs = []
        for case in call["cases"]:
            try:
                value = call_case(fn, case.get("kind", call.get("kind", "call")), case["args"],
                              case.get("options", {}))
                outputs.append({"ok": encode(value)})
            except BaseException as exc:  # noqa: BLE001
                outputs.append({"error": _describe(exc)})
        report.send(ev="result", ex=ex, outputs=outputs)
    report.send(ev="done")
    os._exit(0)  # skip atexit handlers and thread joins the student may have registered


if __name__ == "__main__":
    main()
