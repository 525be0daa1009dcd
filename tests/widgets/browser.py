"""Drive a real JupyterLab in headless Chromium: the harness behind every browser test of a widget.

The pieces are usable on their own (the benchmarks use them too):

- :class:`LabServer` starts JupyterLab on 127.0.0.1 on a free port, in a throw-away root directory with
  its own ``JUPYTER_CONFIG_DIR``, settings and workspaces, no token, no password, no browser, and the
  news/announcements plugin disabled; it waits on ``/api/status`` and stops the server on exit.
- :func:`launch_chromium` starts Debian's ``/usr/bin/chromium`` through Playwright (never a downloaded
  browser: ``playwright install`` is not used anywhere).
- :func:`write_notebook` and :func:`open_notebook` write a notebook of code cells, open it, run all
  cells, fail with the Python traceback if a cell raised, and wait until the widget output is drawn.

``tests/widgets/conftest.py`` wraps these in the ``lab_server`` and ``open_widget_notebook`` fixtures.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
from pathlib import Path

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
ANNOUNCEMENTS_PLUGIN = "@jupyterlab/apputils-extension:announcements"
REPO_ROOT = Path(__file__).resolve().parents[2]
WAIT_S = 90.0
"""Bound on every wait for the page [s].  Waits end as soon as their condition holds, so the bound only
decides how long a real failure takes to report; it is generous because on a loaded machine a kernel
answers in seconds, not milliseconds."""
SCREENSHOT_DIR = REPO_ROOT / "artifacts" / "screenshots"

# Lab settings for the test profile: render every cell (no virtual scrolling, so widgets below the
# fold exist in the DOM) and keep the kernel-status notifications quiet.
_USER_SETTINGS = {
    "@jupyterlab/notebook-extension/tracker.jupyterlab-settings": {"windowingMode": "none"},
}


def chromium_missing_reason() -> str | None:
    """Why browser tests cannot run here, or ``None`` when Chromium and Playwright are both usable."""
    if not (os.path.isfile(CHROMIUM) and os.access(CHROMIUM, os.X_OK)):
        return f"{CHROMIUM} is not installed (run scripts/ensure-chromium.sh as root)"
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "the playwright Python package is not installed"
    return None


def wait_for_chromium(timeout: float = 600.0, poll: float = 5.0) -> bool:
    """Wait up to ``timeout`` s for an apt install of Chromium to finish; return whether it is usable."""
    deadline = time.monotonic() + timeout
    while True:
        if chromium_missing_reason() is None and _chromium_runs():
            return True
        if time.monotonic() > deadline:
            return False
        time.sleep(poll)


def _chromium_runs() -> bool:
    # While apt unpacks, the binary can exist before its libraries do: ask it for its version.
    try:
        out = subprocess.run([CHROMIUM, "--version"], capture_output=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return False
    return out.returncode == 0


def free_port() -> int:
    """A TCP port on 127.0.0.1 that was free a moment ago."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class LabServer:
    """A JupyterLab server for tests, isolated from the user's Jupyter configuration.

    Parameters
    ----------
    root : path, optional
        Directory served as the Lab root (default: a new temporary directory, removed at :meth:`stop`).
    config_dir : path, optional
        An existing ``JUPYTER_CONFIG_DIR`` to serve with (for example one written by
        ``autograder.lab.write_lab_config``); its ``labconfig/page_config.json`` is kept and the
        announcements plugin is added to its disabled extensions.  Default: a new temporary one.
    startup_timeout : float
        Seconds to wait for ``/api/status`` to answer.
    python : path, optional
        The interpreter that runs the server and its kernels, e.g. the student environment's
        (``.venv-student/bin/python``, see :data:`STUDENT_PYTHON`), where only the student runtime is
        installed.  Default: this interpreter, with the working tree put on the kernels' path.

    Examples
    --------
    >>> with LabServer() as lab:                                     # doctest: +SKIP
    ...     print(lab.url("lab/tree/demo.ipynb"))
    """

    def __init__(self, root: str | os.PathLike | None = None, *, config_dir: str | os.PathLike | None = None,
                 startup_timeout: float = WAIT_S, python: str | os.PathLike | None = None):
        self.python = str(python) if python is not None else sys.executable
        self._own_tmp = tempfile.mkdtemp(prefix="dyncourse-lab-")
        self.root = Path(root) if root is not None else Path(self._own_tmp) / "root"
        self.root.mkdir(parents=True, exist_ok=True)
        self.config_dir = Path(config_dir) if config_dir is not None else Path(self._own_tmp) / "config"
        self.settings_dir = Path(self._own_tmp) / "settings"
        self.workspaces_dir = Path(self._own_tmp) / "workspaces"
        self.runtime_dir = Path(self._own_tmp) / "runtime"
        self.log_path = Path(self._own_tmp) / "jupyterlab.log"
        self.startup_timeout = startup_timeout
        self.port: int | None = None
        self._proc: subprocess.Popen | None = None
        self._log = None

    @property
    def base_url(self) -> str:
        return f"http://127.0.0.1:{self.port}/"

    def url(self, path: str = "") -> str:
        """Absolute URL of ``path`` on this server."""
        return self.base_url + path.lstrip("/")

    def _write_config(self) -> None:
        labconfig = self.config_dir / "labconfig"
        labconfig.mkdir(parents=True, exist_ok=True)
        page_config_path = labconfig / "page_config.json"
        page_config = json.loads(page_config_path.read_text()) if page_config_path.is_file() else {}
        page_config.setdefault("disabledExtensions", {})[ANNOUNCEMENTS_PLUGIN] = True
        page_config_path.write_text(json.dumps(page_config, indent=1))
        for rel, values in _USER_SETTINGS.items():
            path = self.settings_dir / rel
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(json.dumps(values, indent=1))
        for d in (self.workspaces_dir, self.runtime_dir):
            d.mkdir(parents=True, exist_ok=True)

    def _command(self) -> list[str]:
        root_flag = ["--allow-root"] if hasattr(os, "geteuid") and os.geteuid() == 0 else []
        return [
            self.python, "-m", "jupyterlab", *root_flag,
            "--no-browser",
            "--ServerApp.ip=127.0.0.1",
            f"--ServerApp.port={self.port}",
            "--ServerApp.port_retries=0",
            "--ServerApp.token=",
            "--ServerApp.password=",
            "--ServerApp.disable_check_xsrf=True",
            f"--ServerApp.root_dir={self.root}",
            f"--LabApp.user_settings_dir={self.settings_dir}",
            f"--LabApp.workspaces_dir={self.workspaces_dir}",
            "--LabApp.expose_app_in_browser=True",
            "--LabApp.news_url=",
        ]

    def start(self) -> LabServer:
        """Start the server and block until it answers; raise ``RuntimeError`` with its log if not."""
        self._write_config()
        env = dict(os.environ)
        env.update(
            JUPYTER_CONFIG_DIR=str(self.config_dir),
            JUPYTER_RUNTIME_DIR=str(self.runtime_dir),
            JUPYTER_PLATFORM_DIRS="1",
            PYTHONUNBUFFERED="1",
        )
        if self.python == sys.executable:
            # Kernels must import the working tree's packages even when run from elsewhere.
            env["PYTHONPATH"] = os.pathsep.join(p for p in (str(REPO_ROOT), env.get("PYTHONPATH", "")) if p)
        else:
            # Another environment (the student's): only what is installed there, as on a student's machine.
            env.pop("PYTHONPATH", None)
            env["PATH"] = os.pathsep.join((str(Path(self.python).parent), env.get("PATH", "")))
        last_error = ""
        for _attempt in range(3):
            self.port = free_port()
            self._log = open(self.log_path, "ab")  # noqa: SIM115 - closed in stop()
            self._proc = subprocess.Popen(
                self._command(), cwd=self.root, env=env, stdout=self._log, stderr=subprocess.STDOUT,
                start_new_session=True,
            )
            if self._wait_ready():
                return self
            last_error = self.log_path.read_text(errors="replace")[-3000:]
            self._terminate()
        raise RuntimeError(f"JupyterLab did not start; last log lines:\n{last_error}")

    def _wait_ready(self) -> bool:
        deadline = time.monotonic() + self.startup_timeout
        while time.monotonic() < deadline:
            if self._proc.poll() is not None:
                return False
            try:
                with urllib.request.urlopen(self.url("api/status"), timeout=2) as r:
                    if r.status == 200:
                        return True
            except (urllib.error.URLError, ConnectionError, TimeoutError):
                pass
            time.sleep(0.25)
        return False

    def api(self, method: str, path: str, body: dict | None = None):
        """Call the server's REST API; return the decoded JSON (or ``None`` for an empty reply)."""
        data = None if body is None else json.dumps(body).encode()
        req = urllib.request.Request(self.url(path), data=data, method=method,
                                     headers={"Content-Type": "application/json"})
        with urllib.request.urlopen(req, timeout=10) as r:
            raw = r.read()
        return json.loads(raw) if raw else None

    def clear_workspaces(self) -> None:
        """Forget the open tabs Lab saved, so the next page opens only the notebook it is sent to.

        (Reopened notebooks would start kernels of their own and show widget outputs whose models
        died with an earlier kernel.)
        """
        for f in self.workspaces_dir.glob("*"):
            if f.is_file():
                f.unlink()

    def shutdown_kernels(self) -> None:
        """Stop every running kernel (each test's notebook starts one; two cores do not spare them)."""
        try:
            for session in self.api("GET", "api/sessions") or []:
                self.api("DELETE", f"api/sessions/{session['id']}")
        except (urllib.error.URLError, ConnectionError, TimeoutError):
            pass

    def _terminate(self) -> None:
        if self._proc is not None and self._proc.poll() is None:
            os.killpg(self._proc.pid, signal.SIGTERM)
            try:
                self._proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                os.killpg(self._proc.pid, signal.SIGKILL)
                self._proc.wait(timeout=5)
        self._proc = None
        if self._log is not None:
            self._log.close()
            self._log = None

    def stop(self) -> None:
        """Stop the server (and its kernels) and remove the temporary directories."""
        if self._proc is not None and self._proc.poll() is None:
            self.shutdown_kernels()
        self._terminate()
        shutil.rmtree(self._own_tmp, ignore_errors=True)

    def __enter__(self) -> LabServer:
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()


