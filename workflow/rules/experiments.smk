# The paper's experiments (docs/physics.md §6; docs/workflow.md, "The paper's experiments"):
#   force_network  Fig. 3     constant-sigma states of the grid -> jamana contacts
#   fragility      Figs. 4-6  protocol rotate -> jamana response --smooth
#   cycles         Figs. 7-9  protocol cycle -> jamana cycle -> jamana fit --law residual_strain
#   experiments    all three, and the paper-comparison page
# Read only when the config has an `experiments:` section (config/experiments.yaml,
# config/experiments-paper.yaml). Every experiment is ONE jamsim run from a packing of
# the prepare rule (same paths as the phase sweep): `jamsim run --from RUN.h5` would drop
# the tangential springs, so a state is never continued from another run.

EXP = config.get("experiments")
EXP_OUT = f"{OUT}/experiments" if EXP is None else OUT

if EXP is None:

    def _no_experiments(w):
        raise WorkflowError("the experiments targets need an `experiments:` section in the config "
                            "(use --configfile config/experiments.yaml)")

    rule experiments:
        input: _no_experiments

    rule fragility:
        input: _no_experiments

    rule cycles:
        input: _no_experiments

    rule force_network:
        input: _no_experiments

else:
    from jammap import experiments as jm_exp

    RESP = EXP["response"]
    CYC = EXP["cycle"]
    COMPARISON = EXP.get("comparison", f"{OUT}/paper-comparison.md")
    # the hand-written discussion is a committed file: a relative path is taken from the
    # repository root (like build_dir), so a run in another directory finds it
    DISCUSSION = EXP.get("discussion")
    if DISCUSSION and not os.path.isabs(DISCUSSION):
        DISCUSSION = os.path.join(REPO, DISCUSSION)
    jm_exp.check_holds(RESP)
    jm_exp.check_short_period(RESP)
    ROT_PATTERN = jm_exp.ROTATE_LEVELS
    CYC_PATTERN = jm_exp.CYCLE_LEVELS

    wildcard_constraints:
        dsigma=NUM, period=NUM, sigma_m=NUM, ramp=NUM

    # --- the runs ------------------------------------------------------------------
    FIXED = jm_exp.fixed_values(config["grid"])
    ROT_RUNS = jm_exp.rotate_runs(EXP, FIXED)
    CYC_RUNS = jm_exp.cycle_runs(EXP, FIXED)
    # Cycle sweeps with their ramp: one residual-strain fit each (the rate check is a
    # second ramp of one sweep; it is fitted too when it has enough phi).
    CYC_FITS = sorted({(r["sigma_m"], r["ramp"]) for r in CYC_RUNS})

    def rot_files(kind, ext, runs=ROT_RUNS):
        return [f"{WORK}/{kind}/{FID}/" + ROT_PATTERN.format(**r) + f".{ext}" for r in runs]

    def cyc_files(kind, ext, runs=CYC_RUNS):
        return [f"{WORK}/{kind}/{FID}/" + CYC_PATTERN.format(**r) + f".{ext}" for r in runs]

    def exp_packings(runs, present=False):
        """The packings of these runs; present=True: those that are not summarised."""
        keys = sorted({tuple(r[n] for n in jm_grid.PACKING_NAMES) for r in runs})
        return [PACKING.format(fid=FID, **dict(zip(jm_grid.PACKING_NAMES, k))) for k in keys
                if not (present and k in SUMMARISED_PACKINGS)]

    # Summarised runs (restored on another machine, jammap.experiment_summaries, decided in
    # common.smk): no rule asks for their run file; their analyses keep the restored JSONs
    # (the rule has no input for them), and the tables read their summaries.
    def summarised(kind, pattern):
        return lambda r: (kind, f"{FID}/" + pattern.format(**r)) in EXP_SUMMARISED

    ROT_SUMMARISED = summarised("rotate", ROT_PATTERN)
    CYC_SUMMARISED = summarised("cycle", CYC_PATTERN)
    SUMMARISED_FILES = ({u.h5 for u in EXP_PLAN.runs if (u.kind, u.key) in EXP_SUMMARISED}
                        | {u.h5 for p, u in EXP_PLAN.packings.items() if p in SUMMARISED_PACKINGS})

    def unless_summarised(pattern, is_summarised):
        """A per-run rule's input: the run file, or nothing for a summarised run."""
        return lambda w: [] if is_summarised(w) else pattern.format(**dict(w.items()))

    def recorded(files):
        """{file: its summary JSON} of the summarised ones among these run and packing files."""
        return {f: jm_summaries.file_of(f, WORK) for f in files if f in SUMMARISED_FILES}

    # One rotate and one cycle scene through `jamsim check` at load time.
    if jm_jamsim.built(JAMSIM):
        for _where, _scene in (("experiments.response", jm_exp.rotate_scene(config, ROT_RUNS[0])),
                               ("experiments.cycle", jm_exp.cycle_scene(config, CYC_RUNS[0]))):
            try:
                jm_jamsim.check(JAMSIM, _scene)
            except jm_jamsim.SceneError as e:
                raise WorkflowError(f"invalid config: {_where}: {e} (jamsim check)")

    # Scene files, the analyses of a finished run and the aggregation are cheap: they run
    # on the submitting host. The jamsim runs (rotate, cycle) are the cluster jobs.
    localrules:
        rotate_scene, response, rotate_settle, response_threshold, cycle_scene, cycle_analysis, cycle_fit_table,
        cycle_fit, force_network_tables, response_tables, response_figures, cycle_tables,
        cycle_figures, paper_comparison, force_network, fragility, cycles, experiments, hessian_tables,
        experiment_analyses,

    # --- rotate --------------------------------------------------------------------
    rule rotate_scene:
        output:
            f"{WORK}/scenes/{{fid}}/rotate/{ROT_PATTERN}/run.json",
        params:
            scene=scene_param(jm_exp.rotate_scene, jm_exp.ROTATE),
        log:
            f"{WORK}/logs/rotate_scene/{{fid}}/{ROT_PATTERN}.log",
        shell:
            "printf '%s\\n' {params.scene:q} > {output} 2> {log}"

    # One settle per state (docs/architecture.md, "One settle, many delta_sigma"): with a
    # settle that waits for the arrest test, `jamsim settle` runs it once for the state's
    # runs (which differ only in delta_sigma and period, both acting after it), and each
    # continues it with `run --settled`: the same run files, one settle's CPU instead of one
    # per run. Each run's cost file names the settle's (jammap.cost run --share), and the
    # tables split that CPU over the runs that share it (jammap.cost.with_shares). The settle
    # has a scene of its own (the state's, at the paths' delta_sigma and the config's period:
    # jm_exp.settle_state), so that adding a delta_sigma or a period changes neither the
    # settle's inputs nor any run's command.
    SHARED_SETTLE = jm_exp.shares_settle(RESP)
    SETTLED = f"{WORK}/settled/{{fid}}/{jm_exp.THRESHOLD_LEVELS}.h5"
    SETTLED_COST = f"{WORK}/cost/settled/{{fid}}/{jm_exp.THRESHOLD_LEVELS}.json"

    def _state_of(w):
        return {k: w[k] for k in jm_exp.THRESHOLD}

    if SHARED_SETTLE:
        rule rotate_settled_scene:
            output:
                f"{WORK}/scenes/{{fid}}/settled/{jm_exp.THRESHOLD_LEVELS}/run.json",
            params:
                scene=lambda w: scene_text(jm_exp.settle_scene(config, _state_of(w))),
            log:
                f"{WORK}/logs/rotate_settled_scene/{{fid}}/{jm_exp.THRESHOLD_LEVELS}.log",
            shell:
                "printf '%s\\n' {params.scene:q} > {output} 2> {log}"

        localrules:
            rotate_settled_scene,

        rule rotate_settled:
            input:
                scene=rules.rotate_settled_scene.output[0],
                packing=PACKING,
            output:
                state=SETTLED,
                cost=SETTLED_COST,
            log:
                f"{WORK}/logs/rotate_settled/{{fid}}/{jm_exp.THRESHOLD_LEVELS}.log",
            benchmark:
                f"{WORK}/benchmarks/rotate_settled/{{fid}}/{jm_exp.THRESHOLD_LEVELS}.tsv"
            threads: 1
            resources:
                mem_mb=config["resources"]["mem_mb"],
                runtime=lambda w: run_minutes(1, float(RESP["t_settle"]) + jm_exp.settle_delay_max(RESP)),
            shell:
                "{COST} run {output.cost:q} -- {JAMSIM:q} settle {input.scene} --from {input.packing} -o {output.state} > {log} 2>&1"

    def _rotate_start(w):
        """What a rotate run starts from: its state's settled state (and that settle's cost), or its packing."""
        if SHARED_SETTLE:
            state = jm_exp.settle_state(RESP, w)
            return {"settled": SETTLED.format(fid=w.fid, **state), "settled_cost": SETTLED_COST.format(fid=w.fid, **state)}
        return {"packing": PACKING.format(**dict(w.items()))}

    ROTATE_COMMAND = (
        "{COST} run {output.cost:q} --share {input.settled_cost:q} -- {JAMSIM:q} run {input.scene} --settled {input.settled}"
        if SHARED_SETTLE else "{COST} run {output.cost:q} -- {JAMSIM:q} run {input.scene} --from {input.packing}")

    rule rotate:
        input:
            unpack(_rotate_start),
            scene=rules.rotate_scene.output[0],
        output:
            run=f"{WORK}/rotate/{{fid}}/{ROT_PATTERN}.h5",
            # jamsim's CPU seconds (jammap.cost: getrusage), at the path jammap.cost.file_of gives
            cost=f"{WORK}/cost/rotate/{{fid}}/{ROT_PATTERN}.json",
        log:
            f"{WORK}/logs/rotate/{{fid}}/{ROT_PATTERN}.log",
        benchmark:
            f"{WORK}/benchmarks/rotate/{{fid}}/{ROT_PATTERN}.tsv"
        threads: 1
        resources:
            mem_mb=config["resources"]["mem_mb"],
            runtime=lambda w: run_minutes(1, jm_exp.rotate_t_max(RESP, w.period) + jm_exp.settle_delay_max(RESP)),
        shell:
            ROTATE_COMMAND + " -o {output.run} > {log} 2>&1"

    rule response:
        input:
            unless_summarised(rules.rotate.output[0], ROT_SUMMARISED),
        output:
            f"{WORK}/response/{{fid}}/{ROT_PATTERN}.json",
        params:
            smooth=lambda w: canon(jm_exp.smooth_for(RESP, w.period)),
        log:
            f"{WORK}/logs/response/{{fid}}/{ROT_PATTERN}.log",
        shell:
            "{JAMANA:q} response {input} --smooth {params.smooth} -o {output} > {log} 2>&1"

    rule rotate_settle:
        # the run's settle under sigma alone (creep, slip, noise, its end): one small JSON per
        # run, so the tables read no run file for it
        input:
            unless_summarised(rules.rotate.output.run, ROT_SUMMARISED),
        output:
            f"{WORK}/settle/{{fid}}/{ROT_PATTERN}.json",
        params:
            t_settle=RESP["t_settle"],
            smooth=lambda w: jm_exp.smooth_for(RESP, w.period),
        log:
            f"{WORK}/logs/rotate_settle/{{fid}}/{ROT_PATTERN}.log",
        script:
            "../scripts/exp_rotate_settle.py"

    def _threshold_runs(w):
        """Every rotate run of the threshold state (phi, sigma, period, mu, seed), all delta_sigma
        but its control's; none when the state's runs are summarised (its JSON is kept)."""
        if f"{WORK}/response/{w.fid}/threshold/" + jm_exp.THRESHOLD_LEVELS.format(**w) + ".json" in EXP_SUMMARISED_THRESHOLDS:
            return []
        return rot_files("rotate", "h5", jm_exp.threshold_members(EXP, ROT_RUNS, _state_of(w)))

    rule response_threshold:
        # jamana response over several delta_sigma of one state: the delta_sigma_c bracket.
        input:
            _threshold_runs,
        output:
            f"{WORK}/response/{{fid}}/threshold/{jm_exp.THRESHOLD_LEVELS}.json",
        params:
            # as each run's own `response`: the filter scales with the state's period
            smooth=lambda w: canon(jm_exp.smooth_for(RESP, w.period)),
        log:
            f"{WORK}/logs/response_threshold/{{fid}}/{jm_exp.THRESHOLD_LEVELS}.log",
        shell:
            "{JAMANA:q} response {input} --smooth {params.smooth} -o {output} > {log} 2>&1"

    THRESHOLD_FILES = [rules.response_threshold.output[0].format(fid=FID, **t) for t in jm_exp.threshold_states(EXP, FIXED)]

    # --- cycle ---------------------------------------------------------------------
    rule cycle_scene:
        output:
            f"{WORK}/scenes/{{fid}}/cycle/{CYC_PATTERN}/run.json",
        params:
            scene=scene_param(jm_exp.cycle_scene, jm_exp.CYCLE),
        log:
            f"{WORK}/logs/cycle_scene/{{fid}}/{CYC_PATTERN}.log",
        shell:
            "printf '%s\\n' {params.scene:q} > {output} 2> {log}"

    rule cycle:
        input:
            scene=rules.cycle_scene.output[0],
            packing=PACKING,
        output:
            run=f"{WORK}/cycle/{{fid}}/{CYC_PATTERN}.h5",
            cost=f"{WORK}/cost/cycle/{{fid}}/{CYC_PATTERN}.json",
        log:
            f"{WORK}/logs/cycle/{{fid}}/{CYC_PATTERN}.log",
        benchmark:
            f"{WORK}/benchmarks/cycle/{{fid}}/{CYC_PATTERN}.tsv"
        threads: 1
        resources:
            mem_mb=config["resources"]["mem_mb"],
            runtime=lambda w: run_minutes(1, jm_exp.cycle_t_max(CYC, w.ramp)),
        shell:
            "{COST} run {output.cost:q} -- {JAMSIM:q} run {input.scene} --from {input.packing} -o {output.run} > {log} 2>&1"

    rule cycle_analysis:
        input:
            unless_summarised(rules.cycle.output[0], CYC_SUMMARISED),
        output:
            f"{WORK}/cycle_analysis/{{fid}}/{CYC_PATTERN}.json",
        log:
            f"{WORK}/logs/cycle_analysis/{{fid}}/{CYC_PATTERN}.log",
        shell:
            "{JAMANA:q} cycle {input} -o {output} > {log} 2>&1"

    rule cycle_fit_table:
        # jamana fit's table (phi, value, error, seed) of one sweep: one row per run.
        input:
            lambda w: cyc_files("cycle_analysis", "json", [r for r in CYC_RUNS if (r["sigma_m"], r["ramp"]) == (w.sigma_m, w.ramp)]),
        output:
            f"{WORK}/cycle_fit/sigma_m~{{sigma_m}}/ramp~{{ramp}}/{{law}}.csv",
        params:
            error_floor=CYC["strain_error"],
        log:
            f"{WORK}/logs/cycle_fit_table/sigma_m~{{sigma_m}}/ramp~{{ramp}}/{{law}}.log",
        script:
            "../scripts/cycle_fit_table.py"

    rule cycle_fit:
        # the same script as the phase sweep's fits: a failed fit is a recorded result
        input:
            rules.cycle_fit_table.output[0],
        output:
            f"{WORK}/cycle_fit/sigma_m~{{sigma_m}}/ramp~{{ramp}}/{{law}}.json",
        params:
            jamana=JAMANA,
            bootstrap=config["fit"]["bootstrap"],
            seed=config["fit"]["seed"],
        log:
            f"{WORK}/logs/cycle_fit/sigma_m~{{sigma_m}}/ramp~{{ramp}}/{{law}}.log",
        script:
            "../scripts/fit.py"

    # Two fits of each sweep (jamana fit, docs/analysis.md): in eps_r, and in log eps_r (the
    # paper's "straight line", its method unstated), so the comparison shows both.
    CYC_FIT_LAWS = ("residual_strain", "residual_strain_log")
    CYC_FIT_FILES = [f"{WORK}/cycle_fit/sigma_m~{sm}/ramp~{ramp}/{law}.json" for sm, ramp in CYC_FITS
                     for law in CYC_FIT_LAWS]

    # --- tables, figures, comparison ------------------------------------------------
    EXP_PARAMS = dict(
        jamsim=JAMSIM, jamana=JAMANA, repo=REPO, fidelity=FID, work=WORK,
        config=SHAPING,
    )
    EXP_T = f"{EXP_OUT}/tables"
    EXP_F = f"{EXP_OUT}/figures"

    rule force_network_tables:
        input:
            contacts=run_files("contacts", "json"),
            runs=present_runs("runs", "h5"),
            packings=[p for p, k in zip(PACKING_FILES, PACKING_KEYS) if k not in SUMMARISED_PACKINGS],
        output:
            csv=f"{EXP_T}/force_network.csv",
            md=f"{EXP_T}/force_network.md",
            png=f"{EXP_F}/force_network.png",
        params:
            **EXP_PARAMS,
            # every run and packing (the inputs: those with files), and the summaries of the rest
            runs=run_files("runs", "h5"),
            packings=PACKING_FILES,
            summaries=recorded(run_files("runs", "h5") + PACKING_FILES),
        log:
            f"{WORK}/logs/experiments/force_network.log",
        script:
            "../scripts/exp_force_network.py"

    rule response_tables:
        input:
            response=rot_files("response", "json"),
            settle=rot_files("settle", "json"),
            runs=rot_files("rotate", "h5", [r for r in ROT_RUNS if not ROT_SUMMARISED(r)]),
            threshold=THRESHOLD_FILES,
            packings=exp_packings(ROT_RUNS, present=True),
        output:
            runs_csv=f"{EXP_T}/response_runs.csv",
            runs_md=f"{EXP_T}/response_runs.md",
            summary_csv=f"{EXP_T}/response_summary.csv",
            summary_md=f"{EXP_T}/response_summary.md",
        params:
            **EXP_PARAMS,
            runs=rot_files("rotate", "h5"),
            packings=exp_packings(ROT_RUNS),
            summaries=recorded(rot_files("rotate", "h5") + exp_packings(ROT_RUNS)),
            response=RESP,
        log:
            f"{WORK}/logs/experiments/response_tables.log",
        script:
            "../scripts/exp_response_tables.py"

    rule response_figures:
        input:
            runs=rules.response_tables.output.runs_csv,
            summary=rules.response_tables.output.summary_csv,
            response=rot_files("response", "json"),
        output:
            paths=f"{EXP_F}/response_paths.png",
            xi=f"{EXP_F}/response_anisotropy.png",
            spiral=f"{EXP_F}/response_open.png",
            modulus=f"{EXP_F}/response_modulus.png",
        params:
            response=RESP,
        log:
            f"{WORK}/logs/experiments/response_figures.log",
        script:
            "../scripts/plot_response.py"

    rule cycle_tables:
        input:
            cycle=cyc_files("cycle_analysis", "json"),
            runs=cyc_files("cycle", "h5", [r for r in CYC_RUNS if not CYC_SUMMARISED(r)]),
            fits=CYC_FIT_FILES,
            packings=exp_packings(CYC_RUNS, present=True),
        output:
            runs_csv=f"{EXP_T}/cycle_runs.csv",
            runs_md=f"{EXP_T}/cycle_runs.md",
            summary_csv=f"{EXP_T}/cycle_summary.csv",
            summary_md=f"{EXP_T}/cycle_summary.md",
        params:
            **EXP_PARAMS,
            runs=cyc_files("cycle", "h5"),
            packings=exp_packings(CYC_RUNS),
            summaries=recorded(cyc_files("cycle", "h5") + exp_packings(CYC_RUNS)),
            cycle=CYC,
        log:
            f"{WORK}/logs/experiments/cycle_tables.log",
        script:
            "../scripts/exp_cycle_tables.py"

    rule cycle_figures:
        input:
            runs=rules.cycle_tables.output.runs_csv,
            summary=rules.cycle_tables.output.summary_csv,
            cycle=cyc_files("cycle_analysis", "json"),
            fits=CYC_FIT_FILES,
        output:
            curves=f"{EXP_F}/cycle_curves.png",
            strain=f"{EXP_F}/residual_strain.png",
        params:
            cycle=CYC,
        log:
            f"{WORK}/logs/experiments/cycle_figures.log",
        script:
            "../scripts/plot_cycles.py"

    # --- Hessian (paper Sec. 3) ------------------------------------------------------
    HESS = EXP.get("hessian", {})
    HESS_RUNS = jm_exp.hessian_runs(EXP, ROT_RUNS)
    HESS_RULES = [canon(n) for n in HESS.get("rattler_min_contacts", [2, 3])]

    wildcard_constraints:
        rattler=r"[0-9]+",

    rule hessian:
        input:
            unless_summarised(f"{WORK}/rotate/{{fid}}/{ROT_PATTERN}.h5", ROT_SUMMARISED),
        output:
            f"{WORK}/hessian/{{fid}}/{ROT_PATTERN}/rattler~{{rattler}}.json",
        log:
            f"{WORK}/logs/hessian/{{fid}}/{ROT_PATTERN}/rattler~{{rattler}}.log",
        resources:
            runtime=30,
        shell:
            "{JAMANA:q} hessian {input} --coulomb both --rattler-min-contacts {wildcards.rattler}"
            " -o {output} > {log} 2>&1"

    rule hessian_tables:
        input:
            hessian=[f"{WORK}/hessian/{FID}/" + ROT_PATTERN.format(**r) + f"/rattler~{n}.json"
                     for r in HESS_RUNS for n in HESS_RULES],
            runs=rot_files("rotate", "h5", [r for r in HESS_RUNS if not ROT_SUMMARISED(r)]),
            packings=exp_packings(HESS_RUNS, present=True),
        output:
            csv=f"{EXP_T}/hessian.csv",
            md=f"{EXP_T}/hessian.md",
        params:
            **EXP_PARAMS,
            runs=rot_files("rotate", "h5", HESS_RUNS),
            packings=exp_packings(HESS_RUNS),
            summaries=recorded(rot_files("rotate", "h5", HESS_RUNS) + exp_packings(HESS_RUNS)),
        log:
            f"{WORK}/logs/experiments/hessian_tables.log",
        script:
            "../scripts/exp_hessian_table.py"

    rule paper_comparison:
        input:
            **({"hessian": f"{EXP_T}/hessian.csv"} if HESS_RUNS else {}),
            force=rules.force_network_tables.output.csv,
            response_runs=rules.response_tables.output.runs_csv,
            response=rules.response_tables.output.summary_csv,
            cycle_runs=rules.cycle_tables.output.runs_csv,
            cycle=rules.cycle_tables.output.summary_csv,
            **({"discussion": DISCUSSION} if DISCUSSION else {}),
        output:
            COMPARISON,
        params:
            **EXP_PARAMS,
            response=RESP,
            cycle=CYC,
            tables=EXP_T,
        log:
            f"{WORK}/logs/experiments/paper_comparison.log",
        script:
            "../scripts/paper_comparison.py"

    rule force_network:
        input:
            rules.force_network_tables.output,

    rule fragility:
        input:
            rules.response_tables.output,
            rules.response_figures.output,

    rule cycles:
        input:
            rules.cycle_tables.output,
            rules.cycle_figures.output,

    rule hessian_modes:
        input:
            rules.hessian_tables.output if HESS_RUNS else [],

    rule experiment_analyses:
        # the analyses of every run whose run file is here (jamana only): what a save needs
        # before the run files go (workflow/scripts/experiments_summaries.py save makes it)
        input:
            jm_expsum.present(config, WORK),

    rule experiments:
        input:
            rules.hessian_modes.input,
            rules.force_network.input,
            rules.fragility.input,
            rules.cycles.input,
            COMPARISON,
