#!/usr/bin/env bash
# A real single-node Slurm cluster in a temporary directory: munged, slurmctld and slurmd on
# localhost (on ports of their own, so a cluster already on the machine is not disturbed). It runs
# the eight-run suite tests/cluster/suite.json as four array tasks plus the merge through
# tools/slurm-sweep, and a bench of eight trials the same way, and checks that the merged results
# equal those of one machine, timings aside. Every daemon it started is stopped on exit.
#
#   tests/cluster/slurm_test.sh SOURCE_DIR GRASPLESS_BINARY
#
# Needs root and Debian's slurmctld, slurmd, slurm-client and munge (tools/install-deps).
set -euo pipefail
source_dir=$(cd "${1:?usage: slurm_test.sh SOURCE_DIR GRASPLESS_BINARY}" && pwd)
binary=${2:?usage: slurm_test.sh SOURCE_DIR GRASPLESS_BINARY}

for tool in munged munge slurmctld slurmd sbatch squeue sinfo python3; do
  command -v "$tool" > /dev/null || { echo "missing $tool: run tools/install-deps" >&2; exit 1; }
done
[ "$(id -u)" = 0 ] || { echo "the cluster test runs its daemons as root" >&2; exit 1; }

work=$(mktemp -d /tmp/graspless-slurm.XXXXXX)
stop_daemons() {
  for name in slurmd slurmctld munged; do
    if [ -f "$work/$name.pid" ]; then
      pid=$(cat "$work/$name.pid")
      kill "$pid" 2> /dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2> /dev/null || true
    fi
  done
  rm -rf "$work"
}
trap stop_daemons EXIT

# munge with a fresh key, all its files in the work directory.
mkdir -m 700 "$work/munge"
dd if=/dev/urandom of="$work/munge/key" bs=1024 count=1 status=none
chmod 600 "$work/munge/key"
socket=$work/munge/socket
munged --key-file="$work/munge/key" --socket="$socket" --pid-file="$work/munged.pid" \
  --log-file="$work/munge/log" --seed-file="$work/munge/seed" -f
for _ in $(seq 50); do [ -S "$socket" ] && break; sleep 0.1; done
echo x | munge --socket="$socket" | unmunge --socket="$socket" > /dev/null

port=$((20000 + RANDOM % 20000))
host=$(hostname -s)
mkdir -p "$work/state" "$work/spool"
cat > "$work/slurm.conf" << CONF
ClusterName=graspless-test
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
NodeName=localhost NodeHostname=$host CPUs=2 RealMemory=2000 State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$work/slurm.conf
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 100); do
  state=$(sinfo -h -o %T 2> /dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.2
done
[ "$state" = idle ] || { echo "the node did not come up (state '$state'):" >&2; tail "$work"/*.log >&2; exit 1; }
echo "slurm: one node up in $work"

suite=$source_dir/tests/cluster/suite.json
"$binary" regress "$suite" --out "$work/single" --jobs 2 --baseline "$work/baseline.json" \
  --update-baseline > "$work/single.log"
"$source_dir/tools/slurm-sweep" regress "$suite" --out "$work/cluster" --tasks 4 --time 10 \
  --binary "$binary" --baseline "$work/baseline.json" --wait > "$work/cluster.log" ||
  { echo "the cluster sweep failed:" >&2; cat "$work/cluster.log" "$work"/cluster/slurm-*.out >&2; exit 1; }
cat "$work/cluster.log"

scene=$source_dir/assets/scenes/plan_a.json
"$binary" bench "$scene" --trials 8 --max-iterations 3000 --json "$work/bench.json" > /dev/null
"$source_dir/tools/slurm-sweep" bench "$scene" --trials 8 --tasks 4 --out "$work/bench" \
  --binary "$binary" --wait -- --max-iterations 3000 > "$work/bench.log" ||
  { echo "the cluster bench failed:" >&2; cat "$work/bench.log" "$work"/bench/slurm-*.out >&2; exit 1; }

python3 - "$work" << 'PY'
import json, sys
work = sys.argv[1]

def timeless(value, key=""):
    """Everything but timings, the shard bookkeeping and where the files are (the merge points
    into the shard folders), which differ between a cluster and one machine."""
    if isinstance(value, dict):
        return {k: timeless(v, k) for k, v in value.items()
                if not any(t in k for t in ("cpu", "wall", "speed", "ratio", "share"))
                and k not in ("shards", "jobs", "graspless_version", "folder", "report",
                              "snapshot", "step_check_s", "step_check_us")}
    if isinstance(value, list):
        return [timeless(v, key) for v in value]
    return value

def runs(path):
    summary = json.load(open(path))
    # The single run wrote the baseline the merge compares with: only the merge has a comparison.
    return timeless({"suite": summary["suite"], "runs": summary["runs"],
                     "cases": summary.get("cases")})

single, merged = runs(f"{work}/single/summary.json"), runs(f"{work}/cluster/merged/summary.json")
if single != merged:
    for a, b in zip(single["runs"], merged["runs"]):
        if a != b:
            print("first differing run:", json.dumps(a)[:400], json.dumps(b)[:400], sep="\n")
            break
    sys.exit("the merged summary differs from the single-machine one")
comparison = json.load(open(f"{work}/cluster/merged/summary.json"))["comparison"]
if not comparison.get("compared") or comparison.get("regressed"):
    sys.exit(f"the merge did not compare cleanly with the baseline: {comparison}")
count = len(merged["runs"])
if count < 8:
    sys.exit(f"only {count} runs merged")
bench_single = timeless(json.load(open(f"{work}/bench.json")))
bench_merged = timeless(json.load(open(f"{work}/bench/merged.json")))
if bench_single != bench_merged:
    sys.exit("the merged bench differs from the single-machine one")
print(f"merged summary of {count} runs from 4 array tasks equals the single-machine one; "
      f"so does the merged bench of {len(bench_merged['trials'])} trials")
PY
