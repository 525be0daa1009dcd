#!/usr/bin/env bash
# What the PostgreSQL gradebook tests need beyond the instructor venv (whose `[postgres]` extra, part of
# `[test]`, brings the psycopg driver): Debian's postgresql package, whose server binaries
# (/usr/lib/postgresql/*/bin/initdb, pg_ctl) tests/autograder/postgres_server.py runs in a temporary folder.
# The package's own cluster service is not needed and is not started here.
# Installs it when it can (root with apt); otherwise says so, and those tests skip.
# Usage: scripts/ensure-postgres.sh
set -u
if ! ls /usr/lib/postgresql/*/bin/pg_ctl >/dev/null 2>&1; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "installing postgresql for the gradebook tests (apt-get)"
    export DEBIAN_FRONTEND=noninteractive
    apt-get install -y -qq postgresql >/dev/null 2>&1 || \
      { apt-get update -qq && apt-get install -y -qq postgresql >/dev/null; }
  fi
fi
ls /usr/lib/postgresql/*/bin/pg_ctl >/dev/null 2>&1 || \
  echo "warning: PostgreSQL's server is missing and cannot be installed here; the PostgreSQL gradebook tests will skip" >&2
exit 0
