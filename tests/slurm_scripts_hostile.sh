#!/bin/sh
# The Slurm scripts and the printed shard commands with hostile folder names, run in a
# scratch folder without Slurm (sh runs an sbatch script as it is: its #SBATCH lines are
# comments): a name with a space, '$(...)', '%' and a quote runs nothing it names, lands
# in the folder it names, and each #SBATCH --output names it exactly; a name with a
# newline is refused (exit 2); a symlink planted at sweep.sbatch is replaced, its target
# untouched. Before: `--out 'o3 $(touch PWNED4)'` made a pasted command run touch, and a
# newline in the name ran the next line of the script.
# Usage: slurm_scripts_hostile.sh FORMATION WORLDS_DIR WORK_DIR
set -u
formation=$1 worlds=$2 work=$3
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work/elsewhere" || exit 1
cd "$work" || exit 1
printf 'base: %s/paper.yaml\nvary:\n  time.duration: [1, 2]\n' "$worlds" > sweep.yaml
# A file named exactly PWNED4, PWNED5 or PWNED6 anywhere: a name ran as a command.
pwned() {
  found=$(find "$work" -name 'PWNED[0-9]')
  [ -z "$found" ] || fail "a name was run as a command: $found"
}

# 1. --slurm: the scripts, run by sh from another folder.
name="o3 \$(touch PWNED4) 50% it's"
"$formation" sweep sweep.yaml --out "$name" --slurm -q > slurm.log 2>&1 || { cat slurm.log; fail "--slurm: exit $?"; }
pwned
line=$(grep '^#SBATCH --output=' "$name/sweep.sbatch")
expected="#SBATCH --output=\"$work/o3 \$(touch PWNED4) 50%% it's/slurm-%A_%a.out\""
[ "$line" = "$expected" ] || fail "the #SBATCH line is $line, not $expected"
grep -q '^export FORMATION_THREADS$' "$name/sweep.sbatch" || fail "the script does not pass the task's CPUs on"
(cd elsewhere && SLURM_ARRAY_TASK_ID=0 sh "../$name/sweep.sbatch" && SLURM_ARRAY_TASK_ID=1 sh "../$name/sweep.sbatch" &&
 sh "../$name/merge.sbatch") > run.log 2>&1 || { cat run.log; fail "running the generated scripts: exit $?"; }
pwned
[ -s "$name/runs.csv" ] || fail "the scripts' sweep did not land in the folder they name"

# 2. --shards: the printed commands, pasted into sh from another folder.
name2="s \$(touch PWNED5) %x"
"$formation" sweep sweep.yaml --out "$name2" --shards 2 > shards.log 2>&1 || { cat shards.log; fail "--shards: exit $?"; }
pwned
grep '^  formation sweep' shards.log | sed "s|^  formation |'$formation' |" > commands.sh
[ "$(grep -c '' commands.sh)" -eq 3 ] || { cat shards.log; fail "expected 2 shard commands and a merge"; }
(cd elsewhere && sh ../commands.sh) > paste.log 2>&1 || { cat paste.log; fail "the printed commands: exit $?"; }
pwned
[ -s "$name2/runs.csv" ] || fail "the printed commands' sweep did not land in the folder they name"

# 3. A newline in the folder's name is refused at the option, with nothing written.
"$formation" sweep sweep.yaml --out "$(printf 'n\ntouch PWNED6')" --slurm > newline.log 2>&1
[ $? -eq 2 ] || { cat newline.log; fail "a newline in --out was not refused with exit 2"; }
grep -q -- "--out: the path holds a control character" newline.log || { cat newline.log; fail "no message for the newline"; }
[ ! -e "$(printf 'n\ntouch PWNED6')" ] || fail "the refused folder was made"

# 4. A symlink planted at sweep.sbatch: replaced by the script, its target untouched.
echo precious > victim
rm -f "$name/sweep.sbatch" && ln -s "$work/victim" "$name/sweep.sbatch"
"$formation" sweep sweep.yaml --out "$name" --slurm --resume -q > relink.log 2>&1 || { cat relink.log; fail "--slurm again: exit $?"; }
[ "$(cat victim)" = precious ] || fail "the script was written through the planted symlink"
[ -f "$name/sweep.sbatch" ] && [ ! -L "$name/sweep.sbatch" ] || fail "sweep.sbatch is not a file of its own"
pwned
echo "PASS: hostile names ran nothing, landed where named, and a newline was refused"