def launch_chromium(playwright, **kwargs):
    """Launch ``/usr/bin/chromium`` headless with the project's flags; ``kwargs`` go to ``launch``."""
    return playwright.chromium.launch(
        executable_path=CHROMIUM, headless=True, args=list(CHROMIUM_ARGS), **kwargs
    )


def write_notebook(path: str | os.PathLike, cells: list[str]) -> Path:
    """Write a notebook of code cells (one source string each) for the venv's ``python3`` kernel."""
    import nbformat

    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(src) for src in cells]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, path)
    return path


# wait_for_function needs a plain truthy value (a Promise counts as true), so these checks are synchronous.
_NOTEBOOK_READY_JS = """
() => {
  const app = window.jupyterapp;
  const panel = app && app.shell && app.shell.currentWidget;
  if (!panel || !panel.sessionContext || !panel.content || !panel.context.isReady) { return false; }
  const session = panel.sessionContext.session;
  const kernel = session && session.kernel;
  return !!kernel && kernel.status === "idle" && kernel.connectionStatus === "connected";
}
"""

_CELLS_DONE_JS = """
() => {
  const panel = window.jupyterapp.shell.currentWidget;
  const kernel = panel.sessionContext.session.kernel;
  const cells = Array.from(panel.content.model.cells).filter((c) => c.type === "code");
  return kernel.status === "idle" && cells.every((c) => c.executionCount !== null);
}
"""

