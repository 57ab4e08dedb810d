#!/usr/bin/env bash
# Proves `tacsim sweep` on real distributed engines, on this one machine:
#   1. the sweep run locally with GNU parallel (the reference);
#   2. the same job list as a job array through a real single-node Slurm (Debian's slurmctld,
#      slurmd and munge, started here on localhost with a generated slurm.conf and munge key,
#      stopped afterwards);
#   3. the same sweep through GNU parallel --sshlogin to an sshd on 127.0.0.1 (a generated host
#      key and client key, loopback only, stopped afterwards).
# Then it checks that the three merged sweep.csv files are identical once the columns that
# measure wall-clock time (run.wall_time_s, run.realtime_factor, mpc.solve_us_*) are dropped, and
# that every run's log.csv is byte-identical across the three engines.
#
#   tools/sweep_cluster.sh [--engines local,slurm,ssh] [--spec SPEC] [--out DIR] [--tacsim BIN]
#                          [--no-install]
#
# Defaults: all three engines, scenes/sweeps/cluster_check.yaml, out/cluster, build/tools/tacsim.
# Exit 0 when every requested engine ran and matched; 1 on a mismatch or a failed run; 77 when a
# daemon cannot start on this machine (the ctest wrapper reports that as skipped). Must run as
# root (the daemons run as root; Slurm's SlurmUser and munge's key owner are root). Installs the
# Debian packages it needs with apt-get (idempotently, tools/deps.sh --cluster), unless
# --no-install is given (the ctest wrapper): then a missing daemon is a skip. Under CI=true a skip
# is a failure (exit 1): CI installs the daemons, so a skip there means the check did not run.
set -euo pipefail
skip_code=77
if [ "${CI:-}" = true ]; then skip_code=1; fi
cd "$(dirname "$0")/.."
root_dir=$PWD

engines="local,slurm,ssh"
spec="scenes/sweeps/cluster_check.yaml"
out="out/cluster"
tacsim="build/tools/tacsim"
install=1
while [ $# -gt 0 ]; do
  case "$1" in
    --engines) engines="$2"; shift 2 ;;
    --spec) spec="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --tacsim) tacsim="$2"; shift 2 ;;
    --no-install) install=0; shift ;;
    -h|--help) sed -n '2,23p' "$0"; exit 0 ;;
    *) echo "sweep_cluster: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[ -x "$tacsim" ] || { echo "sweep_cluster: no tacsim binary at $tacsim (build first)" >&2; exit 2; }
[ -f "$spec" ] || { echo "sweep_cluster: no SPEC at $spec" >&2; exit 2; }
tacsim=$(realpath "$tacsim")
spec=$(realpath "$spec")
mkdir -p "$out"
out=$(realpath "$out")
[[ ",$engines," == *,local,* ]] || engines="local,$engines"   # the reference is always run

if [[ ",$engines," == *,slurm,* || ",$engines," == *,ssh,* ]]; then
  if [ "$(id -u)" != 0 ]; then echo "sweep_cluster: SKIP: the daemons need root" >&2; exit $skip_code; fi
  if [ $install = 1 ]; then
    source tools/deps.sh
    tacsim_install_deps "${TACSIM_CLUSTER_PACKAGES[@]}" >/dev/null
  fi
  for b in munged slurmctld slurmd sbatch sinfo scontrol /usr/sbin/sshd ssh ssh-keygen; do
    command -v "$b" >/dev/null || { echo "sweep_cluster: SKIP: $b is not installed (bash tools/deps.sh --cluster)" >&2; exit $skip_code; }
  done
fi

# Daemon state lives in one private folder, removed with every daemon on exit.
state=$(mktemp -d /tmp/tacsim-cluster.XXXXXX)
chmod 700 "$state"
pids=()
cleanup() {
  if [ -n "${SLURM_CONF:-}" ]; then scontrol shutdown >/dev/null 2>&1 || true; fi
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  rm -rf "$state"
}
trap cleanup EXIT

skip() { echo "sweep_cluster: SKIP: $*" >&2; exit $skip_code; }

# Waits up to $1 seconds for the command "${@:2}" to succeed.
wait_for() {
  local limit=$1; shift
  local t=0
  until "$@" >/dev/null 2>&1; do
    sleep 0.5
    t=$((t + 1))
    [ $t -lt $((2 * limit)) ] || return 1
  done
}

run_local() {
  rm -rf "$out/local"
  "$tacsim" sweep "$spec" --out "$out/local" --jobs "$(nproc)" >"$out/local.log" 2>&1
}

