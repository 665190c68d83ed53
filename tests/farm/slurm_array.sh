# slurm_array.sh: a single-node Slurm on localhost (private munged, slurmctld, slurmd, own
# ports and spool in TEST_TMP) runs farm/slurm/eawdenoise-array.sbatch as a 3-task job array:
# the shards together do every frame once, byte-identical to denoising each frame alone.
# Run by `make test-farm` (needs root for slurmd; Debian's slurm-wlm and munge).
. "$ROOT/tests/lib.sh"
. "$ROOT/tests/frames/seqlib.sh"
need slurmctld; need slurmd; need munged; need sbatch
[ "$(id -u)" = 0 ] || skip "needs root (slurmd)"
S=$TEST_TMP/slurm
mkdir -p "$S/spool" "$S/state" "$S/munge"
PIDS=""
cleanup() {
    for p in $PIDS; do kill "$p" 2>/dev/null; done
    sleep 1
    for p in $PIDS; do kill -9 "$p" 2>/dev/null; done
}
trap cleanup EXIT

# munge: a key of our own and a socket of our own, so that a system munged is left alone.
dd if=/dev/urandom of="$S/munge/munge.key" bs=1024 count=1 2>/dev/null
chmod 600 "$S/munge/munge.key"
munged --force --key-file="$S/munge/munge.key" --socket="$S/munge/sock" \
    --pid-file="$S/munge/pid" --log-file="$S/munge/log" --seed-file="$S/munge/seed" ||
    { cat "$S/munge/log"; echo "munged did not start"; exit 1; }
PIDS="$PIDS $(cat "$S/munge/pid")"

host=$(hostname -s)
cpus=$(nproc)
# Ports from the test's pid, away from the defaults (6817/6818) and from each other's runs.
port=$((20000 + $$ % 20000))
cat >"$S/slurm.conf" <<CONF
ClusterName=eawtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$S/munge/sock
StateSaveLocation=$S/state
SlurmdSpoolDir=$S/spool/%n
SlurmctldPidFile=$S/slurmctld.pid
SlurmdPidFile=$S/slurmd.pid
SlurmctldLogFile=$S/slurmctld.log
SlurmdLogFile=$S/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
MpiDefault=none
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=eaw Nodes=$host Default=YES MaxTime=10 State=UP
CONF
export SLURM_CONF=$S/slurm.conf
slurmctld -D -i >"$S/ctld.out" 2>&1 &
PIDS="$PIDS $!"
slurmd -D >"$S/d.out" 2>&1 &
PIDS="$PIDS $!"
i=0
until sinfo -h -o '%T' 2>/dev/null | grep -Eq '^idle'; do
    i=$((i + 1))
    if [ $i -gt 60 ]; then
        echo "Slurm did not come up:"; tail -n 20 "$S/slurmctld.log" "$S/slurmd.log" "$S/ctld.out" "$S/d.out"
        exit 1
    fi
    sleep 1
done
ok "single-node Slurm up after ${i}s"

N=7
mkseq in $N || { echo "cannot make the input frames"; exit 1; }
refs in $N ref || { echo "cannot denoise single frames"; exit 1; }
mkdir out logs
# The array of 3 tasks, ids 1-3 (so the shard comes from SLURM_ARRAY_TASK_MIN too), one CPU each.
job=$(EAWDENOISE=$EAWDENOISE sbatch --parsable --array=1-3 --cpus-per-task=1 \
    --chdir="$TEST_TMP" --output="$TEST_TMP/logs/t_%a.log" --export=ALL \
    "$ROOT/farm/slurm/eawdenoise-array.sbatch" 'in/in_####.exr' 'out/d_####.exr' \
    --frames 1-$N --json) || { fail "sbatch refused the job"; finish; }
ok "submitted job array $job"
i=0
while squeue -h -j "$job" 2>/dev/null | grep -q .; do
    i=$((i + 1))
    [ $i -gt 240 ] && { fail "the array did not finish in 240 s"; squeue; break; }
    sleep 1
done
for t in 1 2 3; do
    [ -f "logs/t_$t.log" ] || { fail "task $t wrote no log"; continue; }
    echo "--- task $t"; cat "logs/t_$t.log"
done
cat logs/t_*.log | $PY -c '
import json, sys
done = []
for l in sys.stdin:
    l = l.strip()
    if l.startswith("{"):
        o = json.loads(l)
        if o.get("status") == "done": done.append(o["frame"])
print("frames done:", sorted(done))
assert sorted(done) == list(range(1, 8)), done' || fail "the tasks did not do each frame exactly once"
# Task 2 of --array=1-3 is shard 1/3: frames 2 and 5.
grep -o '"frame": [0-9]*, "status": "done"' logs/t_2.log | tr -dc '0-9\n' | tr '\n' ' ' |
    grep -qx '2 5 ' || fail "task 2 did not do frames 2 and 5"
same_as_refs out/d_ ref 1 2 3 4 5 6 7
finish
