$schema: "http://json-schema.org/draft-07/schema#"
description: >
  Configuration of the jammap phase-diagram sweep (docs/workflow.md). Every key is
  checked when the Snakefile loads the config; an unknown key or a bad value stops the
  workflow before any job runs, naming the key.
type: object
additionalProperties: false
required: [name]
properties:
  name:
    type: string
    pattern: "^[A-Za-z0-9_.-]+$"
    description: label of the sweep, written into every table
  results:
    type: string
    minLength: 1
    default: results
    description: output directory, relative to the working directory
  allow_dirty:
    type: boolean
    default: false
    description: >
      permit writing into the repository's results/ from code with uncommitted changes
      (private work; refused otherwise, and the tables' versions line then says so)
  build_dir:
    type: string
    minLength: 1
    default: build
    description: CMake build directory holding engine/jamsim and analysis/jamana (relative paths are taken from the repository root)
  fidelity:
    enum: [draft, standard, paper]
    default: standard
    description: jamsim fidelity preset (docs/scene.md); explicit values under `scene` win
  grid:
    description: the uniform sweep (a config has either grid or map)
    type: object
    additionalProperties: false
    required: [phi, sigma, mu, seeds]
    properties:
      phi:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.74}
      sigma:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, minimum: 0}
      mu:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, minimum: 0}
      seeds:
        description: a list of seeds, or {first, count}
        oneOf:
          - type: array
            minItems: 1
            uniqueItems: true
            items: {type: integer, minimum: 0}
          - type: object
            additionalProperties: false
            required: [count]
            properties:
              first: {type: integer, minimum: 0, default: 1}
              count: {type: integer, minimum: 1}
  map:
    type: object
    additionalProperties: false
    description: >
      the mapping mode (docs/workflow.md, Mapping): rounds of runs placed by jamana propose
      until every line's standard error is at most `precision` or the budget is spent. Run it
      with workflow/scripts/map.py. A config has either grid or map.
    required: [precision, budget, coarse, targets]
    properties:
      precision: {type: number, exclusiveMinimum: 0, description: target standard error of every line (phi units)}
      budget:
        description: "{runs: N} or {cpu_seconds: S} (jamsim CPU of runs and packings, coarse start included)"
        oneOf:
          - type: object
            additionalProperties: false
            required: [runs]
            properties: {runs: {type: integer, minimum: 1}}
          - type: object
            additionalProperties: false
            required: [cpu_seconds]
            properties: {cpu_seconds: {type: number, exclusiveMinimum: 0}}
      batch: {type: integer, minimum: 1, default: 8, description: points jamana propose places per target and round}
      phi_step: {type: number, exclusiveMinimum: 0, default: 0.0005, description: proposed phi are multiples of it}
      first_seed: {type: integer, minimum: 0, default: 1}
      max_rounds: {type: integer, minimum: 1, default: 30}
      coarse:
        type: object
        additionalProperties: false
        required: [phi, seeds]
        description: the coarse start, round 0 (the phi inside each target's range, seeds first_seed...)
        properties:
          phi: {$ref: "#/definitions/phis"}
          seeds: {type: integer, minimum: 1}
      targets:
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [sigma, mu, phi]
          properties:
            sigma: {type: number, minimum: 0}
            mu: {type: number, minimum: 0}
            phi:
              description: "[lo, hi], 0 < lo < hi < 0.74: where the lines are sought"
              type: array
              minItems: 2
              maxItems: 2
              items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.74}
      uniform_reference:
        type: array
        items: {type: string}
        description: >
          optional: map_rounds.csv-style CSV files (uniform sweeps' se vs CPU, from
          workflow/scripts/uniform_convergence.py) drawn in the convergence figure
  t_max:
    type: number
    exclusiveMinimum: 0
    default: 100
    description: simulated time of every run (tau)
  scene:
    type: object
    default: {}
    description: >
      explicit scene values (docs/scene.md) merged into every generated scene; they win over
      the fidelity preset. The grid keys (system.phi, system.seed, contact.mu,
      protocol.sigma), stop.t_max and system.particles come from the grid and may not be set here;
      jamsim checks the rest when the config is loaded.
    not:
      anyOf:
        - {required: [fidelity]}
        - properties: {system: {anyOf: [{required: [phi]}, {required: [seed]}, {required: [particles]}]}}
          required: [system]
        - properties: {contact: {required: [mu]}}
          required: [contact]
        - properties: {protocol: {required: [sigma]}}
          required: [protocol]
        - properties: {stop: {required: [t_max]}}
          required: [stop]
  classify:
    type: object
    default: {}
    description: jamana classify thresholds (docs/analysis.md); absent keys keep jamana's defaults; names and bounds are jamana's (`jamana classify --help`, checked by tests/workflow/test_classify_schema.py)
    additionalProperties: false
    properties:
      block-time: {type: number, exclusiveMinimum: 0}
      arrest-displacement: {type: number, exclusiveMinimum: 0}
      arrest-hold: {type: number, exclusiveMinimum: 0}
      flow-velocity: {type: number, exclusiveMinimum: 0}
      steady-ratio: {type: number, minimum: 1}
      steady-duration: {type: number, minimum: 0}
      slip-strain: {type: number, minimum: 0}
      until: {type: number, minimum: 0}
  contacts:
    type: object
    default: {}
    additionalProperties: false
    properties:
      rattler-min-contacts: {type: integer, minimum: 0}
      strong-fraction: {type: number, exclusiveMinimum: 0, maximum: 1}
  fit:
    type: object
    default: {}
    additionalProperties: false
    properties:
      bootstrap: {type: integer, minimum: 0, default: 200}
      seed: {type: integer, minimum: 0, default: 1}
  repro:
    type: object
    default: {}
    additionalProperties: false
    properties:
      sample: {type: integer, minimum: 1, default: 2, description: number of finished runs re-run by the repro target}
      seed: {type: integer, minimum: 0, default: 0, description: seed of the random choice of runs}
  accuracy:
    type: object
    additionalProperties: false
    description: >
      the accuracy study (docs/accuracy.md, target `accuracy`); the grid above is its
      phase level's reference sweep and the fidelity its reference
    required: [tables, levels, contact, static]
    properties:
      tables: {type: string, minLength: 1, description: "where accuracy.csv, .md, .png and early_stop.csv go"}
      levels:
        type: object
        additionalProperties: false
        description: >
          per level, the knobs it varies and their values (each list must hold the reference
          value); t_max and seeds (numbers of seeds) are judged on the reference runs
        properties:
          contact:
            type: object
            additionalProperties: false
            properties:
              dt_over_tc: {type: array, minItems: 1, uniqueItems: true, items: {type: number, exclusiveMinimum: 0}}
              k_n: {type: array, minItems: 1, uniqueItems: true, items: {type: number, exclusiveMinimum: 0}}
          static:
            type: object
            additionalProperties: false
            properties:
              dt_over_tc: {type: array, minItems: 1, uniqueItems: true, items: {type: number, exclusiveMinimum: 0}}
              k_n: {type: array, minItems: 1, uniqueItems: true, items: {type: number, exclusiveMinimum: 0}}
              skin: {type: array, minItems: 1, uniqueItems: true, items: {type: number, exclusiveMinimum: 0}}
              box: {type: array, minItems: 1, uniqueItems: true, items: {type: number, exclusiveMinimum: 0}}
              preset: {type: array, minItems: 1, uniqueItems: true, items: {enum: [draft, standard, paper]}}
          phase:
            type: object
            additionalProperties: false
            properties:
              dt_over_tc: {type: array, minItems: 1, uniqueItems: true, items: {type: number, exclusiveMinimum: 0}}
              k_n: {type: array, minItems: 1, uniqueItems: true, items: {type: number, exclusiveMinimum: 0}}
              skin: {type: array, minItems: 1, uniqueItems: true, items: {type: number, exclusiveMinimum: 0}}
              box: {type: array, minItems: 1, uniqueItems: true, items: {type: number, exclusiveMinimum: 0}}
              preset: {type: array, minItems: 1, uniqueItems: true, items: {enum: [draft, standard, paper]}}
              t_max: {type: array, minItems: 1, uniqueItems: true, items: {type: number, exclusiveMinimum: 0}}
              seeds: {type: array, minItems: 1, uniqueItems: true, items: {type: integer, minimum: 1}}
      contact:
        type: object
        additionalProperties: false
        required: [pairs]
        properties:
          pairs: {type: integer, minimum: 1, description: collision pairs, touching at that many phases of a step}
      static:
        type: object
        additionalProperties: false
        required: [phi, seed, box, sigma, delta_sigma, t_settle, t_ramp, t_hold, period, smooth]
        properties:
          phi: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.74}
          seed: {type: integer, minimum: 0}
          box: {type: array, minItems: 3, maxItems: 3, items: {type: number, exclusiveMinimum: 0}}
          sigma: {type: number, minimum: 0}
          delta_sigma: {type: number, exclusiveMinimum: 0}
          t_settle: {type: number, minimum: 0}
          t_ramp: {type: number, minimum: 0}
          t_hold: {type: number, minimum: 0}
          period: {type: number, exclusiveMinimum: 0}
          smooth: {type: number, minimum: 0, description: jamana response --smooth (tau)}
  batch:
    type: object
    default: {}
    additionalProperties: false
    description: batching of short runs into one job
    properties:
      seeds:
        type: integer
        minimum: 1
        default: 1
        description: >
          K seeds of one (phi, sigma, mu) per jamsim process (`jamsim batch`); 1 = one job
          per run. Add seeds in whole chunks of K, or the last, partial chunk is re-run.
  resources:
    type: object
    default: {}
    additionalProperties: false
    description: per-job resources of the simulation rules (SLURM uses them)
    properties:
      mem_mb: {type: integer, minimum: 1, default: 500}
      prepare_runtime: {type: integer, minimum: 1, default: 10, description: minutes}
      runtime: {type: integer, minimum: 1, description: minutes per run; default from the fidelity and t_max}
  experiments:
    type: object
    additionalProperties: false
    description: >
      The paper's experiments (docs/workflow.md, "The paper's experiments";
      workflow/rules/experiments.smk). Optional: only the `experiments`, `fragility`,
      `cycles` and `force_network` targets read it. The grid above is then the set of
      constant-stress states of the force network (paper Fig. 3).
    required: [response, cycle]
    properties:
      mu: {type: number, minimum: 0, default: 0.8, description: friction of every rotate and cycle run}
      comparison:
        type: string
        minLength: 1
        description: where the paper-comparison page goes (default RESULTS/paper-comparison.md)
      note: {type: string, description: one line on the fidelity and sizing, copied into every table}
      hessian:
        type: object
        additionalProperties: false
        description: >
          the Hessian (paper Sec. 3) of the final, jammed states of the rotate runs at these phi
          (response.paths: delta_sigma, base period, every seed), with each rattler rule
        required: [phi]
        properties:
          phi: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.74}}
          rattler_min_contacts: {type: array, minItems: 1, default: [2, 3], items: {type: integer, minimum: 1}}
      discussion:
        type: string
        minLength: 1
        description: a hand-written Markdown file appended to the comparison page (why we disagree); it holds no numbers of its own. Relative paths are taken from the repository root
      paper_phi:
        type: array
        description: the paper's phi each of the config's phi stands for, [[scene phi, paper phi], ...], where the config gives the paper's values converted (config/experiments-paper.yaml); the comparison page names the paper's phi in its claims and recognises the paper's states (0.617, 0.606) by it. A phi not listed is the paper's own
        items: {type: array, minItems: 2, maxItems: 2, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}}
      phi_scale:
        type: object
        additionalProperties: false
        description: the scene's phi on other scales, phi_scale = a + b phi_scene, [a, b] or [a, b, sd of the conversion] (results/plates/phi_scales.md); the comparison page lists every phi on them and judges phi_j3 on each
        properties:
          source: {type: string}
          bulk: {type: array, minItems: 2, maxItems: 3, items: {type: number}}
          outer_centres: {type: array, minItems: 2, maxItems: 3, items: {type: number}}
      response:
        type: object
        additionalProperties: false
        description: the rotating perturbation (paper Figs. 4-6), protocol rotate
        required: [sigma, seeds, paths, threshold, open, rate_check]
        properties:
          sigma: {type: number, exclusiveMinimum: 0}
          seeds: {$ref: "#/definitions/seeds"}
          t_settle: {type: number, minimum: 0, default: 20, description: tau under sigma alone (the state jams)}
          settle:
            type: object
            additionalProperties: false
            description: jamsim protocol.settle (docs/scene.md) - with until arrested, sigma alone for at least t_settle and then until the plate stays within displacement (D) for duration (tau), at most until max (tau); the rest of the schedule moves with it
            required: [until]
            properties:
              until: {enum: [time, arrested]}
              max: {type: number, minimum: 0}
              displacement: {type: number, exclusiveMinimum: 0}
              duration: {type: number, exclusiveMinimum: 0}
          t_ramp: {type: number, minimum: 0, default: 5, description: tau over which delta_sigma rises}
          t_hold: {type: number, minimum: 0, default: 45, description: tau at which theta starts turning; t_hold - t_settle - t_ramp >= smooth x rate_check.period_factor}
          period: {type: number, exclusiveMinimum: 0, default: 50}
          turns: {type: number, exclusiveMinimum: 0, default: 1}
          t_after: {type: number, minimum: 0, default: 20, description: tau simulated after the last turn; >= smooth x rate_check.period_factor}
          smooth: {type: number, minimum: 0, default: 10, description: jamana response --smooth (tau)}
          paths:
            type: object
            additionalProperties: false
            required: [phi, delta_sigma]
            properties:
              phi: {$ref: "#/definitions/phis"}
              delta_sigma: {type: number, exclusiveMinimum: 0}
          threshold:
            type: object
            additionalProperties: false
            required: [phi, delta_sigma]
            properties:
              phi: {$ref: "#/definitions/phis"}
              delta_sigma: {$ref: "#/definitions/positives"}
          open:
            type: object
            additionalProperties: false
            required: [phi, delta_sigma]
            properties:
              phi: {$ref: "#/definitions/phis"}
              delta_sigma: {type: number, exclusiveMinimum: 0}
          rate_check:
            type: object
            additionalProperties: false
            required: [phi, delta_sigma]
            properties:
              phi: {$ref: "#/definitions/phis"}
              delta_sigma: {type: number, exclusiveMinimum: 0}
              period_factor: {type: number, exclusiveMinimum: 1, default: 2}
          short_period:
            type: object
            additionalProperties: false
            description: the threshold states at these phi tested once more with turns of another period (the threshold series, the paths' delta_sigma where the phi has it, and the control where it has one), continuing the same settled states - a test short enough to fit between two slips (docs/workflow.md, "The short test")
            required: [phi, period]
            properties:
              phi: {$ref: "#/definitions/phis"}
              period: {type: number, exclusiveMinimum: 0}
          control:
            type: object
            additionalProperties: false
            description: the same states turned with a delta_sigma far below any response (the protocol needs delta_sigma > 0) - how far the plate moves under sigma alone during a test, against which an open path at these phi is judged (docs/workflow.md, "The control")
            required: [phi, delta_sigma]
            properties:
              phi: {$ref: "#/definitions/phis"}
              delta_sigma: {type: number, exclusiveMinimum: 0}
      cycle:
        type: object
        additionalProperties: false
        description: the stress cycle 0 -> sigma_m -> 0 (paper Figs. 7-9), protocol cycle
        required: [seeds, sweeps, rate_check]
        properties:
          seeds: {$ref: "#/definitions/seeds"}
          t_ramp: {type: number, exclusiveMinimum: 0, default: 20, description: tau from 0 to sigma_m (rate = sigma_m / t_ramp)}
          t_after: {type: number, exclusiveMinimum: 0, default: 15, description: tau after the cycle (jamana cycle settles over the last 10)}
          strain_error: {type: number, exclusiveMinimum: 0, default: 1.0e-5, description: floor of the error of one run's residual strain in the fit table}
          sweeps:
            type: array
            minItems: 1
            items:
              type: object
              additionalProperties: false
              required: [sigma_max, phi]
              properties:
                sigma_max: {type: number, exclusiveMinimum: 0}
                phi: {$ref: "#/definitions/phis"}
          rate_check:
            type: object
            additionalProperties: false
            required: [sigma_max, phi]
            properties:
              sigma_max: {type: number, exclusiveMinimum: 0}
              phi: {$ref: "#/definitions/phis"}
              factor: {type: number, exclusiveMinimum: 1, default: 2, description: the ramp time is multiplied by this (the rate divided)}
definitions:
  phis:
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.74}
  positives:
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: number, exclusiveMinimum: 0}
  seeds:
    description: a list of seeds, or {first, count}
    oneOf:
      - type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 0}
      - type: object
        additionalProperties: false
        required: [count]
        properties:
          first: {type: integer, minimum: 0, default: 1}
          count: {type: integer, minimum: 1}
