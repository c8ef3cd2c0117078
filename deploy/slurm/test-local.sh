#!/usr/bin/env bash
# End-to-end test on a real Slurm: installs Debian's slurm-wlm and munge (as
# root), configures a one-node cluster on this machine, starts munged,
# slurmctld and slurmd, submits a small LED animation through submit.sh
# (the job array plus the dependent stitch), waits with a timeout, checks
# every stitched frame byte for byte against a one-machine bake, and shuts
# the cluster down. Needs the release binaries (cargo build --release -p bake).
#   sudo deploy/slurm/test-local.sh
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
bin="$repo/target/release"
[[ -x $bin/bake && -x $bin/stitch ]] || { echo "build first: cargo build --release -p bake" >&2; exit 2; }
if ! command -v slurmctld >/dev/null; then
  apt-get update -qq && apt-get install -y -qq slurm-wlm munge >/dev/null
fi
work=$(mktemp -d /tmp/patina-slurm.XXXXXX)
chmod 755 "$work"
host=$(hostname -s)
cpus=$(nproc)
mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm /run/munge
cat > /etc/slurm/slurm.conf <<CONF
ClusterName=patina-test
SlurmctldHost=$host
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
ReturnToService=2
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmdSpoolDir=/var/spool/slurmd
StateSaveLocation=/var/spool/slurmctld
SlurmUser=root
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=main Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
[[ -s /etc/munge/munge.key ]] || { dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key 2>/dev/null; }
chown -R munge:munge /etc/munge /run/munge /var/lib/munge /var/log/munge 2>/dev/null || true
chmod 400 /etc/munge/munge.key
stop() {
  scancel --quiet --user=root 2>/dev/null || true
  pkill -x slurmd 2>/dev/null || true
  pkill -x slurmctld 2>/dev/null || true
  pkill -x munged 2>/dev/null || true
  for _ in $(seq 20); do pgrep -x slurmd >/dev/null || pgrep -x slurmctld >/dev/null || pgrep -x munged >/dev/null || break; sleep 0.5; done
}
trap stop EXIT
stop
sleep 1
runuser -u munge -- /usr/sbin/munged --force
slurmctld
slurmd
for _ in $(seq 60); do sinfo -h -o %T 2>/dev/null | grep -qE 'idle|mixed' && break; sleep 1; done
sinfo
cd "$work"
export BAKE="$bin/bake" STITCH="$bin/stitch" PRESET="$repo/presets/led-countdown.toml" OUT="$work/led.png"
export FRAMES=1..3 TILES=3 SIZE=96x48 EXTRA="--mapping plane --fps 2"
"$repo/deploy/slurm/submit.sh"
deadline=$((SECONDS + 240))
while squeue -h | grep -q .; do
  (( SECONDS < deadline )) || { echo "timed out waiting for the jobs" >&2; squeue; exit 1; }
  sleep 2
done
for f in 0001 0002 0003; do
  "$BAKE" "$PRESET" -o "$work/whole.png" --size "$SIZE" --frames "${f#000}..${f#000}" --mapping plane --fps 2 >/dev/null
  cmp "$work/led.$f.png" "$work/whole.$f.png"
done
echo "slurm end-to-end: 9 bake tasks and the stitch ran; every frame equals the one-machine bake"