_CELL_ERRORS_JS = """
() => {
  const panel = window.jupyterapp.shell.currentWidget;
  const errors = [];
  for (const cell of panel.content.model.cells) {
    if (cell.type !== "code") { continue; }
    for (let i = 0; i < cell.outputs.length; i++) {
      const out = cell.outputs.get(i).toJSON();
      if (out.output_type === "error") {
        errors.push(out.ename + ": " + out.evalue + "\\n" + (out.traceback || []).join("\\n"));
      }
    }
  }
  return errors;
}
"""

WIDGET_SELECTOR = ".jp-OutputArea-output .jupyter-widgets"


def open_notebook(page, server: LabServer, relpath: str, *, timeout: float = 120.0,
                  wait_for: str | None = None) -> None:
    """Open ``relpath`` (relative to the server root) in Lab, run all cells, wait for the widget output.

    Raises ``AssertionError`` with the traceback when a cell raised, and Playwright's ``TimeoutError``
    when the notebook does not finish or the widget does not render within ``timeout`` seconds.
    ``wait_for`` is an extra CSS selector to wait for (e.g. ``"canvas"``).
    """
    ms = timeout * 1000
    server.clear_workspaces()
    page.goto(server.url(f"lab/tree/{relpath}?reset"), wait_until="domcontentloaded", timeout=ms)
    page.wait_for_function(_NOTEBOOK_READY_JS, timeout=ms, polling=250)
    # Give the notebook the whole window: the file browser would only push the widget out of the shot.
    page.evaluate("() => { const sh = window.jupyterapp.shell; sh.collapseLeft(); sh.collapseRight(); }")
    page.evaluate("() => window.jupyterapp.commands.execute('notebook:run-all-cells')")
    page.wait_for_function(_CELLS_DONE_JS, timeout=ms, polling=200)
    errors = page.evaluate(_CELL_ERRORS_JS)
    if errors:
        raise AssertionError("a notebook cell raised:\n" + "\n\n".join(errors))
    page.locator(WIDGET_SELECTOR).first.wait_for(state="visible", timeout=ms)
    if wait_for:
        page.locator(wait_for).first.wait_for(state="visible", timeout=ms)
