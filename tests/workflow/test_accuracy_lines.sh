#!/usr/bin/env bash
# The line-level accuracy study's driver (workflow/scripts/accuracy_lines.py) end to end on a
# tiny study: two settings (a draft reference on a 6 x 6 x 6 D slab and the same with k_n/10)
# mapped with a budget of 5 runs each, the reference replayed at a shorter t_max. Checks: bad
# study configs fail with one line naming the key; the table has every setting x line, the
# reference's own shift is 0 and its cost ratio 1; every run has a ledger entry; the tables
# are made again from the summaries alone (run files deleted); after save, deleting every
# work directory and restore (a fresh machine), `run` runs no simulation again.
# usage: test_accuracy_lines.sh BUILD_DIR
set -euo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=$(cd "${1:-$REPO/build}" && pwd)
WORK=$(mktemp -d /tmp/jammap-accuracy-lines.XXXXXX)
trap '[ -n "${KEEP:-}" ] || rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
AL=(/usr/bin/python3 "$REPO/workflow/scripts/accuracy_lines.py")

study() {  # the study config with an optional extra line
  cat <<EOF
name: test-lines
build_dir: $BUILD
results: $WORK/study
tables: $WORK/study/tables
reference: ref
t_max: 30
t_max_replay: [15]
map:
  precision: 0.002
  budget: {runs: 5}
  batch: 2
  phi_step: 0.0005
  coarse: {phi: [0.56, 0.6, 0.64], seeds: 1}
  targets:
    - {sigma: 0.5, mu: 0.8, phi: [0.55, 0.65]}
scene:
  system: {box: [6, 6, 6]}
  stop: {early: true}
settings:
  ref: {fidelity: draft}
  soft: {fidelity: draft, k_n: 2000}
${1:-}
EOF
}

# 1. bad study configs: exit 2, one line naming the key
expect_error() {  # expect_error CONFIG_TEXT PATTERN
  printf '%s\n' "$1" > "$WORK/bad.yaml"
  set +e; out=$("${AL[@]}" configs --study "$WORK/bad.yaml" 2>&1); rc=$?; set -e
  [ "$rc" -eq 2 ] || fail "expected exit 2 for '$2', got $rc: $out"
  [ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] || fail "expected one line for '$2', got: $out"
  printf '%s\n' "$out" | grep -q -- "$2" || fail "expected '$2' in: $out"
}
expect_error "$(study '  bad: {fidelity: draft, skin: 0.1}')" "settings.bad.skin: unknown knob"
expect_error "$(study '  bad: {fidelity: best}')" "settings.bad.fidelity: expected one of"
expect_error "$(study '  bad: {fidelity: draft, k_n: -1}')" "settings.bad.k_n: expected a number > 0"
expect_error "$(study | sed 's/^reference: ref/reference: nope/')" "reference: expected one of the settings"
expect_error "$(study | sed 's/^t_max_replay: \[15\]/t_max_replay: [30]/')" "t_max_replay\[0\]: expected a value below t_max"
set +e; out=$("${AL[@]}" run nope --study <(study) 2>&1); rc=$?; set -e
[ "$rc" -eq 2 ] && printf '%s' "$out" | grep -q "setting 'nope': not in" || fail "unknown setting: rc $rc: $out"
set +e; out=$("${AL[@]}" run --study <(study | sed 's/^name: test-lines/&\nengine: "0000000"/') 2>&1); rc=$?; set -e
[ "$rc" -eq 2 ] && printf '%s' "$out" | grep -q "engine: expected jamsim built from 0000000" || fail "wrong engine: rc $rc: $out"

# 2. the study runs and tabulates
study > "$WORK/study.yaml"
"${AL[@]}" run --study "$WORK/study.yaml" --cores 2 > "$WORK/run.log" 2>&1 || { tail -30 "$WORK/run.log"; fail "run"; }
"${AL[@]}" tables --study "$WORK/study.yaml" > "$WORK/tables.log" 2>&1 || { cat "$WORK/tables.log"; fail "tables"; }
T=$WORK/study/tables
for f in lines.csv lines.md lines.png; do [ -s "$T/$f" ] || fail "$f missing"; done
/usr/bin/python3 - "$T/lines.csv" "$WORK/study" <<'PY' || fail "lines.csv content"
import glob, json, sys
import pandas as pd
df = pd.read_csv(sys.argv[1], comment="#")
settings = set(df.setting)
assert settings == {"ref", "soft", "ref-t15"}, settings
for s in settings:
    assert set(df[df.setting == s].line) == {"phi_j1", "phi_j2", "phi_j3"}, (s, list(df[df.setting == s].line))
ref = df[df.setting == "ref"]
assert (ref["shift"] == 0).all() and (ref.cost_ratio == 1).all(), ref
assert (df.se > 0).all() and (df.cpu_core_seconds > 0).all() and (df.particle_steps > 0).all(), df
replay = df[df.setting == "ref-t15"]
assert (replay.particle_steps < ref.particle_steps.values).all(), "a replay at t_max 15 costs less than at 30"
for s in ("ref", "soft"):
    n = df[df.setting == s].runs.iloc[0]
    ledger = [p for p in glob.glob(f"{sys.argv[2]}/{s}/work/ledger/**/*.json", recursive=True) if "/packings/" not in p]
    assert n == 5 and len(ledger) == n, (s, n, len(ledger))
    packings = glob.glob(f"{sys.argv[2]}/{s}/work/ledger/packings/**/*.json", recursive=True)
    assert packings and all(json.load(open(p))["particle_steps"] > 0 for p in packings), (s, packings)
