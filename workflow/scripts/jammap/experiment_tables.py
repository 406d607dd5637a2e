"""The header of the experiments' tables: the phase sweep's provenance, pointing at the
config file, and the config's sizing note (experiments.note)."""
from . import provenance as prov_
from .tables import atomic_write, csv_text
from .tables import md_header as _md_header


def provenance(sm, runs, packings):
    """(provenance, {file: jamsim seconds}) of an experiments table (sm: the snakemake object)."""
    return prov_.provenance(sm.params, runs, packings, note=sm.params.config.get("experiments", {}).get("note", ""))


def header_lines(prov):
    return prov_.lines(prov, prov_.config_in_repository(prov))


def write_csv(path, df, prov, what):
    atomic_write(path, csv_text(df, header_lines(prov), what))


def md_header(title, prov):
    return _md_header(title, header_lines(prov))
