#!/usr/bin/env bash
# Installs the Debian packages cylpack needs to build, test and report; quick and silent when all are there.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libcli11-dev          # command line parsing
  libtomlplusplus-dev   # TOML configuration files
  nlohmann-json3-dev    # JSON summaries and analysis output
  zlib1g-dev            # compression of the VTK frames' binary data (ParaView's zlib layout)
  libgtest-dev          # unit tests
  libbenchmark-dev      # bench/
  libfcl-dev            # test-only reference for cylinder-cylinder collision yes/no
  python3-matplotlib    # cylpack report: plots (PNG, SVG)
  povray                # cylpack report: rendered pictures of the bed (real cylinders)
  clang-format          # scripts/check_format.sh, run by CI
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