PY
grep -q "cpu time: .* getrusage" "$T/lines.csv" || fail "lines.csv names no CPU measure"
grep -q "cpu_core_seconds: the loaded getrusage CPU" "$T/lines.csv" || fail "uncalibrated lines.csv does not say its CPU is the loaded one"

# 2b. the quiet-machine calibration: bad flags fail; the tables' CPU becomes particle-steps x
# the calibrated rates, recomputed here from the ledger and the calibration alone
set +e; out=$("${AL[@]}" calibrate --study "$WORK/study.yaml" --calibrate-reps 0 2>&1); rc=$?; set -e
[ "$rc" -eq 2 ] && printf '%s' "$out" | grep -q -- "--calibrate-reps: expected a number > 0" || fail "calibrate --calibrate-reps 0: rc $rc: $out"
"${AL[@]}" calibrate --study "$WORK/study.yaml" --calibrate-t 0.5 --calibrate-reps 1 --calibrate-states 2 \
  > "$WORK/calibrate.log" 2>&1 || { cat "$WORK/calibrate.log"; fail "calibrate"; }
"${AL[@]}" tables --study "$WORK/study.yaml" > "$WORK/tables.log" 2>&1 || { cat "$WORK/tables.log"; fail "tables"; }
grep -q "cpu_core_seconds: the quiet-machine CPU" "$T/lines.csv" || fail "calibrated lines.csv does not use the quiet CPU"
/usr/bin/python3 - "$T/lines.csv" "$WORK/study" <<'PY' || fail "quiet CPU"
import glob, json, sys
import pandas as pd
df = pd.read_csv(sys.argv[1], comment="#")
cal = json.load(open(f"{sys.argv[2]}/calibration/calibration.json"))["settings"]
for s in ("ref", "soft"):
    c = cal[s]
    assert len(c["runs"]) == 2 and len(c["prepares"]) == 1, c
    pts = sorted((m["phi"], m["ns_per_particle_step"]) for m in c["runs"])
    def rate(phi):
        (x0, y0), (x1, y1) = pts
        return y0 if phi <= x0 else y1 if phi >= x1 else y0 + (y1 - y0) * (phi - x0) / (x1 - x0)
    want = 0.0
    for p in glob.glob(f"{sys.argv[2]}/{s}/work/ledger/*/phi~*/sigma~*/mu~*/seed~*.json"):
        phi = float(p.split("phi~")[1].split("/")[0])
        want += 1e-9 * json.load(open(p))["particle_steps"] * rate(phi)
    packings = glob.glob(f"{sys.argv[2]}/{s}/work/ledger/packings/*/phi~*/seed~*.json")
    assert packings, "no packing in the ledger"
    want += sum(1e-9 * json.load(open(p))["particle_steps"] * c["prepares"][0]["ns_per_particle_step"] for p in packings)
    got = df[df.setting == s].cpu_core_seconds.iloc[0]
    # lines.csv prints 6 significant digits: its rounding alone is up to 5e-6 of the value
    assert abs(got - want) <= 1e-5 * want, (s, got, want)
    assert (df[df.setting == s].cpu_loaded_seconds > 0).all()
PY

# 3. the compact set saved (while the run files exist); the tables from the summaries alone
cp "$T/lines.csv" "$WORK/first.csv"
"${AL[@]}" save --study "$WORK/study.yaml" > "$WORK/save.log" 2>&1 || { cat "$WORK/save.log"; fail "save"; }
[ -d "$WORK/study/summaries/ref/mapping" ] && [ -d "$WORK/study/summaries/ref/ledger" ] \
  && [ -d "$WORK/study/summaries/ref/replay" ] || fail "save wrote no compact set"
grep -q "saved 5 runs" "$WORK/save.log" || fail "save did not save the 5 runs of each setting: $(grep 'map: saved' "$WORK/save.log")"
find "$WORK/study" -name '*.h5' -delete
"${AL[@]}" tables --study "$WORK/study.yaml" > "$WORK/tables2.log" 2>&1 || { cat "$WORK/tables2.log"; fail "tables from summaries"; }
diff <(grep -v '^#' "$WORK/first.csv") <(grep -v '^#' "$T/lines.csv") || fail "tables from the summaries differ"

# 4. a fresh machine: every work directory dropped, the compact set restored, the study goes on
rm -rf "$WORK"/study/*/work
"${AL[@]}" restore --study "$WORK/study.yaml" > "$WORK/restore.log" 2>&1 || { cat "$WORK/restore.log"; fail "restore"; }
"${AL[@]}" run --study "$WORK/study.yaml" --cores 2 > "$WORK/resumed.log" 2>&1 || { tail -30 "$WORK/resumed.log"; fail "resumed run"; }
if grep -q "^rule simulate\|^rule prepare" "$WORK/resumed.log"; then fail "the restored study ran jamsim again"; fi
"${AL[@]}" tables --study "$WORK/study.yaml" > "$WORK/tables3.log" 2>&1 || { cat "$WORK/tables3.log"; fail "tables after restore"; }
diff <(grep -v '^#' "$WORK/first.csv") <(grep -v '^#' "$T/lines.csv") || fail "tables after restore differ"
echo "ok: accuracy_lines driver"
