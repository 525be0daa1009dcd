#!/usr/bin/env bash
# Browser tests need Debian's Chromium at /usr/bin/chromium. Install it when we can (root with apt);
# otherwise say so: the browser tests then skip with this reason.
set -u
[ -x /usr/bin/chromium ] && exit 0
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
  echo "installing chromium for the browser tests (apt-get)"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq && apt-get install -y -qq chromium fonts-dejavu-core >/dev/null && exit 0
fi
echo "warning: /usr/bin/chromium is missing and cannot be installed here; browser tests will skip" >&2
exit 0
