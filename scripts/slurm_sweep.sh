#!/usr/bin/env bash
# A sharded sweep on a real scheduler: starts a one-node Slurm (Debian's slurm-wlm and munge,
# run as root, configured in a temporary directory), submits `solar-uav sweep k` as an array
# job of 4 shards and `solar-uav merge` as a job behind it (--dependency=afterok), and compares
# the merged result with the unsharded sweep (equal but for the measured computation-time
# columns). docs/PERFORMANCE.md, "Sweeps on a Slurm cluster", has the same for a real cluster.
#
#   scripts/slurm_sweep.sh                      build target/release/solar-uav if needed, then run
#   SOLAR_UAV_BIN=target/debug/solar-uav scripts/slurm_sweep.sh
#   SLURM_SWEEP_KEEP=1 scripts/slurm_sweep.sh   keep the temporary directory (path printed)
#   scripts/slurm_sweep.sh --compare MERGED UNSHARDED   only the comparison of two sweep folders
#
# Exit status: 0 PASS; 1 FAIL (a shard failed, merge failed, or the outputs differ);
# 77 Slurm cannot be installed or cannot run here (one line says why; .ci/run reports a skip).
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/.." && pwd)
SHARDS_N=4
# K = 500 adds feasible tours (seed 1), so that the comparison covers the energy columns too;
# K = 40 and 80 find no tour on the built-in scenario. Twelve cases, a few seconds in all.
SWEEP_FLAGS=(--k "40,80,500" --seeds 1-2)

skip() { echo "slurm_sweep: SKIP: $*" >&2; exit 77; }
fail() { echo "slurm_sweep: FAIL: $*"; exit 1; }

# drop_columns REGEX FILE: FILE (a CSV without quoted fields) without the columns whose header
# name matches REGEX; fails when no column matches.
drop_columns() {
    awk -F, -v re="$1" '
        NR == 1 { for (i = 1; i <= NF; i++) if ($i ~ re) drop[i] = 1; n = length(drop) }
        NR == 1 && n == 0 { print "no column matching " re > "/dev/stderr"; exit 3 }
        { out = ""; sep = ""
          for (i = 1; i <= NF; i++) if (!(i in drop)) { out = out sep $i; sep = "," }
          print out }' "$2"
}

# compare MERGED UNSHARDED: prints PASS or FAIL; returns 0 or 1.
compare() {
    local merged=$1 unsharded=$2 ok=1 name re rows
    for name in sweep_k.csv sweep_k_summary.csv; do
        case $name in
            sweep_k.csv) re='^computation_time_s$' ;;
            *) re='^computation_time_' ;;
        esac
        for d in "$merged" "$unsharded"; do
            [ -s "$d/$name" ] || { echo "slurm_sweep: FAIL: $d/$name missing or empty"; return 1; }
        done
        if ! diff -u --label "unsharded/$name" --label "merged/$name" \
            <(drop_columns "$re" "$unsharded/$name") <(drop_columns "$re" "$merged/$name"); then
            echo "slurm_sweep: $name differs (above) without the columns matching $re"
            ok=0
        fi
    done
    rows=$(($(wc -l <"$merged/sweep_k.csv") - 1))
    if [ "$ok" = 1 ]; then
        echo "slurm_sweep: PASS: merged shards equal the unsharded sweep ($rows rows of sweep_k.csv" \
            "and sweep_k_summary.csv, computation_time_* columns left out)"
        return 0
    fi
    echo "slurm_sweep: FAIL: merged shards differ from the unsharded sweep"
    return 1
}

