#!/usr/bin/env bash
# A throw-away single-node Slurm cluster on localhost for the end-to-end test of `motomu submit`
# (docs/cli.md, "Slurm: submit, status"): munged, slurmctld and slurmd (Debian's munge and
# slurm-wlm, scripts/setup.sh) with their own configuration, key, state, spool and logs in a
# temporary directory, on free TCP ports; runs COMMAND with SLURM_CONF pointing at that cluster
# once `sinfo` shows the node idle, then stops the daemons and removes the directory (trap; the
# daemons run in the foreground of this script's process group, so a killed test takes them along).
#   bash scripts/slurm_local.sh COMMAND [ARGS...]
# Root is not needed (SlurmUser = SlurmdUser = the current user, who alone submits).
# Exit status: COMMAND's; 77 when the cluster cannot run here (a program missing, a daemon that
# does not start, e.g. container restrictions): then a banner on stderr says why (ctest reports
# 77 as SKIPPED, tests/CMakeLists.txt). MOTOMU_SLURM_KEEP=1 keeps the directory.
set -euo pipefail

skip_code=77
skip() {
  {
    echo
    echo "################################################################################"
    echo "##  SLURM TEST SKIPPED: $1"
    echo "##  The single-node Slurm cluster could not run on this machine, so nothing was"
    echo "##  submitted to Slurm and 'motomu submit' is NOT tested here."
    echo "################################################################################"
    echo
  } >&2
  exit "$skip_code"
}

if [ $# -eq 0 ]; then
  echo "usage: $0 COMMAND [ARGS...]" >&2
  exit 2
fi

for program in munged mungekey slurmctld slurmd slurmstepd sbatch sinfo squeue scancel scontrol pgrep; do
  command -v "$program" >/dev/null 2>&1 || [ -x "/usr/sbin/$program" ] ||
    skip "'$program' not found (install munge and slurm-wlm: bash scripts/setup.sh)"
done
PATH="$PATH:/usr/sbin"

user="$(id -un)"
dir="$(mktemp -d /tmp/motomu-slurm.XXXXXX)"
conf=""  # this cluster's slurm.conf once written (a SLURM_CONF of the caller is never touched)
pids=()
stop() {
  local status=$?
  # Jobs still queued or running (a failed or interrupted test) are cancelled first: a
  # slurmstepd whose slurmd is gone would wait for it forever.
  if [ -n "$conf" ] && [ "${#pids[@]}" -gt 1 ]; then
    SLURM_CONF="$conf" scancel --quiet --user="$user" 2>/dev/null || true
    for _ in $(seq 20); do
      [ -z "$(SLURM_CONF="$conf" squeue --noheader 2>/dev/null)" ] && break
      sleep 0.5
    done
  fi
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  # Whatever of this cluster is left (a step daemon, a job's processes), found by its
  # SLURM_CONF (this temporary path) and killed by its id.
  if [ -n "$conf" ]; then
    for environ in $(env -u SLURM_CONF grep -lzx "SLURM_CONF=$conf" /proc/[0-9]*/environ \
      2>/dev/null || true); do
      pid="${environ#/proc/}"
      kill -9 "${pid%/environ}" 2>/dev/null || true
    done
  fi
  if [ "${MOTOMU_SLURM_KEEP:-0}" = "1" ]; then
    echo "slurm_local: kept $dir" >&2
  else
    rm -rf "$dir"
  fi
  exit "$status"
}
trap stop EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# Prints the last lines of every daemon log (why a daemon did not start or a job failed).
show_logs() {
  for log in "$dir"/log/*.log; do
    [ -f "$log" ] || continue
    echo "---- $log (last 15 lines)" >&2
    tail -n 15 "$log" >&2
  done
}

# Two distinct free TCP ports on localhost (both held open until both are known).
free_ports() {
  /usr/bin/python3 -c '
import socket
held = [socket.socket() for _ in range(2)]
for s in held:
    s.bind(("127.0.0.1", 0))
print(" ".join(str(s.getsockname()[1]) for s in held))'
}

host="$(hostname -s)"
cpus="$(nproc)"
mkdir -p "$dir"/{munge,state,spool,log,run}
chmod 755 "$dir"/munge

# munge: its own key and socket (the machine's munged, if any, is left alone).
mungekey --create --keyfile="$dir/munge/munge.key" >/dev/null 2>&1 ||
  skip "mungekey could not create a key"
chmod 400 "$dir/munge/munge.key"
socket="$dir/munge/munge.socket"
munged --foreground --force --socket="$socket" --key-file="$dir/munge/munge.key" \
  --pid-file="$dir/munge/munged.pid" --seed-file="$dir/munge/munged.seed" \
  --log-file="$dir/log/munged.log" >>"$dir/log/munged.stdout.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  [ -S "$socket" ] && break
  kill -0 "${pids[0]}" 2>/dev/null || break
  sleep 0.1
done
[ -S "$socket" ] || { show_logs; skip "munged did not start (see its log above)"; }

read -r ctld_port slurmd_port < <(free_ports)
conf="$dir/slurm.conf"
export SLURM_CONF="$conf"
cat >"$conf" <<EOF
# Written by scripts/slurm_local.sh: one node on localhost, no cgroups, no accounting.
ClusterName=motomu-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool/slurmd-%n
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MailProg=/bin/true
SlurmctldTimeout=30
SlurmdTimeout=30
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF

slurmctld -D -i -f "$SLURM_CONF" >>"$dir/log/slurmctld.stdout.log" 2>&1 &
pids+=($!)
slurmd -D -N "$host" -f "$SLURM_CONF" >>"$dir/log/slurmd.stdout.log" 2>&1 &
pids+=($!)

state=""
for _ in $(seq 60); do
  for pid in "${pids[@]}"; do
    kill -0 "$pid" 2>/dev/null || { show_logs; skip "a Slurm daemon exited at start (logs above)"; }
  done
  state="$(sinfo -h -n "$host" -o %T 2>/dev/null || true)"
  [ "$state" = "idle" ] && break
  sleep 0.5
done
if [ "$state" != "idle" ]; then
  show_logs
  skip "the node did not become idle within 30 s (sinfo: '${state:-no answer}')"
fi
echo "slurm_local: node $host idle ($cpus CPUs, partition 'local', SLURM_CONF=$SLURM_CONF)" >&2

set +e
"$@"
status=$?
set -e
if [ "$status" -ne 0 ]; then show_logs; fi
exit "$status"
