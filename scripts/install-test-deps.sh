#!/usr/bin/env bash
# Installs what the test suite needs beyond Rust, on a fresh machine: the external task planners and the
# readers of the test requirements from PyPI (requirements-test.txt: LPG-td, ENHSP, elkai, mcap, and Cyclone DDS
# as the ROS 2 peer), iproute2 for the ROS 2 tests' network namespaces, and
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
# The ROS 2 interop tests make a network namespace of their own: unshare (util-linux) and ip (iproute2).
if ! command -v ip >/dev/null || ! command -v unshare >/dev/null; then
  if [ "$(id -u)" -eq 0 ]; then
    apt-get update -qq && apt-get install -y -qq iproute2 util-linux
  else
    sudo apt-get update -qq && sudo apt-get install -y -qq iproute2 util-linux
  fi
fi
command -v java >/dev/null || echo "install-test-deps: java not found; the ENHSP tests need Java 17" >&2
