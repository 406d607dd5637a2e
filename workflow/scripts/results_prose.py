#!/usr/bin/env python3
"""Write the generated blocks of the pages that quote committed results (issue 17;
docs/workflow.md, "Regenerating every published result"; jammap/prose.py says which):

    /usr/bin/python3 workflow/scripts/results_prose.py               # rewrite every block
    /usr/bin/python3 workflow/scripts/results_prose.py --stage main  # the blocks made from a stage's tables
    /usr/bin/python3 workflow/scripts/results_prose.py --check       # exit 1 if a block differs, nothing written
    /usr/bin/python3 workflow/scripts/results_prose.py --list        # page, block, stages, per line

Every block is made from the committed tables alone (no simulation); regenerate_results.py
runs it after each stage for that stage's blocks. A missing table or page without its
block is one line naming the file, exit 2, and nothing is written."""
import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, "tools"))
from jammap import prose  # noqa: E402
import marked_block  # noqa: E402


def render_all(root, blocks):
    """{(page, name): body} for every block, or ProseError / BlockError before anything is written."""
    bodies = {}
    for b in blocks:
        page = os.path.join(root, b["page"])
        if not os.path.isfile(page):
            raise prose.ProseError(f"{b['page']}: missing (the page of block {b['name']})")
        try:
            marked_block.read_block(page, b["name"])  # the page has the block, once
        except marked_block.BlockError as e:
            raise marked_block.BlockError(str(e).replace(page, b["page"])) from None
        bodies[(b["page"], b["name"])] = b["render"](root)
    return bodies


def check(root, blocks):
    """The first block whose committed text differs from what the tables give, or None."""
    for (page, name), body in render_all(root, blocks).items():
        if marked_block.read_block(os.path.join(root, page), name) != body:
            return page, name
    return None


def write(root, blocks):
    """Rewrite the blocks; returns the (page, name) that changed."""
    changed = []
    for (page, name), body in render_all(root, blocks).items():
        full = os.path.join(root, page)
        if marked_block.read_block(full, name) != body:
            marked_block.replace_block(full, name, body)
            changed.append((page, name))
    return changed


def main(argv=None):
    ap = argparse.ArgumentParser(prog="workflow/scripts/results_prose.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if a block differs from the tables (nothing written)")
    ap.add_argument("--stage", action="append", metavar="NAME", help="only the blocks made from this stage's tables")
    ap.add_argument("--list", action="store_true", help="list the blocks")
    ap.add_argument("--root", default=ROOT, help="the repository (default: this script's)")
    args = ap.parse_args(argv)
    known = {s for b in prose.BLOCKS for s in b["stages"]}
    for s in args.stage or []:
        if s not in known:
            print(f"results_prose: --stage {s}: no block is made from it (expected one of {', '.join(sorted(known))})",
                  file=sys.stderr)
            return 2
    blocks = prose.blocks_for(args.stage)
    if args.list:
        for b in blocks:
            print(f"{b['page']}  {b['name']}  (after stage {', '.join(b['stages'])})")
        return 0
    try:
        if args.check:
            bad = check(args.root, blocks)
            if bad:
                print(f"results_prose: {bad[0]}: block {bad[1]} differs from what the committed tables give "
                      "(edited by hand, or tables regenerated; rewrite it: /usr/bin/python3 "
                      "workflow/scripts/results_prose.py)", file=sys.stderr)
                return 1
            print(f"results_prose: {len(blocks)} blocks agree with the committed tables")
            return 0
        changed = write(args.root, blocks)
    except (prose.ProseError, marked_block.BlockError) as e:
        print(f"results_prose: {e}", file=sys.stderr)
        return 2
    print(f"results_prose: {len(changed)} of {len(blocks)} blocks rewritten"
          + (": " + ", ".join(f"{p} {n}" for p, n in changed) if changed else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
