#!/usr/bin/env bash
# Stops the single-node SLURM of tests/slurm/start_slurm.sh (slurmctld, slurmd, munged), by the
# pids in their pid files; the configuration, state and logs stay for the next start.
set -uo pipefail

# stop PID FILE: end the daemon whose pid the file holds and wait for it (at most 30 s)
stop() {
    [ -s "$1" ] || return 0
    local pid
    pid=$(cat "$1")
    kill "$pid" 2>/dev/null || return 0
    for _ in $(seq 30); do kill -0 "$pid" 2>/dev/null || return 0; sleep 1; done
    echo "stop_slurm.sh: pid $pid ($1) still running" >&2
}

stop /run/slurm/slurmd.pid
stop /run/slurm/slurmctld.pid
stop /run/munge/munged.pid
echo "SLURM stopped (start it again with tests/slurm/start_slurm.sh)."