# A single-node Slurm: one node (this host) with every core, one partition, no accounting, no
# cgroups (proctrack/linuxproc, task/none), on ports of its own so that a system Slurm, if any,
# is left alone.
run_slurm() {
  local host
  host=$(hostname -s)
  mkdir -p "$state/munge" "$state/slurm/spool" "$state/slurm/state"
  chmod 700 "$state/munge"
  dd if=/dev/urandom of="$state/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$state/munge/munge.key"
  munged --force --key-file="$state/munge/munge.key" --socket="$state/munge/munge.socket" \
    --pid-file="$state/munge/munged.pid" --log-file="$state/munge/munged.log" \
    --seed-file="$state/munge/munged.seed" || skip "munged did not start ($(tail -n 3 "$state/munge/munged.log" 2>/dev/null))"
  pids+=("$(cat "$state/munge/munged.pid")")
  cat >"$state/slurm/slurm.conf" <<EOF
ClusterName=tacsim
SlurmctldHost=$host
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
AuthInfo=socket=$state/munge/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$state/slurm/state
SlurmdSpoolDir=$state/slurm/spool
SlurmctldPidFile=$state/slurm/slurmctld.pid
SlurmdPidFile=$state/slurm/slurmd.pid
SlurmctldLogFile=$state/slurm/slurmctld.log
SlurmdLogFile=$state/slurm/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=sweep Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF="$state/slurm/slurm.conf"
  slurmctld -D -i -f "$SLURM_CONF" >"$state/slurm/slurmctld.out" 2>&1 &
  pids+=($!)
  slurmd -D -f "$SLURM_CONF" >"$state/slurm/slurmd.out" 2>&1 &
  pids+=($!)
  wait_for 30 sh -c "sinfo -h -N -o '%t' | grep -qE '^(idle|mix|alloc)'" ||
    skip "slurmctld/slurmd did not come up: $(tail -n 3 "$state/slurm/slurmctld.log" "$state/slurm/slurmd.log" 2>/dev/null | tr '\n' ' ')"

  # The recipe of tools/README.md: the job list, a job array over its lines, then merge only.
  rm -rf "$out/slurm"
  "$tacsim" sweep "$spec" --out "$out/slurm" --dry-run >"$out/slurm.log" 2>&1
  local n
  n=$(wc -l <"$out/slurm/jobs.txt")
  cat >"$state/slurm/sweep.sbatch" <<EOF
#!/bin/bash
#SBATCH --job-name=tacsim-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=$out/slurm/slurm_%A_%a.out
sed -n "\${SLURM_ARRAY_TASK_ID}p" "$out/slurm/jobs.txt" | bash
EOF
  sbatch --wait --array=1-"$n" "$state/slurm/sweep.sbatch" >>"$out/slurm.log" 2>&1 || {
    echo "sweep_cluster: the Slurm array failed; see $out/slurm.log and $out/slurm/slurm_*.out" >&2
    return 1
  }
  "$tacsim" sweep "$spec" --out "$out/slurm" --merge-only >>"$out/slurm.log" 2>&1
}

# An sshd on 127.0.0.1 only, with a generated host key and a generated client key that only it
# accepts; GNU parallel reaches it through --sshlogin "N/ssh ... 127.0.0.1".
run_ssh() {
  local d="$state/ssh" port=12222
  mkdir -p "$d" /run/sshd
  chmod 700 "$d"
  ssh-keygen -q -t ed25519 -N '' -f "$d/host_key"
  ssh-keygen -q -t ed25519 -N '' -f "$d/client_key"
  cp "$d/client_key.pub" "$d/authorized_keys"
  chmod 600 "$d/authorized_keys"
  cat >"$d/sshd_config" <<EOF
ListenAddress 127.0.0.1
Port $port
HostKey $d/host_key
PidFile $d/sshd.pid
AuthorizedKeysFile $d/authorized_keys
PermitRootLogin prohibit-password
PasswordAuthentication no
KbdInteractiveAuthentication no
UsePAM no
StrictModes no
AcceptEnv ASAN_OPTIONS LSAN_OPTIONS UBSAN_OPTIONS
EOF
  /usr/sbin/sshd -D -e -f "$d/sshd_config" >"$d/sshd.log" 2>&1 &
  pids+=($!)
  # The sanitizer settings travel with the jobs (a sanitizer build's suite runs this too), as
  # Slurm's sbatch exports the environment by default.
  local ssh_cmd="ssh -p $port -i $d/client_key -o IdentitiesOnly=yes -o BatchMode=yes -o StrictHostKeyChecking=no -o UserKnownHostsFile=$d/known_hosts -o SendEnv=ASAN_OPTIONS -o SendEnv=LSAN_OPTIONS -o SendEnv=UBSAN_OPTIONS"
  wait_for 15 $ssh_cmd 127.0.0.1 true || skip "sshd on 127.0.0.1:$port did not accept the key: $(tail -n 3 "$d/sshd.log")"
  rm -rf "$out/ssh"
  "$tacsim" sweep "$spec" --out "$out/ssh" --jobs "$(nproc)" --sshlogin "$(nproc)/$ssh_cmd 127.0.0.1" \
    >"$out/ssh.log" 2>&1
}

# sweep.csv without the wall-clock columns.
deterministic_columns() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) keep[i] = $i !~ /wall_time_s|realtime_factor|solve_us_/ }
           { line = ""; for (i = 1; i <= NF; ++i) if (keep[i]) line = line (line == "" ? "" : ",") $i; print line }' "$1"
}

status=0
for e in local slurm ssh; do
  [[ ",$engines," == *,$e,* ]] || continue
  echo "sweep_cluster: $e ..."
  t0=$SECONDS
  if ! "run_$e"; then
    echo "sweep_cluster: $e: FAILED (see $out/$e.log)" >&2
    status=1
    continue
  fi
  echo "sweep_cluster: $e: done in $((SECONDS - t0)) s"
  [ -f "$out/$e/sweep.csv" ] || { echo "sweep_cluster: $e wrote no sweep.csv" >&2; status=1; continue; }
  if [ "$e" != local ]; then
    if diff <(deterministic_columns "$out/local/sweep.csv") <(deterministic_columns "$out/$e/sweep.csv") >"$out/$e.diff"; then
      echo "sweep_cluster: $e: sweep.csv identical to the local run's (timing columns dropped)"
    else
      echo "sweep_cluster: $e: sweep.csv DIFFERS from the local run's: $out/$e.diff" >&2
      status=1
    fi
    for log in "$out"/local/run_*/log.csv; do
      run=$(basename "$(dirname "$log")")
      cmp -s "$log" "$out/$e/$run/log.csv" || { echo "sweep_cluster: $e: $run/log.csv differs" >&2; status=1; }
    done
  fi
done
[ $status = 0 ] && echo "sweep_cluster: all engines agree ($engines) -> $out"
exit $status
