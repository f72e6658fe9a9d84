#!/usr/bin/env bash
# Debian packages for headless MuJoCo rendering (--video-3d): EGL with software Mesa
# (llvmpipe, no GPU needed), and OSMesa as a fallback where the release still ships it.
# Idempotent: installs only what is missing; a no-op (with a message) when all is there.
# Use: MUJOCO_GL=egl (swarm_mj.observe picks it by itself when there is no display).
set -euo pipefail

REQUIRED=(libegl1 libegl-mesa0 libgl1-mesa-dri libopengl0 libgbm1)
OPTIONAL=(libosmesa6)

if ! command -v dpkg-query >/dev/null 2>&1 || ! command -v apt-get >/dev/null 2>&1; then
    echo "install-render-deps: not a Debian/Ubuntu system (no dpkg/apt-get); nothing done." >&2
    echo "install-render-deps: 3D videos need EGL (libEGL + a vendor library) or OSMesa." >&2
    exit 0
fi

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }

missing=()
for p in "${REQUIRED[@]}"; do installed "$p" || missing+=("$p"); done
missing_opt=()
for p in "${OPTIONAL[@]}"; do installed "$p" || missing_opt+=("$p"); done

if [ ${#missing[@]} -eq 0 ]; then
    echo "install-render-deps: EGL/Mesa packages already installed (${REQUIRED[*]}); nothing to do."
    exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
    SUDO=""
    if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
        echo "install-render-deps: missing ${missing[*]}; run as root (or install sudo)." >&2
        exit 1
    fi
else
    SUDO=""
fi

echo "install-render-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
for p in "${missing_opt[@]}"; do
    # libosmesa6 is gone from newer Mesa releases: install it only where it exists.
    if apt-cache show "$p" >/dev/null 2>&1; then
        $SUDO apt-get install -y -qq --no-install-recommends "$p" || true
    fi
done
echo "install-render-deps: done."
