#!/usr/bin/python3
"""Do two table directories hold the same results, cost aside? (docs/workflow.md, "Reproducing
the published tables")

    /usr/bin/python3 workflow/scripts/compare_tables.py EXPECTED_DIR ACTUAL_DIR [--ignore-versions]

Every .csv, .md, .json and .yaml file of either directory must be in both and equal, except
what records cost, which differs from machine to machine and run to run:
  - header lines `cpu time: ...` (as `# cpu time:` in CSV, `- cpu time:` in Markdown),
  - CSV columns named cost_*, wall_* or cpu_*, Markdown table columns whose heading names
    CPU, cost or wall time,
  - JSON keys starting with cpu_ or cost.
--ignore-versions also skips the `versions:` lines and JSON "versions" (the revision of the
code changes with every engine commit; CI compares a fixed expected table this way).
Exit 0: equal; 1: they differ (the first differences are printed); 2: bad arguments."""
import argparse
import csv
import io
import json
import os
import re
import sys

EXTENSIONS = (".csv", ".md", ".json", ".yaml")
COST_COLUMN = re.compile(r"^(cost_|wall_|cpu_)")
COST_HEADING = re.compile(r"cpu|cost|wall", re.IGNORECASE)
SHOWN = 5  # differences printed per file


def header_kind(line):
    """'cost', 'versions' or None for a header line of any table format."""
    text = line.lstrip("#-").strip()
    if text.startswith("cpu time:"):
        return "cost"
    if text.startswith("versions:"):
        return "versions"
    return None


def keep_columns(cells, pattern):
    return [i for i, c in enumerate(cells) if not pattern.search(c.strip())]


def csv_lines(text, ignore_versions):
    """The comparable lines of a CSV table: comments without cost (and versions), rows
    without the cost columns."""
    out, keep = [], None
    for n, line in enumerate(text.splitlines(), 1):
        if line.startswith("#"):
            kind = header_kind(line)
            if kind == "cost" or (kind == "versions" and ignore_versions):
                continue
            out.append((n, line))
            continue
        cells = next(csv.reader(io.StringIO(line))) if line else []
        if keep is None:
            keep = keep_columns(cells, COST_COLUMN)
        out.append((n, ",".join(cells[i] for i in keep if i < len(cells))))
    return out


def md_lines(text, ignore_versions):
    """The comparable lines of a Markdown page: tables without their cost columns."""
    out, keep = [], None
    for n, line in enumerate(text.splitlines(), 1):
        kind = header_kind(line)
        if kind == "cost" or (kind == "versions" and ignore_versions):
            continue
        if line.startswith("|"):
            cells = line.strip().strip("|").split("|")
            if keep is None:  # the heading row of a new table
                keep = keep_columns(cells, COST_HEADING)
            out.append((n, "|".join(cells[i].strip() for i in keep if i < len(cells))))
        else:
            keep = None
            out.append((n, line))
    return out


def without_cost(value, ignore_versions):
    if isinstance(value, dict):
        return {k: without_cost(v, ignore_versions) for k, v in value.items()
                if not (k.startswith("cpu_") or k.startswith("cost") or (ignore_versions and k == "versions"))}
    if isinstance(value, list):
        return [without_cost(v, ignore_versions) for v in value]
    return value


def json_lines(text, ignore_versions):
    value = without_cost(json.loads(text), ignore_versions)
    return list(enumerate(json.dumps(value, indent=1, sort_keys=True).splitlines(), 1))


def plain_lines(text, ignore_versions):
    return list(enumerate(text.splitlines(), 1))


READERS = {".csv": csv_lines, ".md": md_lines, ".json": json_lines, ".yaml": plain_lines}


def table_files(directory):
    return sorted(f for f in os.listdir(directory)
                  if f.endswith(EXTENSIONS) and os.path.isfile(os.path.join(directory, f)))


def compare_file(expected, actual, ignore_versions):
    """The differences between two files, as printable lines (empty: equal)."""
    reader = READERS[os.path.splitext(expected)[1]]
    try:
        with open(expected, encoding="utf-8") as fe, open(actual, encoding="utf-8") as fa:
            e, a = reader(fe.read(), ignore_versions), reader(fa.read(), ignore_versions)
    except (ValueError, UnicodeDecodeError) as error:
        return [f"cannot be read: {error}"]
    diffs = []
    for (ne, le), (na, la) in zip(e, a):
        if le != la:
            diffs.append(f"line {ne} (actual {na}):\n    expected: {le}\n    actual:   {la}")
    if len(e) != len(a):
        diffs.append(f"{len(e)} comparable lines expected, {len(a)} found")
    return diffs


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("expected")
    parser.add_argument("actual")
    parser.add_argument("--ignore-versions", action="store_true")
    args = parser.parse_args(argv)
    for d in (args.expected, args.actual):
        if not os.path.isdir(d):
            print(f"compare_tables: {d}: expected a directory of tables", file=sys.stderr)
            return 2
    expected, actual = table_files(args.expected), table_files(args.actual)
    problems = [f"{f}: missing from {args.actual}" for f in expected if f not in actual]
    problems += [f"{f}: not in {args.expected}" for f in actual if f not in expected]
    for f in (f for f in expected if f in actual):
        diffs = compare_file(os.path.join(args.expected, f), os.path.join(args.actual, f), args.ignore_versions)
        if diffs:
            problems.append(f"{f}: {len(diffs)} difference(s)\n  " + "\n  ".join(diffs[:SHOWN]))
    if problems:
        print("\n".join(problems))
        print(f"compare_tables: {args.actual} differs from {args.expected} in {len(problems)} file(s)")
        return 1
    print(f"compare_tables: {len(expected)} files equal (cost aside"
          + (", versions aside" if args.ignore_versions else "") + ")")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
