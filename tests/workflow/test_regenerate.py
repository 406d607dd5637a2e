#!/usr/bin/env python3
"""ctest workflow.regenerate_list: the driver that regenerates every published result
(workflow/scripts/regenerate_results.py, docs/workflow.md) lists every stage, refuses an
unknown stage and a dirty tree (exit 2, one line), lets an interrupted regeneration's own
outputs through, and covers every committed result: each results/**/*.{md,csv} whose
header names a repository revision is a file some stage writes or retires, so a new
result cannot be forgotten. No simulation."""
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
DRIVER = os.path.join(ROOT, "workflow", "scripts", "regenerate_results.py")
sys.path.insert(0, os.path.join(ROOT, "workflow", "scripts"))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import marked_block  # noqa: E402
import regenerate_results as regen  # noqa: E402

# Every kind of published result (issue 17); a stage dropped from the driver fails here.
EXPECTED_STAGES = ["validation", "uniform", "main", "plates", "accuracy", "accuracy_lines", "experiments",
                   "probe", "bench"]
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def driver(*args, root=ROOT):
    script = os.path.join(root, "workflow", "scripts", "regenerate_results.py")
    return subprocess.run(["/usr/bin/python3", script, *args], text=True, capture_output=True, cwd=root)


def git(root, *args):
    subprocess.run(["git", "-C", root, "-c", "user.name=t", "-c", "user.email=t@t", *args], check=True,
                   capture_output=True)


# --- --list and --only ----------------------------------------------------------------
p = driver("--list")
check(p.returncode == 0, "--list exits 0")
listed = [line.split()[0] for line in p.stdout.splitlines()
          if line and not line.startswith((" ", "code", "total", "campaign"))]
check(listed == EXPECTED_STAGES, f"--list names every stage in order: {listed}")
campaigns = [line.split()[1] for line in p.stdout.splitlines() if line.startswith("campaign")]
check(campaigns == [c["prefix"] for c in regen.CAMPAIGNS], f"--list names the campaigns it does not re-run: {campaigns}")
check("total estimate:" in p.stdout, "--list ends with the total estimate")
check([s["name"] for s in regen.STAGES] == EXPECTED_STAGES, "the driver's stages are the expected ones")
p = driver("--only", "nosuch", "--dry-run")
check(p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1 and "nosuch" in p.stderr,
      f"an unknown stage is refused with one line and exit 2: {p.returncode} {p.stderr.strip()!r}")

# --- every committed result belongs to a stage ----------------------------------------
covered = {f for s in regen.STAGES for f in regen.stage_files(s)}
tracked = regen.tracked_under(["results", "bench", "docs"])
stamped = [f for f in tracked if f.endswith((".md", ".csv")) and regen.stamped_revisions(os.path.join(ROOT, f))]
check(len(stamped) > 50, f"the check sees the committed results' headers ({len(stamped)} files name a revision)")
missing = [f for f in stamped if f not in covered and not f.startswith("results/accuracy-lines/")
           and not regen.in_campaign(f)]
check(not missing, "every result whose header names a revision is written by a stage"
      + (f"; not: {', '.join(missing[:5])}" if missing else ""))
# Everything else under results/ is hand-written or an input a stage reads (the line study's
# committed summaries and calibration), or a campaign's (regen.CAMPAIGNS: the paper-fidelity
# experiments' summaries and settle probe, stage 5's mapping; resumed across sessions, not a
# stage); a new file there must be added to a stage, a campaign or here.
# results/README.md and results/plates/README.md are hand-written pages with generated
# blocks (results_prose.py): outputs of the stages whose tables the blocks quote.
NOT_GENERATED = {"results/.gitignore", "results/plates/.gitignore",
                 "results/experiments/discussion.md", "results/experiments-paper/discussion.md",
                 "results/accuracy-lines/calibration/calibration.json"}
stray = [f for f in regen.tracked_under(["results"]) if f not in covered and f not in NOT_GENERATED
         and not f.startswith("results/accuracy-lines/summaries/") and not regen.in_campaign(f)]
check(not stray, "every committed file under results/ is written by a stage or listed as hand-written/input"
      + (f"; not: {', '.join(stray[:5])}" if stray else ""))
for f in ("bench/RESULTS.md", "docs/validation.md", "results/paper-comparison.md", "results/README.md",
          "results/plates/README.md", "docs/accuracy.md"):
    check(f in covered, f"{f} is written by a stage")
# the pages' generated blocks (jammap/prose.py): each rewritten after the stages whose tables
# it quotes, and --list says so
p = driver("--list")
for s in regen.STAGES:
    blocks = [b for b in regen.prose.BLOCKS if s["name"] in b["stages"]]
    check(s["prose"] == [b["name"] for b in blocks] and all(b["page"] in s["outputs"] for b in blocks),
          f"{s['name']}: its blocks ({', '.join(s['prose']) or 'none'}) are rewritten after it, their pages its outputs")
    if blocks:
        check(f"results_prose.py --stage {s['name']}" in p.stdout, f"{s['name']}: --list shows its blocks' command")
