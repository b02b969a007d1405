#!/bin/sh
# A real Slurm job array: 8 shards of a sweep and the dependent merge job, submitted
# with `formation sweep --slurm --submit`, must give runs.csv and stats.csv
# byte-identical to the same sweep run locally. Without a reachable cluster (SLURM_CONF,
# sinfo), it exits 77, which ctest reports as skipped.
# Usage: slurm_sweep.sh FORMATION WORLDS_DIR WORKDIR
set -u
formation=$1 worlds=$2 work=$3
if ! command -v sbatch >/dev/null 2>&1 || ! sinfo -h >/dev/null 2>&1; then
  echo "SKIP: no Slurm cluster reachable (SLURM_CONF=${SLURM_CONF:-unset}); scripts/with-local-slurm.sh starts one"
  exit 77
fi
rm -rf "$work" && mkdir -p "$work" || exit 1
cat > "$work/s.yaml" <<EOT
base: $worlds/sweeps/random_field.yaml
vary:
  controller.beta: [0.5, 2]
trials: 8
EOT
out=$("$formation" sweep "$work/s.yaml" --out "$work/cluster" --slurm --array-size 8 --submit) ||
  { echo "FAIL: submitting: $out"; exit 1; }
echo "$out"
array=$(echo "$out" | sed -n 's/^submitted job array \([0-9]*\) and merge job \([0-9]*\)$/\1/p')
merge=$(echo "$out" | sed -n 's/^submitted job array \([0-9]*\) and merge job \([0-9]*\)$/\2/p')
[ -n "$array" ] && [ -n "$merge" ] || { echo "FAIL: no job ids in: $out"; exit 1; }
i=0
while [ -n "$(squeue -h -j "$array,$merge" 2>/dev/null)" ]; do
  i=$((i + 1))
  [ $i -lt 240 ] || { echo "FAIL: jobs $array and $merge still queued after 240 s"; squeue; exit 1; }
  sleep 1
done
grep -q "^merged 16 runs" "$work/cluster/slurm-merge-$merge.out" 2>/dev/null ||
  { echo "FAIL: the merge job did not merge:"; cat "$work/cluster"/slurm-*.out; exit 1; }
tasks=$(ls "$work/cluster" | grep -c "^slurm-${array}_[0-7]\.out$")
[ "$tasks" = 8 ] || { echo "FAIL: $tasks task outputs, not 8"; exit 1; }
"$formation" sweep "$work/s.yaml" --out "$work/local" -q || { echo "FAIL: the local sweep"; exit 1; }
cmp "$work/local/runs.csv" "$work/cluster/runs.csv" && cmp "$work/local/stats.csv" "$work/cluster/stats.csv" ||
  { echo "FAIL: the cluster's tables differ from the local run's"; exit 1; }
echo "PASS: job array $array (8 tasks) and merge job $merge gave the local run's tables byte for byte"
