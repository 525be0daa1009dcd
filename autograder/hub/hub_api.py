"""A small client of JupyterHub's REST API, with the roster service's token."""

from __future__ import annotations

import json
import urllib.error
import urllib.request

__all__ = ["HubAPI", "HubDown"]


class HubDown(ConnectionError):
    """The hub does not answer."""


class HubAPI:
    """Calls ``/hub/api`` at ``base`` (e.g. ``http://127.0.0.1:8081/hub/api``) with ``token``."""

    def __init__(self, base: str, token: str, timeout: float = 30):
        self.base, self.token, self.timeout = base.rstrip("/"), token, timeout

    def call(self, method: str, path: str, body=None, ok=(200, 201, 202, 204)) -> tuple[int, object]:
        data = None if body is None else json.dumps(body).encode()
        req = urllib.request.Request(self.base + path, data=data, method=method,
                                     headers={"Authorization": f"token {self.token}",
                                              "Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(req, timeout=self.timeout) as resp:
                status, text = resp.status, resp.read()
        except urllib.error.HTTPError as exc:
            status, text = exc.code, exc.read()
        except (urllib.error.URLError, ConnectionError, TimeoutError) as exc:
            raise HubDown(f"the hub at {self.base} does not answer ({exc})") from exc
        if status not in ok:
            raise RuntimeError(f"{method} {path}: HTTP {status} {text[:300]!r}")
        return status, json.loads(text) if text else None

    def group_members(self, group: str) -> set[str]:
        status, data = self.call("GET", f"/groups/{group}", ok=(200, 404))
        return set(data.get("users", [])) if status == 200 else set()

    def ensure_users(self, names: list[str]) -> None:
        for name in names:
            self.call("POST", f"/users/{name}", ok=(201, 409))  # 409: already a hub user

    def add_to_group(self, group: str, names: list[str]) -> None:
        if names:
            self.call("POST", f"/groups/{group}", ok=(201, 409))
            self.call("POST", f"/groups/{group}/users", {"users": names})

    def remove_users(self, group: str, names: list[str]) -> None:
        """Out of ``group`` and the hub, their servers stopped (their files are not touched)."""
        if not names:
            return
        self.call("DELETE", f"/groups/{group}/users", {"users": names}, ok=(200, 204, 404))
        for name in names:
            self.call("DELETE", f"/users/{name}/server", ok=(202, 204, 400, 404))
            self.call("DELETE", f"/users/{name}", ok=(204, 404))
