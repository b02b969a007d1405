#!/bin/sh
# Runs a command with a one-node Slurm cluster up (scripts/local-slurm.sh), then stops it
# and exits with the command's status. Without slurm-wlm and munge the command still
# runs, and the Slurm test reports itself skipped.
#   scripts/with-local-slurm.sh ctest --test-dir build --output-on-failure
here=$(cd "$(dirname "$0")" && pwd)
if line=$("$here/local-slurm.sh" start 2>&1 | tail -n 1) && [ "${line#export SLURM_CONF=}" != "$line" ]; then
  export SLURM_CONF="${line#export SLURM_CONF=}"
  trap '"$here/local-slurm.sh" stop' EXIT INT TERM
else
  echo "with-local-slurm: no local Slurm cluster ($line); the Slurm test will be skipped" >&2
fi
"$@"
