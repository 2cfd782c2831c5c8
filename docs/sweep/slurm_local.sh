#!/usr/bin/env bash
# A sweep on a real Slurm of one node, this machine: checks that slurm_array.sh runs as a job
# array and that its shards merged give the same results as one local process, byte for byte.
#
#   docs/sweep/slurm_local.sh                      # from anywhere; needs root (Debian/Ubuntu)
#
# What it does:
#   1. installs Debian's slurm-wlm and munge with apt-get (no recommends) if slurmctld, slurmd,
#      sbatch, munged or another command it uses is missing (no service started by the install);
#   2. in a scratch folder (SWEEP_SLURM_DIR, else a fresh mktemp folder removed at the end),
#      writes a munge key and a one-node slurm.conf (this host at 127.0.0.1, its CPUs and memory
#      as `slurmd -C` finds them, select/cons_tres, proctrack/linuxproc, task/none, no
#      accounting, no cgroups), and starts munged, slurmctld and slurmd directly (no systemd);
#   3. waits for the node to be idle, submits slurm_array.sh as an array of SWEEP_SLURM_SHARDS
#      tasks and a merge job after it (--dependency=afterok), and waits for both;
#   4. checks that every task and the merge ended COMPLETED with exit 0 (accounting is off, so
#      from `scontrol show job`, which keeps finished jobs for MinJobAge);
#   5. runs the same sweep in one process (`chassis-sim sweep SWEEP --out DIR`) and compares
#      results.csv (and sweep.json, summary.md, map.png, map.svg) with the merged ones using cmp;
#   6. stops the daemons it started, whatever happened (the installed packages stay).
#
# Prints `verdict: identical ...` and exits 0 when the files are the same, 1 when they differ
# or a job failed, 2 when it cannot start (not root, no binary, busy ports, no apt-get).
#
# Environment (all optional):
#   CHASSIS_SIM             the binary (default: target/release/chassis-sim of this repository)
#   SWEEP                   the sweep file (default: scenarios/sweeps/smoke_short_turns.sweep.toml
#                           of this repository); relative paths are from the current folder
#   SWEEP_SLURM_SHARDS      array tasks (default 3)
#   SWEEP_SLURM_CPUS        CPUs per task, and so the threads of each shard (default 1)
#   SWEEP_SLURM_DIR         scratch folder for Slurm's state, logs and the outputs (kept)
#   SWEEP_SLURM_KEEP=1      keep the mktemp scratch folder too
#   SWEEP_SLURM_PORTS       slurmctld and slurmd ports (default "6817 6818"; must be free)
#   SWEEP_SLURM_TIMEOUT_S   longest wait for the jobs (default 600)
set -euo pipefail

REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
export PATH="$PATH:/usr/sbin:/sbin"
# Our Slurm only: no settings of another cluster (or of a job this runs inside) leak in.
unset "${!SBATCH_@}" "${!SLURM_@}"

SWEEP=${SWEEP:-$REPO/scenarios/sweeps/smoke_short_turns.sweep.toml}
CHASSIS_SIM=${CHASSIS_SIM:-$REPO/target/release/chassis-sim}
SHARDS=${SWEEP_SLURM_SHARDS:-3}
CPUS=${SWEEP_SLURM_CPUS:-1}
read -r CTLD_PORT SLURMD_PORT <<<"${SWEEP_SLURM_PORTS:-6817 6818}"
TIMEOUT_S=${SWEEP_SLURM_TIMEOUT_S:-600}
PACKAGES=(slurm-wlm munge)
ACTIVE=PD,R,CG,CF,S,RQ,RS,SO,ST # job states that are not yet over, for squeue -t

say() { printf 'slurm_local: %s\n' "$*"; }
fail() { # fail CODE MESSAGE: print MESSAGE and exit with CODE
    local code=$1
    shift
    printf 'slurm_local: error: %s\n' "$*" >&2
    exit "$code"
}
now_ms() { date +%s%3N; }
seconds_since() { # seconds_since START_MS: elapsed seconds, one decimal
    local d=$(($(now_ms) - $1))
    printf '%d.%d' $((d / 1000)) $((d % 1000 / 100))
}

