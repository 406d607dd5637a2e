"""The header of the experiments' tables: the phase sweep's provenance, pointing at the
config file, and the config's sizing note (experiments.note)."""
from . import cost as cost_
from . import provenance as prov_
from .paths import params_of
from .tables import atomic_write, csv_text, load_json
from .tables import md_header as _md_header


def provenance(sm, runs, packings):
    """(provenance, {file: jamsim CPU seconds}) of an experiments table (sm: the snakemake
    object): the CPU of each jamsim process (getrusage, its cost file), not its clock."""
    cpu = {p: cost_.file_of(p, sm.params.work) for p in list(runs) + list(packings)}
    return prov_.provenance(sm.params, runs, packings, note=sm.params.config.get("experiments", {}).get("note", ""),
                            cpu=cpu)


def per_run(results, runs):
    """(the run's path parameters, its jamana result, the result file, the run file) of
    each run; results and runs are in the same order (the rule lists them so)."""
    for result, run in zip(results, runs):
        yield params_of(run), load_json(result), result, run


def header_lines(prov):
    return prov_.lines(prov, prov_.config_in_repository(prov))


def write_csv(path, df, prov, what):
    atomic_write(path, csv_text(df, header_lines(prov), what))


def md_header(title, prov):
    return _md_header(title, header_lines(prov))
