#!/usr/bin/env bash
# Opt-in integration test of scripts/slurm_sweep.sh on a throw-away single-node Slurm cluster on
# this machine (ctest -R SlurmSweep with -DOFC_SLURM_TEST=ON, or by hand):
#
#   bash scripts/test_slurm.sh [OFC_BINARY]        (default: $OFC, else build/ofc)
#
# As root and without systemd: installs the Debian packages slurm-wlm and munge when missing,
# starts munged as the munge user (unless a working one is already there), writes a slurm.conf
# in a temporary folder (this host, `hostname -s`, as controller and only node, CPUs = nproc,
# proctrack/linuxproc, task/none: no cgroups), starts slurmctld and slurmd on private ports,
# runs a 4-shard job array of a small sweep with --wait and compares the merged CSV and summary
# with a single-process sweep byte for byte. Every daemon it started is stopped on exit.
# Exit status: 0 pass, 1 fail, 77 skipped (not root, packages or daemons unavailable).
set -uo pipefail

SKIP=77
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ofc="${1:-${OFC:-$repo/build/ofc}}"
log() { echo "test_slurm: $*"; }
skip() { log "SKIPPED: $*"; exit $SKIP; }
fail() { log "FAILED: $*"; exit 1; }

[ -x "$ofc" ] || fail "$ofc is not an executable (build ofc first, or pass its path)"
ofc="$(realpath "$ofc")"
[ "$(id -u)" -eq 0 ] || skip "needs root to run munged and the Slurm daemons"

need=()
command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v sbatch >/dev/null || need+=(slurm-wlm)
command -v munged >/dev/null || need+=(munge)
if [ ${#need[@]} -gt 0 ]; then
  log "installing ${need[*]}"
  { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}"; } >/dev/null 2>&1 ||
    skip "could not install ${need[*]} with apt-get"
fi

tmp="$(mktemp -d -t ofc_slurm.XXXXXX)"
pids=()
munged_pid=""
cleanup() {
  local rc=$?
  [ -n "${SLURM_CONF:-}" ] && scancel --quiet --user=root >/dev/null 2>&1
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null
  done
  if [ -n "$munged_pid" ]; then
    kill "$munged_pid" 2>/dev/null
    for _ in $(seq 50); do kill -0 "$munged_pid" 2>/dev/null || break; sleep 0.1; done
  fi
  if [ $rc -ne 0 ] && [ -d "$tmp" ]; then
    for f in "$tmp"/log/*.log; do [ -f "$f" ] && { echo "---- $f (last lines)"; tail -n 15 "$f"; }; done
  fi
  rm -rf "$tmp"
  exit $rc
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# --- munge ---------------------------------------------------------------------------------
if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  log "using the munged already running"
else
  if [ ! -s /etc/munge/munge.key ]; then
    mkdir -p /etc/munge
    if [ -x /usr/sbin/mungekey ]; then /usr/sbin/mungekey --create --keyfile=/etc/munge/munge.key >/dev/null 2>&1
    elif command -v create-munge-key >/dev/null; then create-munge-key -f >/dev/null 2>&1
    else dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 2>/dev/null; fi
    [ -s /etc/munge/munge.key ] || skip "could not create /etc/munge/munge.key"
  fi
  mkdir -p /run/munge /var/lib/munge /var/log/munge
  chown munge:munge /etc/munge /etc/munge/munge.key /run/munge /var/lib/munge /var/log/munge
  chmod 0700 /etc/munge /var/log/munge; chmod 0400 /etc/munge/munge.key; chmod 0755 /run/munge
  runuser -u munge -- /usr/sbin/munged --pid-file=/run/munge/munged.pid >"$tmp/munged.out" 2>&1 ||
    skip "munged does not start: $(tr '\n' ' ' <"$tmp/munged.out")"
  munged_pid="$(cat /run/munge/munged.pid 2>/dev/null)"
  ok=0
  for _ in $(seq 50); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && { ok=1; break; }; sleep 0.1; done
  [ $ok = 1 ] || skip "munged started but munge -n | unmunge fails"
  log "munged started (pid $munged_pid)"
fi

# --- slurm ---------------------------------------------------------------------------------
host="$(hostname -s)"
cpus="$(nproc)"
mkdir -p "$tmp/state" "$tmp/spool" "$tmp/log" "$tmp/run"
cat >"$tmp/slurm.conf" <<EOF
ClusterName=ofctest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool/%n
SlurmctldPidFile=$tmp/run/slurmctld.pid
SlurmdPidFile=$tmp/run/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SlurmdParameters=config_overrides
ReturnToService=2
SchedulerType=sched/backfill
MinJobAge=300
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=1000 State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$tmp/slurm.conf"
# The controller and the node in the foreground (-D) as our children: their pids are ours to stop.
slurmctld -D -i -f "$SLURM_CONF" >"$tmp/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$host" >"$tmp/log/slurmd.out" 2>&1 &
pids+=($!)
log "slurmctld (pid ${pids[0]}) and slurmd (pid ${pids[1]}) on $host, $cpus CPUs, conf $SLURM_CONF"
state=""
for _ in $(seq 60); do
  for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null || skip "a Slurm daemon exited at start: $(tail -n 3 "$tmp"/log/*.out "$tmp"/log/*.log 2>/dev/null | tr '\n' ' ')"; done
  state="$(sinfo -h -N -n "$host" -o %t 2>/dev/null | head -n 1)"
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || skip "node $host did not become idle within 30 s (sinfo state: '${state:-none}')"
log "node $host is idle"

# --- the sweep: 3 x 2 gains x 2 seeds, 1 s runs = 12 runs -------------------------------------
cp "$repo/configs/spacecraft_output_feedback.json" "$tmp/base.json"
cat >"$tmp/sweep.json" <<'EOF'
{ "name": "slurm_test", "base": "base.json",
  "grid": { "controller.Kp": [800, 1600, 3200], "controller.Lv": [60, 120], "simulation.t_final": [1.0] },
  "seeds": [1, 2] }
EOF
"$ofc" sweep "$tmp/sweep.json" --jobs 1 -q --csv "$tmp/single.csv" || fail "the single-process sweep failed"
start=$SECONDS
OFC="$ofc" timeout 300 bash "$repo/scripts/slurm_sweep.sh" --wait --dir "$tmp/shards" "$tmp/sweep.json" 4 "$tmp/merged.csv" ||
  { for f in "$tmp"/shards/slurm-*.out; do echo "---- $f"; cat "$f"; done; fail "slurm_sweep.sh --wait failed"; }
log "job array and merge took $((SECONDS - start)) s"
for k in 1 2 3 4; do [ -s "$tmp/shards/shard_$k.csv" ] || fail "shard $k is missing"; done
cmp "$tmp/single.csv" "$tmp/merged.csv" || fail "the merged CSV differs from the single-process one"
cmp "$tmp/single.summary.csv" "$tmp/merged.summary.csv" || fail "the merged summary differs from the single-process one"
log "PASSED: 4 shards on Slurm merged to the bytes of one process ($(($(wc -l <"$tmp/merged.csv") - 2)) runs)"
exit 0
