#!/usr/bin/env bash
# Installs what is missing, builds in build/ (Release) and runs cylpack's main job on its
# built-in default: the paper's pour (10,000 cylinders of L/D = 1, Table 2) into runs/default,
# then its analysis and report (runs/default/report/index.html). A rerun resumes an interrupted
# pour from its checkpoint and leaves a finished one alone.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target cylpack
if [[ -f runs/default/summary.json ]]; then
    echo "runs/default holds a finished pour (runs/default/summary.json, report/index.html);" \
         "remove runs/default to pour again"
    exit 0
fi
if [[ -f runs/default/checkpoint.bin ]]; then
    exec ./build/cylpack pour --resume runs/default
fi
rm -rf runs/default
exec ./build/cylpack pour --out runs/default
