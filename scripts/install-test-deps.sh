#!/usr/bin/env bash
# Installs what the test suite needs beyond Rust, on a fresh machine: the external task planners and the
# readers of the test requirements from PyPI (requirements-test.txt: LPG-td, ENHSP, elkai, mcap), and
# Debian's chromium for the replay page's browser tests (tests/views_html.rs). Used by the README's test
# command and by .ci/run. Needs root (or sudo) for apt-get when chromium is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

python3 -m pip install --quiet --disable-pip-version-check -r requirements-test.txt

if [ ! -x /usr/bin/chromium ]; then
  if [ "$(id -u)" -eq 0 ]; then
    apt-get update -qq && apt-get install -y -qq chromium
  else
    sudo apt-get update -qq && sudo apt-get install -y -qq chromium
  fi
fi
command -v java >/dev/null || echo "install-test-deps: java not found; the ENHSP tests need Java 17" >&2
