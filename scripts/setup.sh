#!/usr/bin/env bash
# Idempotent set-up for a fresh Debian 12 machine: the Vulkan software renderer (only when
# no GPU Vulkan driver exists), a virtualenv in .venv, torch (CPU build unless one is
# already importable or TORCH_SPEC overrides it) and the package with its dev and ray extras
# (the tests run the Ray backend on a local head), at the exact versions of constraints.txt (the
# ranges in pyproject.toml say what works; the constraints say what the published results ran on).
# A second run with nothing changed takes about a second (stamp file).
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=${VENV:-.venv}
PY=${PYTHON:-python3}
TORCH_SPEC=${TORCH_SPEC:-torch==2.13.0}
SUDO=""; [ "$(id -u)" = 0 ] || SUDO="sudo"
APT_DIR=${APT_DIR:-/etc/apt}  # where apt's sources are (tests point it at a folder of their own)

have_gpu_vulkan() {
  ls /usr/share/vulkan/icd.d/nvidia_icd*.json /etc/vulkan/icd.d/nvidia_icd*.json >/dev/null 2>&1
}
mesa_vulkan_ok() {
  # lavapipe needs Mesa >= 24.3 (VK_KHR_external_semaphore_fd); bookworm ships 22.
  local v
  v=$(dpkg-query -W -f='${Version}' mesa-vulkan-drivers 2>/dev/null || true)
  [ -n "$v" ] && dpkg --compare-versions "$v" ge 24.3 && dpkg -s libvulkan1 >/dev/null 2>&1
}
if ! have_gpu_vulkan && ! mesa_vulkan_ok; then
  echo "[setup] installing Mesa lavapipe (Vulkan on CPU) from bookworm-backports"
  if ! grep -rqs "bookworm-backports" "$APT_DIR/sources.list" "$APT_DIR/sources.list.d/"; then
    # backports from the mirror this machine already uses for bookworm, never a host named here
    if ! uri=$(bash scripts/debian_mirror.sh "$APT_DIR"); then
      echo "[setup] error: no apt source of this machine ($APT_DIR/sources.list, $APT_DIR/sources.list.d/) serves" \
           "Debian's suite bookworm over http(s), so there is no mirror to add bookworm-backports from. Add your" \
           "Debian mirror to the apt sources (or a bookworm-backports source), or install Mesa >= 24.3" \
           "(mesa-vulkan-drivers, libvulkan1) yourself; then run this again." >&2
      exit 1
    fi
    echo "[setup] adding bookworm-backports from $uri ($APT_DIR/sources.list.d/bookworm-backports.sources)"
    printf 'Types: deb\nURIs: %s\nSuites: bookworm-backports\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' "$uri" \
      | $SUDO tee "$APT_DIR/sources.list.d/bookworm-backports.sources" >/dev/null
  fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq -t bookworm-backports mesa-vulkan-drivers libvulkan1 >/dev/null
fi

[ -x "$VENV/bin/python" ] || "$PY" -m venv "$VENV"
stamp="$VENV/.a3d-setup-stamp"
want=$(cat pyproject.toml constraints.txt scripts/setup.sh | sha256sum | cut -c1-16)
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ]; then
  exit 0
fi
"$VENV/bin/python" -m pip install -q --upgrade pip
if ! "$VENV/bin/python" -c "import torch" 2>/dev/null; then
  echo "[setup] installing $TORCH_SPEC"
  "$VENV/bin/python" -m pip install -q "$TORCH_SPEC"
fi
echo "[setup] installing a3d-bench and its dependencies into $VENV"
"$VENV/bin/python" -m pip install -q -e ".[dev,ray]" -c constraints.txt
echo "$want" > "$stamp"
