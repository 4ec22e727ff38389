#!/usr/bin/env bash
# The test command: unit and verification tests, the workflow linter, and the smoke workflow
# (config/smoke.yaml: every rule, coarse and short) run in a scratch copy so that results/ of a
# real study run is never overwritten.
set -euo pipefail
cd "$(dirname "$0")"
export MPLBACKEND=Agg
PATH="$PWD/.venv/bin:$PATH"

echo "== pytest"
pytest -q

echo "== snakemake --lint"
snakemake --lint

echo "== smoke workflow"
smoke=${SMOKE_DIR:-.smoke}
rm -rf "$smoke"
mkdir -p "$smoke"
cp -r Snakefile workflow config data examples "$smoke"/
(cd "$smoke" && snakemake -j2 --configfile config/smoke.yaml --show-failed-logs)
echo "== smoke workflow finished: outputs in $smoke/results"

echo "== workflow tests (incremental reruns, config errors) on the smoke run"
SMOKE_DIR="$smoke" pytest -q -m workflow tests/workflow
