#!/usr/bin/env python3
"""ctest workflow.results_prose: the figures that results/README.md, results/plates/README.md
and docs/accuracy.md quote are generated blocks (workflow/scripts/results_prose.py,
jammap/prose.py) and agree with the committed tables; a number edited by hand in a block
fails `--check` (exit 1, one line naming the page and the block, nothing written); a
missing table or a page without its block is one line naming the file, exit 2, nothing
written. Works on a copy of the committed files; no simulation."""
import os
import shutil
import subprocess
import sys
import tempfile
import json

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
SCRIPT = os.path.join(ROOT, "workflow", "scripts", "results_prose.py")
sys.path.insert(0, os.path.join(ROOT, "workflow", "scripts"))
from jammap import prose  # noqa: E402
import regenerate_results as regen  # noqa: E402

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def tool(*args, root=ROOT):
    return subprocess.run(["/usr/bin/python3", SCRIPT, "--root", root, *args], text=True, capture_output=True)


def one_line(p):
    return len(p.stderr.strip().splitlines()) == 1


# --- the repository as committed ----------------------------------------------------
p = tool("--check")
check(p.returncode == 0, f"--check passes on the repository: {p.returncode} {p.stderr.strip()!r}")
pages = sorted({b["page"] for b in prose.BLOCKS})
check(pages == ["docs/accuracy.md", "results/README.md", "results/plates/README.md"],
      f"the pages with generated blocks: {pages}")
stage_names = {s["name"] for s in regen.STAGES}
check(all(b["stages"] and set(b["stages"]) <= stage_names for b in prose.BLOCKS),
      "every block is made from the tables of regeneration stages")
check(all(b["page"] in s["outputs"] for b in prose.BLOCKS for s in regen.STAGES if s["name"] in b["stages"]),
      "every block's page is an output of the stages it is made from (so the driver may rewrite it)")
p = tool("--stage", "nosuch")
check(p.returncode == 2 and one_line(p) and "nosuch" in p.stderr, f"an unknown stage: exit 2, one line: {p.stderr.strip()!r}")

# --- a copy of the committed files --------------------------------------------------
tmp = tempfile.mkdtemp(prefix="jammap_prose_test_")
try:
    files = subprocess.run(["git", "-C", ROOT, "ls-files", "-z", "--", "results", *pages], text=True,
                           capture_output=True, check=True).stdout.split("\0")
    for f in filter(None, files):
        os.makedirs(os.path.join(tmp, os.path.dirname(f)), exist_ok=True)
        shutil.copy2(os.path.join(ROOT, f), os.path.join(tmp, f))
    p = tool("--check", root=tmp)
    check(p.returncode == 0, f"--check passes on the copy: {p.stderr.strip()!r}")

    readme = os.path.join(tmp, "results", "README.md")
    text = open(readme).read()
    begin = text.index("<!-- begin main-run:")
    end = text.index("<!-- end main-run -->")
    block = text[begin:end]
    # a committed number edited by hand: the main job's CPU in its block
    cpu = "%.1f s (runs" % json.load(open(os.path.join(tmp, "results", "tables", "provenance.json")))["cpu_seconds_total"]
    check(cpu in block, f"the main-run block quotes the provenance CPU ({cpu})")
    edited = text[:begin] + block.replace(cpu, "999.9 s (runs", 1) + text[end:]
    with open(readme, "w") as f:
        f.write(edited)
    p = tool("--check", root=tmp)
    check(p.returncode == 1 and one_line(p) and "results/README.md" in p.stderr and "main-run" in p.stderr,
          f"a hand-edited number fails --check: exit 1, one line naming page and block: {p.returncode} {p.stderr.strip()!r}")
    check(open(readme).read() == edited, "--check writes nothing")
    p = tool(root=tmp)
    check(p.returncode == 0 and open(readme).read() == text, "the write mode restores the block from the tables")
    # the prose outside the blocks is the author's: editing it does not fail the check
    with open(readme, "a") as f:
        f.write("\nA hand-written note with a number, 1.23.\n")
    check(tool("--check", root=tmp).returncode == 0, "prose outside the blocks is not checked")
    # a table that changed (as after a regeneration) makes its block stale
    plates_csv = os.path.join(tmp, "results", "plates", "plates.csv")
    plates_text = open(plates_csv).read()
    with open(plates_csv, "w") as f:
        f.write(plates_text.replace("layer-r02,30,", "layer-r02,31,", 1).replace(",0.579997,", ",0.579000,", 1))
    p = tool("--check", root=tmp)
    check(p.returncode == 1 and "results/plates/README.md" in p.stderr and "plates" in p.stderr,
          f"a regenerated table makes its block stale: {p.stderr.strip()!r}")
    with open(plates_csv, "w") as f:
        f.write(plates_text)

    # --- bad input: one line naming the file, exit 2, nothing written ---------------
    before = {pg: open(os.path.join(tmp, pg)).read() for pg in pages}
    os.remove(os.path.join(tmp, "results", "tables", "provenance.json"))
    for mode in ([], ["--check"]):
        p = tool(*mode, root=tmp)
        check(p.returncode == 2 and one_line(p) and "results/tables/provenance.json" in p.stderr
              and "missing" in p.stderr,
              f"a missing table {' '.join(mode) or '(write)'}: exit 2, one line naming it: {p.returncode} {p.stderr.strip()!r}")
    check(all(open(os.path.join(tmp, pg)).read() == before[pg] for pg in pages),
          "a missing table writes no page (no block half-updated)")
    shutil.copy2(os.path.join(ROOT, "results", "tables", "provenance.json"),
                 os.path.join(tmp, "results", "tables", "provenance.json"))
    plates_readme = os.path.join(tmp, "results", "plates", "README.md")
    with open(plates_readme, "w") as f:
        f.write(before["results/plates/README.md"].replace("<!-- end plates -->", ""))
    p = tool(root=tmp)
    check(p.returncode == 2 and one_line(p) and "results/plates/README.md" in p.stderr and "plates" in p.stderr,
          f"a page without its block: exit 2, one line naming the page: {p.stderr.strip()!r}")
    check(all(open(os.path.join(tmp, pg)).read() == before[pg] for pg in pages if pg != "results/plates/README.md"),
          "a page without its block: no other page written")
finally:
    shutil.rmtree(tmp, ignore_errors=True)

print(f"{len(failures)} failures" if failures else "all checks passed")
sys.exit(1 if failures else 0)