for s in regen.STAGES:
    files = regen.stage_files(s)
    check(bool(files) and all(o.rstrip("/") in tracked or any(f.startswith(o + "/") for f in files) for o in s["outputs"]),
          f"{s['name']}: every output is committed")
    check(all(st in files for st in s["stamps"]), f"{s['name']}: its stamps are among its outputs")

# --- the stamp: a versions line or a generated block ----------------------------------
tmp = tempfile.mkdtemp(prefix="jammap_regen_test_")
try:
    page = os.path.join(tmp, "page.md")
    with open(page, "w") as f:
        f.write("# t\n\nprose repository 1111111\n<!-- begin b: x -->\nold\n<!-- end b -->\nafter\n")
    check(regen.stamped_revisions(page) == [], "a page's block without a revision names none (prose ignored)")
    marked_block.replace_block(page, "b", "| repository | 2222222 (code) |\n")
    text = open(page).read()
    check(text.startswith("# t\n\nprose repository 1111111\n") and text.endswith("<!-- end b -->\nafter\n"),
          "replace_block keeps the page around the block")
    check(regen.stamped_revisions(page) == ["2222222"], "the block's revision is the stamp")
    table = os.path.join(tmp, "t.md")
    with open(table, "w") as f:
        f.write("# t\n\n- versions: jamsim 0.1.0 (abc); repository 3333333-dirty\n")
    check(regen.stamped_revisions(table) == ["3333333-dirty"], "a table's versions line is its stamp")
    with open(table, "w") as f:
        f.write("# t\n\n- versions: jamsim 0.1.0 (aaa111) for 40 files, 0.1.0 (bbb222) for 6; "
                "jamana 0.1.0 (ccc333); repository 3333333\n")
    check(regen.stamped_jamsim(table) == ["0.1.0 (aaa111)", "0.1.0 (bbb222)"],
          "a table made by two jamsim builds names both (so it is not current for either)")
    stage = {"name": "t", "stamps": [table]}
    check(regen.is_current(stage, "3333333", "0.1.0 (aaa111)") is False
          and regen.is_current({**stage, "pinned_engine": True}, "3333333", "0.1.0 (aaa111)") is True,
          "a stale build makes a stage not current, unless it is pinned to its own engine")
    try:
        marked_block.replace_block(table, "b", "x\n")
        check(False, "a page without the block is refused")
    except marked_block.BlockError:
        check(open(table).read().endswith("repository 3333333\n"), "a page without the block is refused, unchanged")

    # --- a dirty tree is refused; the stages' own outputs are not ----------------------
    repo = os.path.join(tmp, "repo")
    shutil.copytree(os.path.join(ROOT, "workflow", "scripts"), os.path.join(repo, "workflow", "scripts"),
                    ignore=shutil.ignore_patterns("__pycache__"))
    os.makedirs(os.path.join(repo, "results", "tables"))
    os.makedirs(os.path.join(repo, "engine"))
    with open(os.path.join(repo, "results", "tables", "phase_lines.md"), "w") as f:
        f.write("- versions: repository 0000000\n")
    with open(os.path.join(repo, "engine", "step.cpp"), "w") as f:
        f.write("int x;\n")
    git(repo, "init", "-q")
    git(repo, "add", ".")
    git(repo, "commit", "-q", "-m", "t")
    p = driver("--dry-run", "--only", "accuracy_lines", root=repo)
    check(p.returncode == 0, f"a clean tree is accepted: {p.returncode} {p.stderr.strip()[-200:]!r}")
    with open(os.path.join(repo, "results", "tables", "phase_lines.md"), "a") as f:
        f.write("regenerated\n")
    p = driver("--dry-run", "--only", "accuracy_lines", root=repo)
    check(p.returncode == 0, "a stage's own output, changed by an interrupted regeneration, is accepted")
    with open(os.path.join(repo, "engine", "step.cpp"), "a") as f:
        f.write("int y;\n")
    p = driver("--dry-run", "--only", "accuracy_lines", root=repo)
    lines = p.stderr.strip().splitlines()
    check(p.returncode == 2 and len(lines) == 1 and "engine/step.cpp" in lines[0],
          f"a changed engine source is refused with one line and exit 2: {p.returncode} {lines}")
    git(repo, "checkout", "-q", "engine/step.cpp")
    with open(os.path.join(repo, "notes.md"), "w") as f:
        f.write("x\n")
    p = driver("--dry-run", "--only", "accuracy_lines", root=repo)
    check(p.returncode == 2 and "notes.md" in p.stderr, "an untracked file is refused (exit 2)")
finally:
    shutil.rmtree(tmp, ignore_errors=True)

if failures:
    print("FAIL: %d checks: %s" % (len(failures), "; ".join(failures)))
    sys.exit(1)
print("PASS")
