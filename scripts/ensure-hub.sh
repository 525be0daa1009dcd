#!/usr/bin/env bash
# What `dyncourse hub` needs beyond the instructor venv (whose `[hub]` extra brings JupyterHub):
#   * Node.js and npm (Debian packages) and configurable-http-proxy (the npm registry), JupyterHub's proxy;
#   * JupyterHub in the student environment, whose `jupyterhub-singleuser` runs each student's server
#     (pinned to the instructor venv's version: hub and single-user servers speak one protocol).
# Installs what is missing when it can (root with apt and npm); otherwise says so, and the hub tests skip.
# Usage: scripts/ensure-hub.sh [INSTRUCTOR_VENV] [STUDENT_VENV]
set -u
VENV=${1:-.venv}
STUDENT_VENV=${2:-.venv-student}
CHP_VERSION=5.3.0
root=0; [ "$(id -u)" = 0 ] && root=1

if ! command -v npm >/dev/null || ! command -v node >/dev/null; then
  if [ $root = 1 ] && command -v apt-get >/dev/null; then
    echo "installing nodejs and npm for JupyterHub's proxy (apt-get)"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq && apt-get install -y -qq nodejs npm >/dev/null
  fi
fi
if ! command -v configurable-http-proxy >/dev/null; then
  if [ $root = 1 ] && command -v npm >/dev/null; then
    echo "installing configurable-http-proxy@$CHP_VERSION (npm)"
    npm install -g --silent "configurable-http-proxy@$CHP_VERSION" >/dev/null
  fi
fi
# The hub test lets its throwaway accounts into the folder holding the venvs' interpreter (e.g. a pyenv
# Python under /root, mode 0700) with an ACL entry of their own, removed when it ends: setfacl is Debian's acl.
if ! command -v setfacl >/dev/null && [ $root = 1 ] && command -v apt-get >/dev/null; then
  echo "installing acl (setfacl) for the hub test (apt-get)"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq acl >/dev/null 2>&1 || \
    { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq acl >/dev/null; }
fi
command -v configurable-http-proxy >/dev/null || \
  echo "warning: configurable-http-proxy is missing and cannot be installed here; the hub tests will skip" >&2

hub_version=$("$VENV/bin/python" -c 'import jupyterhub; print(jupyterhub.__version__)' 2>/dev/null)
if [ -z "$hub_version" ]; then
  echo "warning: JupyterHub is not in $VENV (pip install -e '.[hub]'); the hub tests will skip" >&2
elif [ -x "$STUDENT_VENV/bin/python" ] && \
     [ "$("$STUDENT_VENV/bin/python" -c 'import jupyterhub; print(jupyterhub.__version__)' 2>/dev/null)" != "$hub_version" ]; then
  echo "installing jupyterhub==$hub_version into $STUDENT_VENV (the students' single-user servers)"
  "$STUDENT_VENV/bin/python" -m pip install -q "jupyterhub==$hub_version"
fi
exit 0
