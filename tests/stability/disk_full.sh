#!/usr/bin/env bash
# A full disk ends jamsim with one line and exit 4, never a crash (issue 19: exit 139 in
# H5_term_library after a failed H5Fclose), and leaves nothing half-written: no output,
# no temporary file; the last checkpoint stays valid and --resume, once the disk has
# room, gives the run an uninterrupted one gives.
#
#   disk_full.sh JAMSIM inject   the write failure injected (JAMMAP_FAULT_WRITE), any user
#   disk_full.sh JAMSIM tmpfs    a real ENOSPC on a 1 MB tmpfs; exit 77 (ctest SKIP) when
#                                a tmpfs cannot be mounted (not root, no mount namespace)
set -euo pipefail
jamsim=$1
mode=$2
work=$(mktemp -d)
mounted=""
cleanup() { [ -n "$mounted" ] && umount "$mounted" 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
cd "$work"
cat > scene.json <<'SCENE'
{"system": {"box": [6, 6, 5], "phi": 0.64, "seed": 3},
 "prepare": {"t_grow": 1, "t_relax_max": 1},
 "protocol": {"type": "constant", "sigma": 0.5},
 "stop": {"t_max": 2.0},
 "output": {"series_interval": 0.01, "snapshot_interval": 0.5, "checkpoint_interval": 0.25}}
SCENE
fail() { echo "FAIL: $*"; exit 1; }

# Exit 4, exactly one line on stderr naming the file and the system's reason.
expect_disk_full() {
  local what=$1 rc=$2 err=$3
  [ "$rc" -eq 4 ] || { cat "$err"; fail "$what: exit $rc, expected 4"; }
  [ "$(wc -l < "$err")" -eq 1 ] || { cat "$err"; fail "$what: expected one line on stderr"; }
  grep -q "No space left on device" "$err" || { cat "$err"; fail "$what: the reason is not given"; }
}
no_temporaries() { ! ls "$1"/*.tmp.* >/dev/null 2>&1 || fail "$2: temporary file left: $(ls "$1"/*.tmp.*)"; }

"$jamsim" prepare scene.json -o pack.h5 > /dev/null
"$jamsim" run scene.json --from pack.h5 -o reference.h5 > /dev/null

if [ "$mode" = inject ]; then
  dir=out
  mkdir "$dir"
  # prepare: the packing cannot be written.
  rc=0; JAMMAP_FAULT_WRITE=p.h5 "$jamsim" prepare scene.json -o $dir/p.h5 > /dev/null 2> err || rc=$?
  expect_disk_full prepare $rc err
  [ ! -e $dir/p.h5 ] || fail "prepare: a packing was left"
  no_temporaries $dir prepare
  # run, the first checkpoint cannot be written: nothing is left.
  rc=0; JAMMAP_FAULT_WRITE=state.h5 "$jamsim" run scene.json --from pack.h5 -o $dir/run.h5 > /dev/null 2> err || rc=$?
  expect_disk_full "first checkpoint" $rc err
  [ ! -e $dir/run.state.h5 ] && [ ! -e $dir/run.h5 ] || fail "first checkpoint: something was left"
  no_temporaries $dir "first checkpoint"
  # A checkpoint from a killed run...
  "$jamsim" run scene.json --from pack.h5 -o $dir/run.h5 > /dev/null 2>&1 & pid=$!
  while kill -0 $pid 2>/dev/null && [ ! -e $dir/run.state.h5 ]; do sleep 0.01; done
  kill -9 $pid 2>/dev/null || true
  wait $pid 2>/dev/null || true
  [ -e $dir/run.state.h5 ] && [ ! -e $dir/run.h5 ] || fail "the kill did not land while a checkpoint existed"
  before=$(sha256sum < $dir/run.state.h5)
  # ...survives a later checkpoint write that fails (the resumed run's next one)...
  rc=0; JAMMAP_FAULT_WRITE=state.h5 "$jamsim" run scene.json --from pack.h5 --resume -o $dir/run.h5 > /dev/null 2> err || rc=$?
  expect_disk_full "later checkpoint" $rc err
  [ "$(sha256sum < $dir/run.state.h5)" = "$before" ] || fail "later checkpoint: the previous checkpoint changed"
  [ ! -e $dir/run.h5 ] || fail "later checkpoint: a run file was left"
  no_temporaries $dir "later checkpoint"
  # ...and a final save that fails (the checkpoints were written, the run file is not).
  rc=0; JAMMAP_FAULT_WRITE=run.h5 "$jamsim" run scene.json --from pack.h5 --resume -o $dir/run.h5 > /dev/null 2> err || rc=$?
  expect_disk_full "final save" $rc err
  [ ! -e $dir/run.h5 ] || fail "final save: a run file was left"
  [ -e $dir/run.state.h5 ] || fail "final save: no checkpoint kept"
  no_temporaries $dir "final save"
else
  [ "$(id -u)" -eq 0 ] || { echo "SKIP: mounting a tmpfs needs root"; exit 77; }
  dir=$work/full
  mkdir "$dir"
  mount -t tmpfs -o size=1m tmpfs "$dir" 2>/dev/null || { echo "SKIP: cannot mount a tmpfs here"; exit 77; }
  mounted=$dir
  # prepare fills a 64 kB disk (the packing is ~40 kB, but the disk holds other files).
  head -c 990000 /dev/zero > "$dir/filler"
  rc=0; "$jamsim" prepare scene.json -o "$dir/p.h5" > /dev/null 2> err || rc=$?
  expect_disk_full prepare $rc err
  [ ! -e "$dir/p.h5" ] || fail "prepare: a packing was left"
  no_temporaries "$dir" prepare
  rm "$dir/filler"
  # run: a checkpoint fits, then a later one or the final save does not.
  rc=0; "$jamsim" run scene.json --from pack.h5 -o "$dir/run.h5" > /dev/null 2> err || rc=$?
  expect_disk_full run $rc err
  [ ! -e "$dir/run.h5" ] || fail "run: a run file was left on a full disk"
  [ -e "$dir/run.state.h5" ] || fail "run: no checkpoint kept"
  no_temporaries "$dir" run
  mount -o remount,size=16m "$dir"  # room again
fi

# The kept checkpoint is valid: --resume completes the run to what an uninterrupted run writes.
"$jamsim" run scene.json --from pack.h5 --resume -o "$dir/run.h5" > resumed.txt
grep -q "resumed at step" resumed.txt || fail "the run did not resume from the checkpoint: $(cat resumed.txt)"
h5diff -q reference.h5 "$dir/run.h5" || fail "resumed run differs from the uninterrupted one"
echo "disk_full ($mode): exit 4 with one line, nothing half-written, resumed identical"
