#!/usr/bin/env bash
# The engine's vectorised clones (target_clones in engine/src/core/pair_forces.h: an
# AVX-512 build, an AVX2 one and a baseline one, chosen at load time by the CPU) give the
# same run file bit for bit, so a table made on one CPU is reproduced on another
# (docs/workflow.md, "Reproducing the published tables"). The baseline clone is forced by
# running jamsim under qemu-user with a CPU model without AVX2 (Nehalem), the AVX2 one
# with Haswell (AVX2 and FMA, no AVX-512); the native run takes this CPU's best (AVX-512
# where it has it). A clone that rounded differently (e.g. one allowed to contract a*b+c
# into an FMA) fails here.
# usage: vectorised_clones.sh JAMSIM   (exit 77 = skipped: no qemu-x86_64)
set -uo pipefail
JAMSIM=$1
command -v qemu-x86_64 > /dev/null || { echo "SKIP: qemu-x86_64 not installed (Debian: qemu-user)"; exit 77; }
WORK=$(mktemp -d /tmp/jammap-clones.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
cat > scene.json <<'JSON'
{
  "system": {"box": [6, 6, 6], "phi": 0.60, "seed": 3},
  "contact": {"mu": 0.8},
  "protocol": {"type": "constant", "sigma": 0.5},
  "integration": {"dt": 1e-4},
  "stop": {"t_max": 0.1},
  "output": {"series_interval": 0.01, "snapshot_interval": 0.05}
}
JSON
"$JAMSIM" run scene.json --threads 1 -o native.h5 > native.log 2>&1 || { echo "FAIL: native run"; cat native.log; exit 1; }
fail=0
for cpu in Nehalem Haswell; do
  qemu-x86_64 -cpu "$cpu" "$JAMSIM" run scene.json --threads 1 -o "$cpu.h5" > "$cpu.log" 2>&1 \
    || { echo "FAIL: run under qemu -cpu $cpu"; tail -3 "$cpu.log"; fail=1; continue; }
  if h5diff --exclude-path /jammap/timing native.h5 "$cpu.h5" > "$cpu.diff" 2>&1; then
    echo "ok: this CPU's clone and qemu -cpu $cpu's give identical run files"
  else
    echo "FAIL: the run file under qemu -cpu $cpu differs from this CPU's ($(grep -c . "$cpu.diff") lines of h5diff):"
    head -8 "$cpu.diff"; fail=1
  fi
done
exit $fail
