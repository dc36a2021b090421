#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for scripts/test-slurm.sh (CI runs it from .ci/run;
# run it by hand the same way). Debian/Ubuntu, as root: installs slurm-wlm and munge with
# apt-get when they are missing, writes /etc/slurm/slurm.conf for this host (all its CPUs, no
# accounting database, no cgroups, so it also works in a container), starts munged, slurmctld
# and slurmd without systemd, and waits until the node is idle. Running it again while the
# cluster is up does nothing. Logs: /var/log/slurm/.
set -euo pipefail

say() { printf 'start-slurm: %s\n' "$*"; }
die() {
  printf 'start-slurm: %s\n' "$*" >&2
  exit 1
}

[ "$(id -u)" -eq 0 ] || die "run as root (it installs packages and starts daemons)"

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
  command -v apt-get >/dev/null || die "slurmctld/slurmd/munged are missing and there is no apt-get"
  say "apt-get install slurm-wlm munge"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
fi

if sinfo -h -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then
  say "already up: $(sinfo -h -o '%N %c CPUs %T' | head -1)"
  exit 0
fi

host=$(hostname -s)
cpus=$(nproc)
mem=$(awk '/MemTotal/ { printf "%d", $2 / 1024 * 0.8 }' /proc/meminfo)
mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm /run/munge
chown slurm:slurm /var/spool/slurmctld /var/log/slurm
chown munge:munge /run/munge

cat >/etc/slurm/slurm.conf <<EOF
# Written by scripts/start-slurm.sh: one node, this host, for tests.
ClusterName=moving-mass-test
SlurmctldHost=${host}(127.0.0.1)
SlurmUser=slurm
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=${host} NodeAddr=127.0.0.1 CPUs=${cpus} RealMemory=${mem} State=UNKNOWN
PartitionName=debug Nodes=${host} Default=YES MaxTime=INFINITE State=UP
EOF

if [ ! -s /etc/munge/munge.key ]; then
  say "creating /etc/munge/munge.key"
  dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 status=none
  chown munge:munge /etc/munge/munge.key
  chmod 400 /etc/munge/munge.key
fi

if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  say "starting munged"
  runuser -u munge -- /usr/sbin/munged
  for _ in $(seq 50); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break; sleep 0.1; done
  munge -n | unmunge >/dev/null || die "munged does not answer"
fi

# Started unless their pid file names a live process (no pgrep: procps may be absent).
running() { [ -s "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }
running /run/slurmctld.pid || { say "starting slurmctld"; /usr/sbin/slurmctld; }
running /run/slurmd.pid || { say "starting slurmd"; /usr/sbin/slurmd; }

for _ in $(seq 60); do
  state=$(sinfo -h -o '%T' 2>/dev/null | head -1 || true)
  case "$state" in
    idle | mixed | allocated)
      say "up: $(sinfo -h -o '%N %c CPUs %T' | head -1)"
      exit 0
      ;;
  esac
  sleep 1
done
tail -n 20 /var/log/slurm/slurmctld.log /var/log/slurm/slurmd.log >&2 || true
die "the node did not become idle in 60 s (state: ${state:-none}); see /var/log/slurm/"
