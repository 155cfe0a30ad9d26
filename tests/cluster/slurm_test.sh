#!/usr/bin/env bash
# A real Slurm, on this machine: starts a single-node cluster of its own
# (munged with a generated key, slurmctld and slurmd with a minimal
# slurm.conf, state, spool, sockets and ports in a temporary folder), submits
# a 4-task job array of `crashlab batch --shard K/4` (the array script of
# docs/cluster.md, scripts/cluster/batch_array.sbatch), waits for it, merges
# the four shard folders and byte-compares the merge with the same batch run
# on one machine. Stops its daemons by their pid files and removes the folder.
#
#   tests/cluster/slurm_test.sh BUILD_DIR [INPUT [batch flags...]]
#
# INPUT defaults to datasets/scenarios with --simulate (11 scenarios: shards
# of 3, 3, 3 and 2). Exits 77 (ctest's SKIP_RETURN_CODE) with a message only
# where Slurm cannot start: not root and no password-less sudo, the Debian
# packages missing (scripts/setup.sh installs them), or a daemon that does
# not come up. Anything after the cluster is up fails the test.
set -uo pipefail
cd "$(dirname "$0")/../.."
root_dir=$PWD
build=$(cd "${1:?usage: $0 BUILD_DIR [INPUT [batch flags...]]}" && pwd)
shift
input=${1:-$root_dir/datasets/scenarios}
[ $# -gt 0 ] && shift
flags=("$@")
[ ${#flags[@]} -gt 0 ] || [ "$input" != "$root_dir/datasets/scenarios" ] || flags=(--simulate)
crashlab=$build/crashlab
tasks=4

log() { echo "slurm_test: $*"; }
skip() {
  log "SKIPPED: $*"
  exit 77
}

SUDO=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null && sudo -n true 2>/dev/null || skip "needs root or password-less sudo"
  SUDO=(sudo -n)
fi
for tool in munged slurmctld slurmd sbatch sinfo squeue scontrol; do
  command -v "$tool" >/dev/null || [ -x "/usr/sbin/$tool" ] ||
    skip "no $tool: install slurmctld slurmd munge slurm-client (scripts/setup.sh does)"
done
[ -x "$crashlab" ] || { log "FAILED: no $crashlab (build first)"; exit 1; }
id munge >/dev/null 2>&1 || skip "no 'munge' user (the munge package makes it)"

tmp=$(mktemp -d /tmp/crashlab-slurm.XXXXXX)
chmod 755 "$tmp"
cleanup() {
  local pids=() pidfile pid
  for pidfile in "$tmp/slurmd.pid" "$tmp/slurmctld.pid" "$tmp/munge/munged.pid"; do
    pid=$("${SUDO[@]}" cat "$pidfile" 2>/dev/null) && [ -n "$pid" ] && pids+=("$pid")
  done
  [ ${#pids[@]} -gt 0 ] && "${SUDO[@]}" kill "${pids[@]}" 2>/dev/null
  # Each of our daemons gone (by its pid alone) before the folder goes.
  for _ in $(seq 20); do
    local alive=0
    for pid in "${pids[@]}"; do "${SUDO[@]}" kill -0 "$pid" 2>/dev/null && alive=1; done
    [ $alive -eq 0 ] && break
    sleep 0.5
  done
  for pid in "${pids[@]}"; do "${SUDO[@]}" kill -9 "$pid" 2>/dev/null; done
  [ -n "${KEEP:-}" ] && { log "kept $tmp"; return; }
  "${SUDO[@]}" rm -rf "$tmp"
}
trap cleanup EXIT
show_logs() {
  for f in "$tmp"/munge/munged.log "$tmp"/slurmctld.log "$tmp"/slurmd.log; do
    [ -f "$f" ] && { echo "--- $f (last lines)"; "${SUDO[@]}" tail -n 15 "$f"; }
  done
}

# Free TCP ports of our own (another cluster on this machine keeps its own).
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
host=$(hostname -s)
cpus=$(nproc)

# munge: a generated key, the socket in our folder, run as the munge user.
mkdir -p "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
"${SUDO[@]}" chown -R munge:munge "$tmp/munge"
"${SUDO[@]}" chmod 700 "$tmp/munge"
"${SUDO[@]}" chmod 400 "$tmp/munge/munge.key"
socket=$tmp/munge/munge.socket
"${SUDO[@]}" chmod 711 "$tmp/munge"
"${SUDO[@]}" runuser -u munge -- /usr/sbin/munged --key-file="$tmp/munge/munge.key" \
  --socket="$socket" --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/munge/munged.log" \
  --seed-file="$tmp/munge/munged.seed" --force ||
  { show_logs; skip "munged does not start"; }

mkdir -p "$tmp/state" "$tmp/spool" "$tmp/out"
cat >"$tmp/slurm.conf" <<CONF
ClusterName=crashlabtest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SlurmdTimeout=30
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=crashlab Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$tmp/slurm.conf
"${SUDO[@]}" env SLURM_CONF="$SLURM_CONF" /usr/sbin/slurmctld -f "$SLURM_CONF" ||
  { show_logs; skip "slurmctld does not start"; }
"${SUDO[@]}" env SLURM_CONF="$SLURM_CONF" /usr/sbin/slurmd -f "$SLURM_CONF" -N "$host" ||
  { show_logs; skip "slurmd does not start"; }
state=""
for _ in $(seq 60); do
  state=$(sinfo -h -n "$host" -o %t 2>/dev/null)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || { show_logs; skip "the node did not come up (state '$state')"; }
log "cluster up: $(sinfo -h -o '%P %D node(s) %t %c cpu(s)') (slurmctld port $ctld_port, slurmd $slurmd_port, $(slurmctld -V))"

# One array: a shard per task, as docs/cluster.md submits it; then the merge
# and the byte comparison with the one-machine run. $1: batch or sweep,
# $2: the input, the rest its flags.
run_array() {
  local command=$1 input=$2 dir=$tmp/out/$1
  shift 2
  mkdir -p "$dir"
  cd "$dir" || return 1
  local start job
  start=$(date +%s.%N)
  job=$("${SUDO[@]}" env SLURM_CONF="$SLURM_CONF" CRASHLAB_COMMAND="$command" sbatch --parsable \
    --array=1-$tasks --chdir="$dir" "$root_dir/scripts/cluster/batch_array.sbatch" \
    "$crashlab" "$input" "$dir/shards" "$@") || { show_logs; log "FAILED: sbatch"; return 1; }
  log "array submitted: job $job, $tasks tasks of: crashlab $command $input $* --shard K/$tasks"
  for _ in $(seq 600); do
    [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break
    sleep 0.5
  done
  if [ -n "$(squeue -h -j "$job" 2>/dev/null)" ]; then
    squeue -j "$job"; show_logs; log "FAILED: the array did not finish in 300 s"; return 1
  fi
  local done_tasks=0 k out
  for k in $(seq $tasks); do
    out=$dir/slurm-${job}_$k.out
    if grep -q "task $k/$tasks done" "$out" 2>/dev/null; then
      done_tasks=$((done_tasks + 1))
      grep "^crashlab batch: task\|input(s) here\|draw(s) of" "$out" | sed "s/^/slurm_test:   [task $k] /"
    else
      log "task $k did not finish:"; cat "$out" 2>/dev/null; show_logs
    fi
  done
  log "$done_tasks of $tasks tasks done in $(python3 -c "print(f'{$(date +%s.%N) - $start:.1f}')") s"
  [ "$done_tasks" -eq $tasks ] || { log "FAILED"; return 1; }
  "$crashlab" merge "$dir"/shards/shard-* --out "$dir/merged" | sed "s/^/slurm_test:   /" ||
    { log "FAILED: merge"; return 1; }
  log "merged: $(ls "$dir"/shards | tr '\n' ' ')-> merged"
  "$crashlab" "$command" "$input" "$@" --out "$dir/one-machine" --quiet ||
    { log "FAILED: the one-machine $command"; return 1; }
  if diff -r "$dir/merged" "$dir/one-machine" >/dev/null; then
    log "identical: the merge of $tasks shards and the one-machine $command," \
      "$(find "$dir/merged" -type f | wc -l) files byte for byte"
  else
    diff -r "$dir/merged" "$dir/one-machine" | head -20
    log "FAILED: the merge differs from the one-machine run"
    return 1
  fi
}

run_array batch "$input" "${flags[@]}" || exit 1
if [ "$input" = "$root_dir/datasets/scenarios" ]; then
  run_array sweep "$root_dir/datasets/scenarios/t-bone.yaml" --draws 40 --seed 3 \
    --vary collision.restitution=0.1:0.6 --vary vehicles.red.start.speed_mps=0.3:0.5 || exit 1
fi
log "PASSED"
