"""Writing tables and figures: atomically (a killed job leaves nothing that looks
finished), CSV with the provenance header as # comments, Markdown with it as a list."""
import json
import math
import os
import tempfile

import pandas as pd


def _temporary(path, suffix=""):
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    return tempfile.mkstemp(dir=d, prefix=os.path.basename(path) + ".tmp.", suffix=suffix)


def atomic_write(path, text):
    """Write to a temporary file in the same directory, then rename."""
    fd, tmp = _temporary(path)
    with os.fdopen(fd, "w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def atomic_savefig(fig, path, dpi=120):
    """Save a matplotlib figure under a temporary name in the same directory, then rename."""
    fd, tmp = _temporary(path, ".png")
    os.close(fd)
    fig.savefig(tmp, dpi=dpi)
    os.replace(tmp, path)


def load_json(path):
    with open(path) as f:
        return json.load(f)


def read_table(path):
    """A table this workflow wrote (its provenance header is # comments)."""
    return pd.read_csv(path, comment="#")


def csv_text(df, header, what):
    """A CSV table: `# what`, the header lines as comments, then the data."""
    head = [f"# {what}"] + ["# " + line for line in header]
    return "\n".join(head) + "\n" + df.to_csv(index=False, float_format="%.6g")


def md_header(title, header):
    return f"# {title}\n\n" + "\n".join(f"- {line}" for line in header) + "\n\n"


def md_table(df, columns, formats=None):
    """A Markdown table of df[columns]; formats maps a column to a format function."""
    formats = formats or {}
    out = "| " + " | ".join(columns) + " |\n|" + "---|" * len(columns) + "\n"
    for _, r in df.iterrows():
        cells = []
        for c in columns:
            v = r[c]
            if c in formats:
                cells.append(formats[c](v))
            elif isinstance(v, float):
                cells.append("–" if math.isnan(v) else f"{v:.4g}")
            else:
                cells.append(str(v))
        out += "| " + " | ".join(cells) + " |\n"
    return out


def md_rows(header, rows):
    """A Markdown table from its header cells and one list of cell texts per row."""
    out = "| " + " | ".join(header) + " |\n" + "|---" * len(header) + "|\n"
    return out + "".join("| " + " | ".join(cells) + " |\n" for cells in rows)


def missing(v):
    return v is None or (isinstance(v, float) and math.isnan(v))


def plus_minus(v, e, value_format=".4g", error_format=".2g"):
    """"v ± e", or "–" for a missing value."""
    return "–" if missing(v) else f"{v:{value_format}} ± {e:{error_format}}"
