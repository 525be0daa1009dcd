#!/usr/bin/env bash
# The environments of a class on one server (`make hub`), made where the class's accounts can use them:
#   PREFIX/student     the student runtime with JupyterLab and jupyterhub-singleuser: every account runs it;
#   PREFIX/instructor  the instructor side (reference answers, the grader, JupyterHub): only root and the
#                      group dyncourse-staff (the instructors and the grader) may enter it;
#   PREFIX/course      a copy of this checkout's assignments/ (source notebooks, with their solutions):
#                      dyncourse-staff only, like the instructor side.
# Both environments are made from the system's Python (Debian's python3 by default, HUB_PYTHON to choose),
# which every account can run: a Python built under root's home (pyenv) cannot start a student's server.
# Installs are not editable, so nothing in them points back into this checkout. Run as root; run again
# after changing the course or the code.
# Usage: scripts/hub-envs.sh [PREFIX]
set -euo pipefail
PREFIX=${1:-/opt/dyncourse}
PY=${HUB_PYTHON:-/usr/bin/python3}
STAFF=dyncourse-staff
cd "$(dirname "$0")/.."
[ "$(id -u)" = 0 ] || { echo "hub-envs.sh: run as root (it makes environments for every account of the class)" >&2; exit 1; }
if ! [ -x "$PY" ]; then
  echo "installing python3 for the class's environments (apt-get)"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3 >/dev/null
fi
if ! "$PY" -c "import ensurepip, venv" 2>/dev/null; then
  echo "installing python3-venv (apt-get)"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3-venv >/dev/null 2>&1 || \
    { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3-venv >/dev/null; }
fi
"$PY" -c 'import sys; sys.exit(sys.version_info < (3, 11))' || { echo "hub-envs.sh: $PY is older than 3.11" >&2; exit 1; }
getent group "$STAFF" >/dev/null || groupadd --system "$STAFF"
umask 022
mkdir -p "$PREFIX"
chmod 755 "$PREFIX"

make_env() {  # make_env DIR: a venv of $PY in DIR with a current pip
  [ -x "$1/bin/python" ] || "$PY" -m venv "$1"
  "$1/bin/python" -m pip install -q --upgrade pip
}
clean_build() { rm -rf build runtime/build ./*.egg-info runtime/*.egg-info; }

# The instructor side first, closed while it is written.
mkdir -p "$PREFIX/instructor"
chgrp "$STAFF" "$PREFIX/instructor"
chmod 750 "$PREFIX/instructor"
make_env "$PREFIX/instructor"
"$PREFIX/instructor/bin/python" -m pip install -q ./runtime '.[hub,postgres]'
"$PREFIX/instructor/bin/python" -m pip install -q --force-reinstall --no-deps ./runtime .  # this checkout's code
clean_build
hub_version=$("$PREFIX/instructor/bin/python" -c 'import jupyterhub; print(jupyterhub.__version__)')

make_env "$PREFIX/student"
"$PREFIX/student/bin/python" -m pip install -q './runtime[lab,hub]' "jupyterhub==$hub_version"
"$PREFIX/student/bin/python" -m pip install -q --force-reinstall --no-deps ./runtime
clean_build
chmod -R a+rX "$PREFIX/student"

mkdir -p "$PREFIX/course"
chgrp "$STAFF" "$PREFIX/course"
chmod 750 "$PREFIX/course"
rm -rf "$PREFIX/course/source"
cp -a assignments/source assignments/nbgrader_config.py "$PREFIX/course/"
echo "class environments ready in $PREFIX: student (every account), instructor and course ($STAFF only)"
