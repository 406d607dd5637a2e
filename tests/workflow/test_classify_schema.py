"""The workflow config's `classify:` keys and bounds are jamana's thresholds.

jamana defines its classify thresholds once (analysis/src/classify.h,
kClassifyThresholdFields) and prints them with `jamana classify --help`; the config
schema spells them again for validation at load time. This test fails when the two
disagree: a key one side lacks, or a bound of another kind or value.

usage: test_classify_schema.py JAMANA SCHEMA.yaml
"""
import re
import subprocess
import sys

import yaml

FLAG = re.compile(r"^\s+--(?P<flag>[a-z-]+) X\s+default \S+, (?P<op>>=|>) (?P<bound>\S+),")


def jamana_thresholds(jamana):
    text = subprocess.run([jamana, "classify", "--help"], check=True, capture_output=True, text=True).stdout
    out = {}
    for line in text.splitlines():
        m = FLAG.match(line)
        if m:
            out[m["flag"]] = (m["op"], float(m["bound"]))
    if not out:
        sys.exit(f"FAIL: no thresholds found in `{jamana} classify --help`:\n{text}")
    return out


def schema_thresholds(path):
    with open(path) as f:
        props = yaml.safe_load(f)["properties"]["classify"]["properties"]
    out = {}
    for key, spec in props.items():
        if "minimum" in spec:
            out[key] = (">=", float(spec["minimum"]))
        elif "exclusiveMinimum" in spec:
            out[key] = (">", float(spec["exclusiveMinimum"]))
        else:
            out[key] = ("none", 0.0)
    return out


def main():
    jamana, schema = sys.argv[1], sys.argv[2]
    ours, theirs = jamana_thresholds(jamana), schema_thresholds(schema)
    problems = [f"{k}: jamana {ours.get(k, 'absent')}, schema {theirs.get(k, 'absent')}"
                for k in sorted(set(ours) | set(theirs)) if ours.get(k) != theirs.get(k)]
    if problems:
        sys.exit("FAIL: classify thresholds differ between jamana and the schema:\n  " + "\n  ".join(problems))
    print(f"ok: {len(ours)} classify thresholds agree")


if __name__ == "__main__":
    main()
