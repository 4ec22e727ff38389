#!/usr/bin/env bash
# The SLURM profile test: start the single-node SLURM (as root), then run the smoke workflow
# through config/profiles/slurm (pytest -m slurm). The scheduler stays up; stop_slurm.sh stops it.
set -euo pipefail
cd "$(dirname "$0")/../.."
export MPLBACKEND=Agg
tests/slurm/start_slurm.sh
.venv/bin/pytest -q -m slurm tests/slurm "$@"
