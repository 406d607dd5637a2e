"""A generated block inside a hand-written Markdown page (docs/validation.md's agreement
table, bench/RESULTS.md's figures): the text between

    <!-- begin NAME: ... -->
    <!-- end NAME -->

is replaced, everything else on the page is kept, so a script can regenerate its
measurements without erasing the prose around them (workflow/scripts/regenerate_results.py).
The page is written under a temporary name and renamed: never half-written."""
import os
import re
import tempfile


class BlockError(Exception):
    pass


def _pattern(name):
    return re.compile(r"(<!-- begin %s:[^\n]*-->\n)(.*?)(<!-- end %s -->)" % (re.escape(name), re.escape(name)), re.S)


def read_block(path, name):
    """The text inside block NAME of the page, or BlockError if it has none (or two)."""
    with open(path) as f:
        text = f.read()
    found = _pattern(name).findall(text)
    if len(found) != 1:
        raise BlockError(f"{path}: expected one block '<!-- begin {name}: ... -->' ... '<!-- end {name} -->', "
                         f"found {len(found)}")
    return found[0][1]


def replace_block(path, name, body):
    """Put `body` (Markdown, ending in a newline) inside block NAME of the page at `path`."""
    read_block(path, name)  # exactly one block, or BlockError before anything is written
    with open(path) as f:
        text = f.read()
    if not body.endswith("\n"):
        body += "\n"
    new = _pattern(name).sub(lambda m: m.group(1) + body + m.group(3), text)
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(os.path.abspath(path)), prefix=".tmp-", suffix=".md")
    with os.fdopen(fd, "w") as f:
        f.write(new)
    os.chmod(tmp, 0o644)
    os.replace(tmp, path)
