#!/bin/sh
# A sweep resumes and merges only records of its own runs: a record that is valid JSON but
# no record ({"run": 1}), one that names another run, one past the last run, and one from
# another sweep are each named in a warning and not counted, so the resume redoes their
# runs and the merged tables are byte for byte those of a sweep run at once. An edited
# sweep.json is refused by --merge (exit 2) instead of trusted. Before: "{"run": 1}" gave
# exit 3 and blocked --resume for good, "run": 99 in place of run 2 printed "4 of 4" and
# wrote runs.csv without run 2, and "runs": 1e15 allocated until it failed.
# Usage: sweep_records.sh FORMATION WORLDS_DIR WORK_DIR
set -u
formation=$1 worlds=$2 work=$3
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
printf 'base: %s/paper.yaml\nvary:\n  controller.beta: [1, 2]\ntrials: 2\n' "$worlds" > ours.yaml
printf 'base: %s/paper.yaml\nvary:\n  controller.beta: [3, 4]\ntrials: 2\n' "$worlds" > theirs.yaml
"$formation" sweep ours.yaml --out whole -q || fail "the reference sweep"
"$formation" sweep theirs.yaml --out other -q || fail "the other sweep"
"$formation" sweep ours.yaml --out d --shards 2 > /dev/null || fail "--shards 2"
"$formation" sweep ours.yaml --out d --shard 0/2 -q || fail "shard 0"   # runs 0 and 2
echo '{"run": 1}' > d/runs/00000001.json
sed 's/"run":2,/"run":99,/' d/runs/00000002.json > t && mv t d/runs/00000002.json
grep -q '"run":99' d/runs/00000002.json || fail "could not plant run 99 (record format changed?)"
cp d/runs/00000000.json d/runs/00000099.json
cp other/runs/00000003.json d/runs/00000003.json
"$formation" sweep ours.yaml --out d --shard 1/2 --resume -q 2> resume.err || { cat resume.err; fail "shard 1 --resume: exit $?"; }
for f in 00000001 00000002 00000099 00000003; do
  grep -q "d/runs/$f.json: not a finished run of this sweep" resume.err || { cat resume.err; fail "no warning names $f.json"; }
done
grep -q "00000003.json.*another sweep" resume.err || fail "the other sweep's record is not called so"
"$formation" sweep --merge d > merge.log 2>&1
[ $? -eq 2 ] || { cat merge.log; fail "merge with run 2 unrecorded: not exit 2"; }
grep -q "1 of 4 runs are not recorded yet (2)" merge.log || { cat merge.log; fail "the merge does not name run 2"; }
"$formation" sweep ours.yaml --out d --shard 0/2 --resume -q 2> /dev/null || fail "shard 0 --resume"
"$formation" sweep --merge d > /dev/null 2>&1 || fail "the merge of the finished sweep"
cmp -s d/runs.csv whole/runs.csv || { diff d/runs.csv whole/runs.csv | head; fail "runs.csv differs from the sweep run at once"; }
cmp -s d/stats.csv whole/stats.csv || fail "stats.csv differs from the sweep run at once"
for edit in 's/"runs": 4,/"runs": 1000000000000000,/' 's/"trials": 2,/"trials": 0,/'; do
  sed "$edit" whole/sweep.json > t && cp t whole/sweep.json
  timeout 20 "$formation" sweep --merge whole > edit.log 2>&1
  [ $? -eq 2 ] || { cat edit.log; fail "an edited sweep.json ($edit) was merged"; }
  grep -q "sweep.json: not a sweep.json this version wrote, or changed since" edit.log || { cat edit.log; fail "no message ($edit)"; }
  "$formation" sweep ours.yaml --out whole --force -q || fail "the reference sweep again"
done
echo "PASS: only this sweep's records count, and an edited sweep.json is refused"
