#!/usr/bin/env bash
# A single-node SLURM cluster on this host (Debian 12, as root, no systemd needed): this host is
# both controller and compute node, with its real CPUs and memory (slurmd -C), one default
# partition `debug`, no accounting database. Safe to re-run: installs, writes and starts only
# what is missing. Stop it with tests/slurm/stop_slurm.sh.
#
# Job status: without slurmdbd, `sacct` cannot answer, so Snakemake's SLURM plugin must poll
# `squeue` (--slurm-status-command squeue); MinJobAge keeps finished jobs visible to squeue for
# an hour, far above the plugin's reliability threshold (3x its first status-check interval).
set -euo pipefail

PARTITION=debug
CONF=/etc/slurm/slurm.conf
MARK="# written by cordsim tests/slurm/start_slurm.sh"

[ "$(id -u)" -eq 0 ] || { echo "start_slurm.sh: run as root" >&2; exit 1; }

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    apt-get update -q
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends slurm-wlm munge
fi

if [ -e "$CONF" ] && ! grep -qxF "$MARK" "$CONF"; then
    echo "start_slurm.sh: $CONF exists and is not ours; leaving this host's SLURM alone" >&2
    exit 1
fi

host=$(hostname -s)
node=$(slurmd -C | head -n 1)   # NodeName=<host> CPUs=... RealMemory=...
mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm /run/slurm
cat > "$CONF.new" <<CONF
$MARK
ClusterName=cordsim-test
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
MpiDefault=none
SwitchType=switch/none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
MinJobAge=3600
ReturnToService=2
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurm/slurmctld.pid
SlurmdPidFile=/run/slurm/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
$node State=UNKNOWN
PartitionName=$PARTITION Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
changed=0
if ! cmp -s "$CONF.new" "$CONF"; then mv "$CONF.new" "$CONF"; changed=1; else rm "$CONF.new"; fi

# alive PID FILE: the daemon whose pid the file holds is running
alive() { [ -s "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

mkdir -p /run/munge && chown munge:munge /run/munge
[ -s /etc/munge/munge.key ] || { mungekey --create && chown munge:munge /etc/munge/munge.key; }
alive /run/munge/munged.pid || runuser -u munge -- /usr/sbin/munged
munge -n | unmunge >/dev/null

alive /run/slurm/slurmctld.pid || slurmctld
alive /run/slurm/slurmd.pid || slurmd
[ "$changed" -eq 0 ] || scontrol reconfigure >/dev/null 2>&1 || true

for _ in $(seq 60); do
    state=$(sinfo -h -n "$host" -o %T 2>/dev/null || true)
    case $state in
        idle|mixed|allocated) break ;;
        down*|drain*) scontrol update NodeName="$host" State=RESUME 2>/dev/null || true ;;
    esac
    sleep 1
done
case $state in
    idle|mixed|allocated) ;;
    *) echo "start_slurm.sh: node $host is '$state' after 60 s; see /var/log/slurm/" >&2; exit 1 ;;
esac

sinfo
echo "SLURM is up: node $host, partition $PARTITION (default); logs in /var/log/slurm/."
echo "Stop it with: tests/slurm/stop_slurm.sh"