if [ "${1:-}" = --compare ]; then
    [ $# = 3 ] || { echo "usage: $0 --compare MERGED_DIR UNSHARDED_DIR" >&2; exit 2; }
    if compare "$2" "$3"; then exit 0; fi
    exit 1
fi
[ $# = 0 ] || { echo "usage: $0 [--compare MERGED_DIR UNSHARDED_DIR]" >&2; exit 2; }

START=$SECONDS
say() { echo "== slurm_sweep [+$((SECONDS - START)) s]: $*"; }

# ---- Slurm and munge ----
[ "$(id -u)" = 0 ] || skip "needs root (starts munged, slurmctld and slurmd as root)"
have_all() { command -v munged && command -v slurmctld && command -v slurmd && command -v sbatch; } >/dev/null
if ! have_all; then
    command -v apt-get >/dev/null || skip "slurm-wlm/munge not installed and no apt-get to install them"
    say "installing slurm-wlm and munge (Debian packages)"
    if ! { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge; } >&2; then
        skip "apt-get could not install slurm-wlm and munge"
    fi
    have_all || skip "slurm-wlm/munge installed but munged, slurmctld, slurmd or sbatch is not on PATH"
fi
say "$(slurmctld -V), $(munged -V 2>&1 | head -n 1)"

# ---- the binary ----
if [ -n "${SOLAR_UAV_BIN:-}" ]; then
    BIN=$(realpath "$SOLAR_UAV_BIN")
else
    BIN=$ROOT/target/release/solar-uav
    say "cargo build --release -p solar-uav"
    (cd "$ROOT" && CARGO_INCREMENTAL=0 cargo build --release --locked -p solar-uav) \
        || fail "cargo build --release -p solar-uav failed"
fi
[ -x "$BIN" ] || fail "no solar-uav binary at $BIN"
say "binary $BIN"

# ---- the temporary directory and the cleanup ----
TMP=$(mktemp -d /tmp/slurm-sweep.XXXXXX)
chmod 755 "$TMP"  # munged wants its socket reachable by all; the key stays in a 0700 folder
PIDS=() NAMES=() JOBS=()
# shellcheck disable=SC2317  # invoked by the EXIT trap
cleanup() {
    local rc=$? pid
    # Jobs still running (a timeout, an interruption) are cancelled before slurmd stops.
    if [ "${#JOBS[@]}" -gt 0 ] && [ -n "$(squeue -h -o %i 2>/dev/null)" ]; then
        scancel "${JOBS[@]}" 2>/dev/null || true
        sleep 2
    fi
    for pid in "${PIDS[@]}"; do kill "$pid" 2>/dev/null || true; done
    for pid in "${PIDS[@]}"; do wait "$pid" 2>/dev/null || true; done
    if [ -n "${SLURM_SWEEP_KEEP:-}" ]; then
        echo "slurm_sweep: kept $TMP (daemons stopped)" >&2
    else
        rm -rf "$TMP"
    fi
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

mkdir -p "$TMP"/{munge,state,spool,log,run,status,out}
chmod 700 "$TMP/munge"
show_logs() {
    local f
    # The daemons' own output (with -D it holds what their log files hold, and also what they
    # print before they open them), munged's log and the job's output files.
    for f in "$TMP"/log/munged.log "$TMP"/log/*.out; do
        [ -s "$f" ] || continue
        echo "---- $f (last 30 lines)" >&2
        tail -n 30 "$f" >&2
    done
}
# A daemon's first fatal line, else its last line.
last_words() {
    local f=$TMP/log/$1.out
    [ "$1" = munged ] && f=$TMP/log/munged.log
    grep -h -m 1 fatal "$f" 2>/dev/null || tail -n 1 "$f" 2>/dev/null || echo "no output"
}
daemons_failed() { show_logs; skip "$*"; }

# Two free TCP ports for slurmctld and slurmd (other runs on this machine may use 6817/6818).
port_free() { ! ss -Htln "sport = :$1" 2>/dev/null | grep -q .; }
pick_port() {
    local p
    for _ in $(seq 50); do
        p=$((20000 + RANDOM % 20000))
        if port_free "$p" && port_free "$((p + 1))"; then echo "$p"; return 0; fi
    done
    return 1
}
PORT=$(pick_port) || skip "no two free TCP ports for slurmctld and slurmd"

# ---- munge ----
MUNGE_SOCKET=$TMP/run/munge.socket
dd if=/dev/urandom of="$TMP/munge/munge.key" bs=1024 count=1 status=none
chown root:root "$TMP/munge/munge.key"
chmod 400 "$TMP/munge/munge.key"
munged --foreground --force --key-file="$TMP/munge/munge.key" --socket="$MUNGE_SOCKET" \
    --pid-file="$TMP/run/munged.pid" --log-file="$TMP/log/munged.log" \
    --seed-file="$TMP/munge/munged.seed" >>"$TMP/log/munged.log" 2>&1 &
PIDS+=($!) NAMES+=(munged)
for _ in $(seq 50); do [ -S "$MUNGE_SOCKET" ] && break; sleep 0.1; done
if ! munge -n -S "$MUNGE_SOCKET" | unmunge -S "$MUNGE_SOCKET" >/dev/null 2>&1; then
    daemons_failed "munged did not start or cannot encode/decode a credential (log above)"
fi

# ---- slurm.conf: one node, this host ----
HOST=$(hostname -s)
NODE_LINE=$(slurmd -C 2>/dev/null | head -n 1) || true
case $NODE_LINE in
    NodeName=*) ;;
    *) NODE_LINE="NodeName=$HOST CPUs=$(nproc) RealMemory=$(free -m | awk '/^Mem:/ {print $2}')" ;;
esac
export SLURM_CONF=$TMP/slurm.conf
cat >"$SLURM_CONF" <<EOF
# One-node Slurm for scripts/slurm_sweep.sh (temporary).
ClusterName=solaruav
SlurmctldHost=$HOST
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$MUNGE_SOCKET
StateSaveLocation=$TMP/state
SlurmdSpoolDir=$TMP/spool
SlurmctldPidFile=$TMP/run/slurmctld.pid
SlurmdPidFile=$TMP/run/slurmd.pid
SlurmctldLogFile=$TMP/log/slurmctld.log
SlurmdLogFile=$TMP/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
$NODE_LINE State=UNKNOWN
PartitionName=sweep Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF

slurmctld -D -i -f "$SLURM_CONF" >>"$TMP/log/slurmctld.out" 2>&1 &
PIDS+=($!) NAMES+=(slurmctld)
slurmd -D -f "$SLURM_CONF" -N "$HOST" >>"$TMP/log/slurmd.out" 2>&1 &
PIDS+=($!) NAMES+=(slurmd)

state=""
for _ in $(seq 60); do
    state=$(sinfo -h -N -n "$HOST" -o '%T' 2>/dev/null || true)
    [ "$state" = idle ] && break
    for i in "${!PIDS[@]}"; do
        kill -0 "${PIDS[$i]}" 2>/dev/null || daemons_failed "${NAMES[$i]} exited while starting" \
            "($(last_words "${NAMES[$i]}"); logs above)"
    done
    sleep 1
done
[ "$state" = idle ] || daemons_failed "node $HOST not idle after 60 s (sinfo: '${state:-no answer}'; logs above)"
say "slurm up on $HOST (ports $PORT, $((PORT + 1))): $(sinfo -h -o '%P %D %T %C')"

# ---- the array job ----
SHARDS=$TMP/out/shards MERGED=$TMP/out/merged UNSHARDED=$TMP/out/unsharded
JOB=$TMP/sweep_k.sbatch
cat >"$JOB" <<EOF
#!/bin/bash
#SBATCH --job-name=sweep-k
#SBATCH --array=1-$SHARDS_N
#SBATCH --cpus-per-task=1
#SBATCH --output=$TMP/log/sweep-k-%A_%a.out
# Shard \$SLURM_ARRAY_TASK_ID of $SHARDS_N; records its exit status (no slurmdbd, so no sacct).
echo "task \$SLURM_ARRAY_TASK_ID on \$(hostname -s) from \$(date +%T)"
status=0
"$BIN" sweep k ${SWEEP_FLAGS[*]} --shard "\$SLURM_ARRAY_TASK_ID/$SHARDS_N" \\
    --threads "\${SLURM_CPUS_PER_TASK:-1}" --out "$SHARDS" --quiet --resume || status=\$?
echo "task \$SLURM_ARRAY_TASK_ID: exit \$status at \$(date +%T)"
echo "\$status" >"$TMP/status/\$SLURM_ARRAY_TASK_ID"
exit "\$status"
EOF

# wait_job ID WHAT: polls squeue until job ID (all its array tasks) has left the queue.
# (sbatch --wait polls with a growing interval, which here added half a minute.)
wait_job() {
    local waited=0
    while [ -n "$(squeue -h -j "$1" -o %i 2>/dev/null)" ]; do
        [ "$waited" -lt 300 ] || { show_logs; fail "$2 $1 not finished after 300 s"; }
        sleep 1
        waited=$((waited + 1))
    done
}

# As on a cluster: the array job, and the merge behind it with --dependency=afterok.
say "sbatch $JOB, then the merge with --dependency=afterok"
JOBID=$(sbatch --parsable "$JOB") || fail "sbatch refused $JOB"
JOBID=${JOBID%%;*}
JOBS+=("$JOBID")
MERGE_ID=$(sbatch --parsable --dependency="afterok:$JOBID" --job-name=sweep-k-merge \
    --cpus-per-task=1 --output="$TMP/log/sweep-k-merge-%j.out" \
    --wrap "status=0; '$BIN' merge '$SHARDS' --out '$MERGED' || status=\$?; echo \$status >'$TMP/status/merge'; exit \$status") \
    || fail "sbatch refused the merge job"
MERGE_ID=${MERGE_ID%%;*}
JOBS+=("$MERGE_ID")
wait_job "$JOBID" "array job"
say "array job $JOBID finished"
bad=0
for i in $(seq "$SHARDS_N"); do
    st=$(cat "$TMP/status/$i" 2>/dev/null || echo "none")
    echo "   task $i: exit $st"
    [ "$st" = 0 ] || bad=1
done
if [ "$bad" = 1 ]; then
    scancel "$MERGE_ID" 2>/dev/null || true
    show_logs
    fail "array job $JOBID: not every shard succeeded (exit status files above)"
fi
wait_job "$MERGE_ID" "merge job"
st=$(cat "$TMP/status/merge" 2>/dev/null || echo "none")
say "merge job $MERGE_ID finished: exit $st"
cat "$TMP"/log/sweep-k-merge-*.out 2>/dev/null || true
[ "$st" = 0 ] || fail "merge job $MERGE_ID: solar-uav merge exited $st"

# ---- the unsharded sweep, the comparison ----
say "unsharded sweep"
"$BIN" sweep k "${SWEEP_FLAGS[@]}" --out "$UNSHARDED" --quiet || fail "unsharded sweep exited $?"
[ -z "${SLURM_SWEEP_KEEP:-}" ] || echo "slurm_sweep: merged $MERGED, unsharded $UNSHARDED"
rc=0
compare "$MERGED" "$UNSHARDED" || rc=1
echo "slurm_sweep: $((SECONDS - START)) s"
exit "$rc"
