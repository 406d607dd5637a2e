"""The workflow's Python package (docs/workflow.md, "The jammap package").

Imported by the rules (workflow/rules/*.smk) and the rule scripts (workflow/scripts/*.py);
one module per purpose, each usable without a running workflow (tests/workflow/
test_jammap_package.py):

  grid         the grid axes (one table), the grid as canonical strings, seed chunks
  paths        canonical numbers, the file layout under WORK, parameters parsed from paths
  scenes       the scenes generated for jamsim: run, preparation
  jamsim       the calls of `jamsim check`, the collision time
  config       loading and validating a config against the schema
  experiments  the paper's experiments: rotate and cycle runs, their scenes
  accuracy     the accuracy study: knobs, collision, static and phase-level scenes
  provenance   what produced a table: config hash, versions, jamsim CPU time
  experiment_tables  the experiments' table header; their runs with jamana's results
  tables       atomic writers, CSV with provenance header, Markdown tables
  stats        means over seeds with their uncertainty, agreement at 2 sigma
  regimes      the regime names and their colours
  early_stop   rows of `jamana early-stop` outputs
  rule         the start of every rule script (stderr to the rule's log)
  cost         jamsim's CPU seconds per process (getrusage), the cost of runs and packings
  mapping      the mapping mode: checks of map:, the rounds, the driver (workflow/scripts/map.py)
  summaries    a mapping's compact per-run summaries: save, restore, which runs are summarised
  experiment_summaries  the experiments' compact set: save, restore, which runs are summarised
  prose        the generated blocks of the pages that quote committed results (results_prose.py)
"""
