#!/usr/bin/env bash
# Committed results come from committed code (docs/workflow.md, "Reproducing the published
# tables"): in a clone of this repository, writing into its results/ is refused while the
# code has uncommitted changes, allowed with allow_dirty: true, allowed from clean code and
# always allowed outside results/. The tables name the last commit that changed the code.
# usage: test_dirty_refusal.sh BUILD_DIR   (exit 77 = skipped: not a git checkout)
set -uo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=$(cd "${1:-$REPO/build}" && pwd)
git -C "$REPO" rev-parse --git-dir > /dev/null 2>&1 || { echo "SKIP: $REPO is not a git checkout"; exit 77; }
WORK=$(mktemp -d /tmp/jammap-dirty.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
git clone -q --no-hardlinks "$REPO" "$WORK/clone" || { echo "FAIL: cannot clone $REPO"; exit 1; }
CLONE=$WORK/clone
fail=0

# dry NAME RESULTS [EXTRA_CONFIG...]: a dry run of config/test.yaml from the clone's root
dry() {
  local name=$1 results=$2; shift 2
  (cd "$CLONE" && /usr/bin/snakemake -n -s workflow/Snakefile --configfile config/test.yaml \
     --config build_dir="$BUILD" results="$results" "$@") > "$WORK/$name.log" 2>&1
}
expect_ok() {
  if dry "$@"; then echo "ok $1: accepted"; else echo "FAIL $1: refused"; tail -5 "$WORK/$1.log"; fail=1; fi
}

expect_ok clean results/test
/usr/bin/python3 - "$CLONE" <<'EOF' || fail=1
# the revision a table names: the last commit that changed the code, not a later
# commit of results or docs
import subprocess, sys
sys.path.insert(0, sys.argv[1] + "/workflow/scripts")
from jammap import provenance
clone = sys.argv[1]
before = provenance.repository_version(clone)
open(clone + "/results/NOTE", "w").write("a results-only commit\n")
subprocess.run(["git", "-C", clone, "add", "results/NOTE"], check=True)
subprocess.run(["git", "-C", clone, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "results only"], check=True)
after = provenance.repository_version(clone)
if before != after or before.endswith("-dirty") or before == "unknown":
    sys.exit(f"FAIL revision: {before!r} before a results-only commit, {after!r} after")
print(f"ok revision: {before} before and after a results-only commit")
EOF

echo "// an uncommitted change to the code" >> "$CLONE/engine/src/core/vec3.h"
if dry dirty results/test; then
  echo "FAIL dirty: accepted results/test from uncommitted code"; fail=1
elif ! grep -q "results: .*uncommitted changes.*allow_dirty: true" "$WORK/dirty.log"; then
  echo "FAIL dirty: the refusal does not say why and what to do:"; grep -i error "$WORK/dirty.log" | head -3; fail=1
else
  echo "ok dirty: $(grep -o 'results: .*uncommitted changes ([^)]*)' "$WORK/dirty.log" | head -1)"
fi
expect_ok dirty_allowed results/test allow_dirty=True
expect_ok dirty_elsewhere "$WORK/elsewhere"
(cd "$CLONE" && /usr/bin/python3 -c 'import sys; sys.path.insert(0, "workflow/scripts")
from jammap import provenance; v = provenance.repository_version("."); print(v); sys.exit(0 if v.endswith("-dirty") else 1)') \
  > "$WORK/version.log" 2>&1 || { echo "FAIL: a dirty tree's revision lacks -dirty: $(cat "$WORK/version.log")"; fail=1; }
[ -e "$CLONE/results/test" ] && { echo "FAIL: a dry run wrote results"; fail=1; }
exit $fail
