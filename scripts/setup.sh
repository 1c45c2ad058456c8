#!/usr/bin/env bash
# One idempotent setup step for a fresh Debian 12 machine: Debian's ROS packages,
# a virtual environment (.venv) from /usr/bin/python3 with system site packages,
# the pinned Python packages, and the generated control_msgs classes.
# A second run checks and does nothing.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"

mapfile -t pkgs < <(grep -v '^\s*#' scripts/apt-packages.txt | grep -v '^\s*$')
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "sake_sim setup: missing Debian packages. Run as root:" >&2
    echo "  sudo apt-get update && sudo apt-get install -y --no-install-recommends ${missing[*]}" >&2
    exit 1
  fi
  echo "sake_sim setup: installing ${#missing[@]} Debian packages"
  export DEBIAN_FRONTEND=noninteractive
  apt-get install -y --no-install-recommends "${missing[@]}" \
    || { apt-get update && apt-get install -y --no-install-recommends "${missing[@]}"; }
fi

if [ ! -x .venv/bin/python ]; then
  echo "sake_sim setup: creating .venv"
  /usr/bin/python3 -m venv --system-site-packages .venv
fi
stamp=.venv/.requirements.sha
want="$(sha256sum requirements.txt | cut -d' ' -f1)"
if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  echo "sake_sim setup: installing pinned Python packages"
  .venv/bin/pip install --disable-pip-version-check -q -r requirements.txt
  echo "$want" > "$stamp"
fi
# The checkout's Python (src/) and the generated messages (gen/) on the venv's path.
pth=".venv/lib/python3.11/site-packages/sake_sim_checkout.pth"
printf '%s\n%s\n' "$here/src" "$here/gen" > "$pth.new"
cmp -s "$pth.new" "$pth" 2>/dev/null && rm "$pth.new" || mv "$pth.new" "$pth"

/usr/bin/python3 scripts/gen_control_msgs.py "$here/gen"
