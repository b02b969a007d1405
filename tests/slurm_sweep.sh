#!/bin/sh
# A real Slurm job array: the shards of a sweep and the dependent merge job, submitted
# with `formation sweep --slurm --submit`, must give runs.csv and stats.csv
# byte-identical to the same sweep run locally. Without a reachable cluster (SLURM_CONF,
# sinfo), it exits 77, which ctest reports as skipped, unless FORMATION_REQUIRE_SLURM=1
# (as CI sets it), when it fails.
# Usage: slurm_sweep.sh FORMATION WORLDS_DIR WORKDIR [PLUGIN BASE_WORLD]
# With PLUGIN, the sweep loads it (--plugin) and varies its controller's own key over
# BASE_WORLD (examples/custom_controller/pursuit.yaml): every shard and the merge job
# must load it too. Without, 8 shards of worlds/sweeps/random_field.yaml.
set -u
formation=$1 worlds=$2 work=$3 plugin=${4:-} base=${5:-}
if ! command -v sbatch >/dev/null 2>&1 || ! sinfo -h >/dev/null 2>&1; then
  # CI sets FORMATION_REQUIRE_SLURM=1: there a cluster that did not start is a failure,
  # not a skip that leaves the run green.
  if [ "${FORMATION_REQUIRE_SLURM:-0}" = 1 ]; then
    echo "FAIL: no Slurm cluster reachable (SLURM_CONF=${SLURM_CONF:-unset}) and FORMATION_REQUIRE_SLURM=1"
    exit 1
  fi
  echo "SKIP: no Slurm cluster reachable (SLURM_CONF=${SLURM_CONF:-unset}); scripts/with-local-slurm.sh starts one"
  exit 77
fi
rm -rf "$work" && mkdir -p "$work" || exit 1
if [ -n "$plugin" ]; then
  set -- --plugin "$plugin"
  shards=2 runs=4
  cat > "$work/s.yaml" <<EOT
base: $base
vary:
  controller.pursuit_gain: [0.5, 0.8]
trials: 2
EOT
else
  set --
  shards=8 runs=16
  cat > "$work/s.yaml" <<EOT
base: $worlds/sweeps/random_field.yaml
vary:
  controller.beta: [0.5, 2]
trials: 8
EOT
fi
out=$("$formation" sweep "$@" "$work/s.yaml" --out "$work/cluster" --slurm --array-size "$shards" --submit) ||
  { echo "FAIL: submitting: $out"; exit 1; }
echo "$out"
array=$(echo "$out" | sed -n 's/^submitted job array \([0-9]*\) and merge job \([0-9]*\)$/\1/p')
merge=$(echo "$out" | sed -n 's/^submitted job array \([0-9]*\) and merge job \([0-9]*\)$/\2/p')
[ -n "$array" ] && [ -n "$merge" ] || { echo "FAIL: no job ids in: $out"; exit 1; }
i=0
while [ -n "$(squeue -h -j "$array,$merge" 2>/dev/null)" ]; do
  # A shard that failed leaves the merge job waiting for ever: say why at once.
  if squeue -h -j "$merge" -o %r 2>/dev/null | grep -q DependencyNeverSatisfied; then
    scancel "$merge"
    echo "FAIL: a shard failed, so the merge job can never start:"; cat "$work/cluster"/slurm-*.out; exit 1
  fi
  i=$((i + 1))
  [ $i -lt 240 ] || { echo "FAIL: jobs $array and $merge still queued after 240 s"; squeue; exit 1; }
  sleep 1
done
grep -q "^merged $runs runs" "$work/cluster/slurm-merge-$merge.out" 2>/dev/null ||
  { echo "FAIL: the merge job did not merge:"; cat "$work/cluster"/slurm-*.out; exit 1; }
tasks=$(ls "$work/cluster" | grep -c "^slurm-${array}_[0-9]*\.out$")
[ "$tasks" = "$shards" ] || { echo "FAIL: $tasks task outputs, not $shards"; exit 1; }
"$formation" sweep "$@" "$work/s.yaml" --out "$work/local" -q || { echo "FAIL: the local sweep"; exit 1; }
cmp "$work/local/runs.csv" "$work/cluster/runs.csv" && cmp "$work/local/stats.csv" "$work/cluster/stats.csv" ||
  { echo "FAIL: the cluster's tables differ from the local run's"; exit 1; }
echo "PASS: job array $array ($shards tasks${plugin:+, plug-in $plugin}) and merge job $merge gave the local run's tables byte for byte"
