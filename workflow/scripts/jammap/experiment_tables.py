"""The header of the experiments' tables: the phase sweep's provenance, pointing at the
config file, and the config's sizing note (experiments.note)."""
from . import cost as cost_
from . import provenance as prov_
from .paths import params_of
from .tables import atomic_write, csv_text, load_json
from .tables import md_header as _md_header


def provenance(sm):
    """(provenance, {file: jamsim CPU seconds}) of an experiments table (sm: the snakemake
    object) from every run and packing of the table (params runs, packings): the CPU of each
    jamsim process (getrusage, its cost file), not its clock. A summarised file, gone
    (jammap.experiment_summaries), is read from its summary (params summaries)."""
    runs, packings = list(sm.params.runs), list(sm.params.packings)
    cpu = {p: cost_.file_of(p, sm.params.work) for p in runs + packings}
    recorded = {f: load_json(s) for f, s in sm.params.summaries.items()}
    return prov_.provenance(sm.params, runs, packings, note=sm.params.config.get("experiments", {}).get("note", ""),
                            cpu=cpu, recorded=recorded)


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
