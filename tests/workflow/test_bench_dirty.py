"""bench/vs_lammps.py refuses to write bench/RESULTS.md from a jamsim built from a dirty tree
(issue 17: no published figure from uncommitted code), before it runs anything: exit 2 and one
line naming the build. A stand-in jamsim that only answers --help and --version is enough.
Exit 77 (skipped) without LAMMPS' `lmp`, which the bench checks first."""
import os
import shutil
import stat
import subprocess
import sys
import tempfile

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
if shutil.which("lmp") is None:
    print("SKIP: no lmp (Debian's lammps) on PATH")
    sys.exit(77)

work = tempfile.mkdtemp(prefix="jammap-benchdirty.")
try:
    fake = os.path.join(work, "jamsim")
    with open(fake, "w") as f:
        f.write('#!/bin/sh\ncase "$1" in --version) echo "jamsim 0.1.0 (0123456789ab-dirty)";;'
                ' *) echo "usage: jamsim run SCENE [--threads N]";; esac\n')
    os.chmod(fake, os.stat(fake).st_mode | stat.S_IXUSR)
    results = os.path.join(REPO, "bench", "RESULTS.md")
    before = open(results, "rb").read()
    p = subprocess.run([sys.executable, os.path.join(REPO, "bench", "vs_lammps.py"), "--jamsim", fake],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=60)
    assert p.returncode == 2, (p.returncode, p.stdout[-2000:])
    assert "uncommitted changes (jamsim 0.1.0 (0123456789ab-dirty))" in p.stdout, p.stdout[-2000:]
    assert open(results, "rb").read() == before, "bench/RESULTS.md was written"
    print("ok: a dirty build is refused, nothing written")
finally:
    shutil.rmtree(work)