# ---- what is needed before anything is touched ---------------------------------------------
if [[ $CHASSIS_SIM != */* ]]; then # a command name: on the PATH
    CHASSIS_SIM=$(command -v "$CHASSIS_SIM" || echo "$CHASSIS_SIM (not on the PATH)")
fi
if [[ ! -f $CHASSIS_SIM || ! -x $CHASSIS_SIM ]]; then
    printf 'slurm_local: no chassis-sim binary at %s\n' "$CHASSIS_SIM" >&2
    printf 'build it first:  cargo build --release --bin chassis-sim\n' >&2
    printf 'or name one:     CHASSIS_SIM=/path/to/chassis-sim %s\n' "$0" >&2
    exit 2
fi
# Relative paths are from where the script was started; the jobs run in the repository.
CHASSIS_SIM=$(cd "$(dirname "$CHASSIS_SIM")" && pwd)/$(basename "$CHASSIS_SIM")
[[ -f $SWEEP ]] || fail 2 "no sweep file $SWEEP"
SWEEP=$(cd "$(dirname "$SWEEP")" && pwd)/$(basename "$SWEEP")
cd "$REPO"
[[ $SHARDS =~ ^[1-9][0-9]*$ && $CPUS =~ ^[1-9][0-9]*$ ]] ||
    fail 2 "SWEEP_SLURM_SHARDS and SWEEP_SLURM_CPUS must be positive integers"
[[ $(id -u) == 0 ]] || fail 2 "needs root (it installs packages and runs the Slurm daemons)"

port_busy() { (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
for p in "$CTLD_PORT" "$SLURMD_PORT"; do
    ! port_busy "$p" ||
        fail 2 "port $p is in use (another Slurm?): set SWEEP_SLURM_PORTS=\"CTLD SLURMD\" to free ones"
done

# ---- cleanup, whatever happens from here on ------------------------------------------------
SCRATCH=
OWN_SCRATCH=
OWN_POLICY=
MUNGED_PID=
CTLD_PID=
SLURMD_PID=
JOBS=()

stop() { # stop PID NAME: TERM, up to 15 s, then KILL
    local pid=$1 name=$2 i
    [[ -n $pid ]] && kill -0 "$pid" 2>/dev/null || return 0
    kill -TERM "$pid" 2>/dev/null || true
    for ((i = 0; i < 150; i++)); do
        kill -0 "$pid" 2>/dev/null || break
        sleep 0.1
    done
    if kill -0 "$pid" 2>/dev/null; then
        say "$name ($pid) did not stop: killed"
        kill -KILL "$pid" 2>/dev/null || true
    fi
    wait "$pid" 2>/dev/null || true
}

show_logs() {
    [[ -n $SCRATCH && -d $SCRATCH/log ]] || return 0
    local f
    for f in "$SCRATCH"/log/*.log "$SCRATCH"/log/jobs/*.out; do
        [[ -s $f ]] || continue
        printf '\n---- %s (last lines) ----\n' "$f" >&2
        tail -n 25 "$f" >&2
    done
}

cleanup() {
    local rc=$?
    set +e
    trap - EXIT INT TERM
    if ((${#JOBS[@]})) && [[ -n $CTLD_PID ]] && kill -0 "$CTLD_PID" 2>/dev/null; then
        scancel "${JOBS[@]}" 2>/dev/null
        local i
        for ((i = 0; i < 30; i++)); do # let the steps end before slurmd goes
            [[ -z $(squeue -h -j "$(IFS=,; echo "${JOBS[*]}")" -t "$ACTIVE" -o %i 2>/dev/null) ]] && break
            sleep 1
        done
    fi
    stop "$SLURMD_PID" slurmd
    stop "$CTLD_PID" slurmctld
    stop "$MUNGED_PID" munged
    [[ -n $OWN_POLICY ]] && rm -f /usr/sbin/policy-rc.d
    if ((rc != 0)); then
        show_logs
    fi
    if [[ -n $OWN_SCRATCH ]]; then
        if [[ ${SWEEP_SLURM_KEEP:-} == 1 ]]; then
            say "kept $SCRATCH"
        else
            rm -rf "$SCRATCH"
        fi
    fi
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

T_START=$(now_ms)

# ---- 1. the packages -----------------------------------------------------------------------
missing=()
for c in slurmctld slurmd sbatch squeue scontrol sinfo scancel munged mungekey; do
    command -v "$c" >/dev/null || missing+=("$c")
done
if ((${#missing[@]})); then
    command -v apt-get >/dev/null || fail 2 "missing ${missing[*]} and no apt-get to install ${PACKAGES[*]}"
    say "installing ${PACKAGES[*]} (missing: ${missing[*]})"
    t=$(now_ms)
    if [[ ! -e /usr/sbin/policy-rc.d ]]; then # no service starts during the install
        printf '#!/bin/sh\nexit 101\n' >/usr/sbin/policy-rc.d
        chmod 755 /usr/sbin/policy-rc.d
        OWN_POLICY=1
    fi
    export DEBIAN_FRONTEND=noninteractive
    apt_install() { apt-get install -y -q --no-install-recommends "${PACKAGES[@]}"; }
    if ! apt_install; then
        say "install failed: apt-get update and again"
        apt-get update -q
        apt_install
    fi
    if [[ -n $OWN_POLICY ]]; then
        rm -f /usr/sbin/policy-rc.d
        OWN_POLICY=
    fi
    say "installed in $(seconds_since "$t") s"
fi
T_RUN=$(now_ms)

# ---- 2. the scratch folder, munge, slurm.conf, the daemons ---------------------------------
if [[ -n ${SWEEP_SLURM_DIR:-} ]]; then
    mkdir -p "$SWEEP_SLURM_DIR"
    SCRATCH=$(cd "$SWEEP_SLURM_DIR" && pwd)
    rm -rf "$SCRATCH"/{state,spool,run,log,out,slurm.conf}
else
    SCRATCH=$(mktemp -d "${TMPDIR:-/tmp}/chassis-slurm.XXXXXX")
    OWN_SCRATCH=1
fi
# Unix sockets (munge's, slurmd's per step) live under it: keep the path short.
((${#SCRATCH} <= 60)) || fail 2 "scratch folder path too long for Unix sockets: $SCRATCH"
mkdir -p "$SCRATCH"/{state,spool,run,log/jobs,out}
# munged wants its socket's folders searchable by all and writable by none but their owner.
mkdir -p -m 755 "$SCRATCH/munge"
chmod 755 "$SCRATCH" "$SCRATCH/munge"
say "scratch folder $SCRATCH"

KEY=$SCRATCH/munge/munge.key
SOCKET=$SCRATCH/munge/munge.socket
if [[ ! -e $KEY ]]; then
    mungekey --create --keyfile="$KEY" >/dev/null
fi
chmod 400 "$KEY"
munged --foreground --key-file="$KEY" --socket="$SOCKET" --pid-file="$SCRATCH/run/munged.pid" \
    --seed-file="$SCRATCH/munge/munged.seed" --log-file="$SCRATCH/log/munged.log" \
    >>"$SCRATCH/log/munged.log" 2>&1 &
MUNGED_PID=$!
for ((i = 0; i < 100; i++)); do
    [[ -S $SOCKET ]] && break
    kill -0 "$MUNGED_PID" 2>/dev/null || fail 1 "munged stopped (see its log above)"
    sleep 0.1
done
munge -n -S "$SOCKET" | unmunge -S "$SOCKET" >/dev/null || fail 1 "munge does not answer on $SOCKET"

HOST=$(hostname -s 2>/dev/null || uname -n)
HOST=${HOST%%.*}
# The node as slurmd sees it (CPUs, sockets, cores, threads, memory), so it is not drained for
# a mismatch; without slurmd -C, nproc and /proc/meminfo.
hw=$(slurmd -C 2>/dev/null | sed -n 's/^NodeName=[^ ]* //p' | head -n 1 || true)
if [[ -z $hw ]]; then
    hw="CPUs=$(nproc) RealMemory=$(($(awk '/^MemTotal:/ {print $2}' /proc/meminfo) / 1024))"
fi
export SLURM_CONF=$SCRATCH/slurm.conf
cat >"$SLURM_CONF" <<EOF
# One node, this machine, written by docs/sweep/slurm_local.sh for one run.
ClusterName=chassis-local
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SOCKET
StateSaveLocation=$SCRATCH/state
SlurmdSpoolDir=$SCRATCH/spool
SlurmctldPidFile=$SCRATCH/run/slurmctld.pid
SlurmdPidFile=$SCRATCH/run/slurmd.pid
SlurmctldLogFile=$SCRATCH/log/slurmctld.log
SlurmdLogFile=$SCRATCH/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
# Schedule a batch job at once (the default defers it up to 3 s, for high submission rates).
SchedulerParameters=batch_sched_delay=0
MpiDefault=none
SwitchType=switch/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MailProg=/bin/true
ReturnToService=2
# Finished jobs stay in slurmctld (and \`scontrol show job\`) this long: with accounting off,
# that is where their exit codes are read.
MinJobAge=3600
NodeName=$HOST NodeAddr=127.0.0.1 NodeHostname=$HOST $hw State=UNKNOWN
PartitionName=local Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF

slurmctld -D -f "$SLURM_CONF" >>"$SCRATCH/log/slurmctld.out" 2>&1 &
CTLD_PID=$!
slurmd -D -N "$HOST" -f "$SLURM_CONF" >>"$SCRATCH/log/slurmd.out" 2>&1 &
SLURMD_PID=$!

deadline=$((SECONDS + 60))
while :; do
    state=$(sinfo -h -n "$HOST" -o %t 2>/dev/null || true)
    [[ $state == idle ]] && break
    kill -0 "$CTLD_PID" 2>/dev/null || fail 1 "slurmctld stopped (see its log above)"
    kill -0 "$SLURMD_PID" 2>/dev/null || fail 1 "slurmd stopped (see its log above)"
    ((SECONDS < deadline)) ||
        fail 1 "node $HOST not idle after 60 s (state: ${state:-none}; $(scontrol show node "$HOST" 2>&1 | grep -o 'Reason=.*' || true))"
    sleep 0.5
done
say "Slurm up: node $HOST ($hw) idle, $(seconds_since "$T_RUN") s"

# ---- 3. the array and the merge ------------------------------------------------------------
OUT=$SCRATCH/out/slurm
T_JOBS=$(now_ms)
array_id=$(SWEEP=$SWEEP OUT=$OUT CHASSIS_SIM=$CHASSIS_SIM \
    sbatch --parsable --array="1-$SHARDS" --cpus-per-task="$CPUS" --chdir="$REPO" \
    --output="$SCRATCH/log/jobs/sweep-%A_%a.out" docs/sweep/slurm_array.sh)
array_id=${array_id%%;*}
JOBS+=("$array_id")
shard_dirs=()
for ((k = 1; k <= SHARDS; k++)); do
    shard_dirs+=("$OUT/shard-$k")
done
merge_cmd=$(printf '%q ' "$CHASSIS_SIM" merge "${shard_dirs[@]}" --out "$OUT/merged")
merge_id=$(sbatch --parsable --job-name=chassis-merge --dependency="afterok:$array_id" \
    --kill-on-invalid-dep=yes --cpus-per-task=1 --chdir="$REPO" \
    --output="$SCRATCH/log/jobs/merge-%j.out" --wrap "$merge_cmd")
merge_id=${merge_id%%;*}
JOBS+=("$merge_id")
say "submitted array job $array_id (tasks 1-$SHARDS, $CPUS CPU each) and merge job $merge_id"

deadline=$((SECONDS + TIMEOUT_S))
while [[ -n $(squeue -h -j "$array_id,$merge_id" -t "$ACTIVE" -o %i 2>/dev/null) ]]; do
    ((SECONDS < deadline)) || fail 1 "jobs not done after $TIMEOUT_S s: $(squeue -h -j "$array_id,$merge_id" -o '%i %T %r' 2>&1 | paste -sd ,)"
    kill -0 "$CTLD_PID" 2>/dev/null || fail 1 "slurmctld stopped (see its log above)"
    sleep 1
done
T_JOBS_S=$(seconds_since "$T_JOBS")

# ---- 4. every task and the merge ended well ------------------------------------------------
# One line per job: "JobId=... ArrayJobId=... ArrayTaskId=K ... JobState=COMPLETED ... ExitCode=0:0".
jobs_ok=1
check_job() { # check_job ID EXPECTED_COUNT NAME
    local lines ok
    lines=$(scontrol -o show job "$1" 2>&1 || true)
    ok=$(grep -c 'JobState=COMPLETED .*ExitCode=0:0' <<<"$lines" || true)
    if [[ $ok != "$2" ]]; then
        jobs_ok=
        printf 'slurm_local: %s: %s of %s ended COMPLETED with exit 0:\n' "$3" "$ok" "$2" >&2
        local line
        while read -r line; do
            printf '  %s\n' "$(grep -o '\(^JobId\|ArrayTaskId\|JobState\|Reason\|ExitCode\)=[^ ]*' <<<"$line" |
                paste -sd ' ')" >&2
        done <<<"$lines"
    fi
}
check_job "$array_id" "$SHARDS" "array job $array_id"
check_job "$merge_id" 1 "merge job $merge_id"
for ((k = 1; k <= SHARDS; k++)); do
    log=$SCRATCH/log/jobs/sweep-${array_id}_$k.out
    printf '  task %d: %s\n' "$k" "$(grep -m 1 ' cases (shard ' "$log" 2>/dev/null || echo "no summary line in $log")"
done
printf '  merge:  %s\n' "$(head -n 1 "$SCRATCH/log/jobs/merge-$merge_id.out" 2>/dev/null || echo '(no log)')"
[[ -n $jobs_ok ]] || fail 1 "a Slurm job failed"
say "Slurm sweep: $SHARDS tasks and the merge done in $T_JOBS_S s"

# ---- 5. the same sweep in one process, compared ---------------------------------------------
LOCAL=$SCRATCH/out/local
t=$(now_ms)
rc=0
"$CHASSIS_SIM" sweep "$SWEEP" --out "$LOCAL" --quiet >"$SCRATCH/log/local.out" 2>&1 || rc=$?
printf '  local:  %s\n' "$(head -n 1 "$SCRATCH/log/local.out")"
((rc == 0)) || fail 1 "the local sweep exited $rc: $(cat "$SCRATCH/log/local.out")"
say "local sweep done in $(seconds_since "$t") s"

[[ -f $LOCAL/results.csv && -f $OUT/merged/results.csv ]] || fail 1 "a results.csv is missing"
same=()
differ=()
for f in results.csv sweep.json summary.md map.png map.svg; do
    [[ -e $LOCAL/$f || -e $OUT/merged/$f ]] || continue
    if cmp -s "$LOCAL/$f" "$OUT/merged/$f"; then
        same+=("$f")
    else
        differ+=("$f")
        cmp "$LOCAL/$f" "$OUT/merged/$f" >&2 || true
    fi
done
cases=$(($(wc -l <"$LOCAL/results.csv") - 1))
say "$(seconds_since "$T_START") s in all, $(seconds_since "$T_RUN") s without the install"
if ((${#differ[@]})); then
    printf 'verdict: DIFFERENT: %s differ between the merged Slurm shards and the local run (same: %s)\n' \
        "${differ[*]}" "${same[*]:-none}"
    exit 1
fi
printf 'verdict: identical: %s byte for byte, %d cases from %d Slurm array tasks merged and from one local process\n' \
    "${same[*]}" "$cases" "$SHARDS"
