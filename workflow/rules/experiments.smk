# The paper's experiments (physics.md §6; docs/workflow.md, "The paper's experiments"):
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
    EXP_MU = canon(EXP["mu"])
    RESP = EXP["response"]
    CYC = EXP["cycle"]
    COMPARISON = EXP.get("comparison", f"{OUT}/paper-comparison.md")
    # the hand-written discussion is a committed file: a relative path is taken from the
    # repository root (like build_dir), so a run in another directory finds it
    DISCUSSION = EXP.get("discussion")
    if DISCUSSION and not os.path.isabs(DISCUSSION):
        DISCUSSION = os.path.join(REPO, DISCUSSION)
    # `jamana response --smooth T` filters the path with rows at constant stress beyond
    # both ends of the turns; without them the end points, which the gap test compares,
    # are estimated from one side and carry the plate's ringing (docs/analysis.md). T
    # scales with the period, so the rate check's longer period needs the longest hold.
    _smooth_longest = float(RESP["smooth"]) * max(1.0, float(RESP["rate_check"].get("period_factor", 2)))
    _hold_on = float(RESP["t_hold"]) - float(RESP["t_settle"]) - float(RESP["t_ramp"])
    for _key, _value in (("t_hold - t_settle - t_ramp", _hold_on), ("t_after", float(RESP["t_after"]))):
        if _value < _smooth_longest:
            raise WorkflowError(f"invalid config: experiments.response.{_key} = {_value:g}: expected >= "
                                f"{_smooth_longest:g} (smooth x the rate check's period_factor, tau: rows at constant "
                                "stress on both sides of the turns for jamana response --smooth)")
    ROT_PATTERN = "phi~{phi}/sigma~{sigma}/dsigma~{dsigma}/period~{period}/mu~{mu}/seed~{seed}"
    CYC_PATTERN = "phi~{phi}/sigma_m~{sigma_m}/ramp~{ramp}/mu~{mu}/seed~{seed}"

    wildcard_constraints:
        dsigma=NUM, period=NUM, sigma_m=NUM, ramp=NUM

    # --- the runs ------------------------------------------------------------------
    def _rotate_runs():
        """Every rotate run as a dict of canonical strings, each once, in a fixed order."""
        period0 = canon(RESP["period"])
        period2 = canon(float(RESP["period"]) * RESP["rate_check"].get("period_factor", 2))
        cases = [(phi, RESP["paths"]["delta_sigma"], period0) for phi in RESP["paths"]["phi"]]
        cases += [(phi, ds, period0) for phi in RESP["threshold"]["phi"] for ds in RESP["threshold"]["delta_sigma"]]
        cases += [(phi, RESP["open"]["delta_sigma"], period0) for phi in RESP["open"]["phi"]]
        for phi in RESP["rate_check"]["phi"]:
            cases += [(phi, RESP["rate_check"]["delta_sigma"], p) for p in (period0, period2)]
        out, seen = [], set()
        for phi, ds, period in cases:
            for seed in _seeds(RESP["seeds"]):
                key = (canon(phi), canon(RESP["sigma"]), canon(ds), period, EXP_MU, canon(seed))
                if key not in seen:
                    seen.add(key)
                    out.append(dict(zip(("phi", "sigma", "dsigma", "period", "mu", "seed"), key)))
        return out

    def _cycle_runs():
        ramp0 = canon(CYC["t_ramp"])
        ramp2 = canon(float(CYC["t_ramp"]) * CYC["rate_check"].get("factor", 2))
        cases = [(phi, sw["sigma_max"], ramp0) for sw in CYC["sweeps"] for phi in sw["phi"]]
        for phi in CYC["rate_check"]["phi"]:
            cases += [(phi, CYC["rate_check"]["sigma_max"], r) for r in (ramp0, ramp2)]
        out, seen = [], set()
        for phi, sm, ramp in cases:
            for seed in _seeds(CYC["seeds"]):
                key = (canon(phi), canon(sm), ramp, EXP_MU, canon(seed))
                if key not in seen:
                    seen.add(key)
                    out.append(dict(zip(("phi", "sigma_m", "ramp", "mu", "seed"), key)))
        return out

    ROT_RUNS = _rotate_runs()
    CYC_RUNS = _cycle_runs()
    # Cycle sweeps with their ramp: one residual-strain fit each (the rate check is a
    # second ramp of one sweep; it is fitted too when it has enough phi).
    CYC_FITS = sorted({(r["sigma_m"], r["ramp"]) for r in CYC_RUNS})

    def rot_files(kind, ext):
        return [f"{WORK}/{kind}/{FID}/" + ROT_PATTERN.format(**r) + f".{ext}" for r in ROT_RUNS]

    def cyc_files(kind, ext):
        return [f"{WORK}/{kind}/{FID}/" + CYC_PATTERN.format(**r) + f".{ext}" for r in CYC_RUNS]

    def exp_packings(runs):
        keys = sorted({(r["phi"], r["seed"]) for r in runs})
        return [f"{WORK}/packings/{FID}/phi~{phi}/seed~{seed}.h5" for phi, seed in keys]

    # --- scenes --------------------------------------------------------------------
    def rotate_scene(phi, sigma, dsigma, period, mu, seed):
        """run_scene() (fidelity, phi, seed, mu, the config's scene values) with the
        rotate protocol: sigma alone for t_settle, delta_sigma ramped in over t_ramp,
        theta turning from t_hold. The protocol and stop are the experiment's."""
        scene = run_scene(phi, sigma, mu, seed)
        scene["protocol"] = {"type": "rotate", "sigma": float(sigma), "delta_sigma": float(dsigma),
                             "t_settle": float(RESP["t_settle"]), "t_ramp": float(RESP["t_ramp"]),
                             "t_hold": float(RESP["t_hold"]), "period": float(period),
                             "turns": float(RESP["turns"])}
        scene["stop"] = {"t_max": float(RESP["t_hold"]) + float(RESP["turns"]) * float(period)
                         + float(RESP["t_after"])}
        return scene

    def cycle_scene(phi, sigma_m, ramp, mu, seed):
        """The stress cycle from sigma = 0 on the packing: up to sigma_m in `ramp` tau, down
        in `ramp` tau, then t_after at sigma = 0."""
        scene = run_scene(phi, 0, mu, seed)
        scene["protocol"] = {"type": "cycle", "sigma_max": float(sigma_m), "rate": float(sigma_m) / float(ramp)}
        scene["stop"] = {"t_max": 2 * float(ramp) + float(CYC["t_after"])}
        return scene

    def _check_experiment_scenes():
        """One rotate and one cycle scene through `jamsim check` at load time."""
        if not os.access(JAMSIM, os.X_OK):
            return
        for where, scene in (("experiments.response", rotate_scene(**ROT_RUNS[0])),
                             ("experiments.cycle", cycle_scene(**CYC_RUNS[0]))):
            p = subprocess.run([JAMSIM, "check", "/dev/stdin"], input=scene_text(scene), text=True,
                               capture_output=True)
            if p.returncode != 0:
                message = (p.stderr or p.stdout).strip().removeprefix("jamsim: ").removeprefix("/dev/stdin: ")
                raise WorkflowError(f"invalid config: {where}: {message} (jamsim check)")

    _check_experiment_scenes()

    def exp_minutes(t_max):
        if "runtime" in config["resources"]:
            return config["resources"]["runtime"]
        return int(3 * SECONDS_PER_TAU[FID] * t_max / 60) + 5

    # Scene files, the analyses of a finished run and the aggregation are cheap: they run
    # on the submitting host. The jamsim runs (rotate, cycle) are the cluster jobs.
    localrules:
        rotate_scene, response, response_threshold, cycle_scene, cycle_analysis, cycle_fit_table,
        cycle_fit, force_network_tables, response_tables, response_figures, cycle_tables,
        cycle_figures, paper_comparison, force_network, fragility, cycles, experiments, hessian_tables,

    # --- rotate --------------------------------------------------------------------
    rule rotate_scene:
        output:
            f"{WORK}/scenes/{{fid}}/rotate/{ROT_PATTERN}/run.json",
        params:
            scene=lambda w: (checked(w, "phi", "sigma", "dsigma", "period", "mu", "seed"),
                             scene_text(rotate_scene(w.phi, w.sigma, w.dsigma, w.period, w.mu, w.seed)))[1],
        log:
            f"{WORK}/logs/rotate_scene/{{fid}}/{ROT_PATTERN}.log",
        shell:
            "printf '%s\\n' {params.scene:q} > {output} 2> {log}"

    rule rotate:
        input:
            scene=rules.rotate_scene.output[0],
            packing=f"{WORK}/packings/{{fid}}/phi~{{phi}}/seed~{{seed}}.h5",
        output:
            f"{WORK}/rotate/{{fid}}/{ROT_PATTERN}.h5",
        log:
            f"{WORK}/logs/rotate/{{fid}}/{ROT_PATTERN}.log",
        benchmark:
            f"{WORK}/benchmarks/rotate/{{fid}}/{ROT_PATTERN}.tsv"
        threads: 1
        resources:
            mem_mb=config["resources"]["mem_mb"],
            runtime=lambda w: exp_minutes(RESP["t_hold"] + RESP["turns"] * float(w.period) + RESP["t_after"]),
        shell:
            "{JAMSIM:q} run {input.scene} --from {input.packing} -o {output} > {log} 2>&1"

    def smooth_for(period):
        """`--smooth` scales with the period: the filter then keeps each harmonic of theta by
        the same factor sinc^2(k pi T/period) at every period, so a rate check compares the
        same theta resolution (at a fixed T, doubling the period alone would raise max|xi|)."""
        return float(RESP["smooth"]) * float(period) / float(RESP["period"])

    rule response:
        input:
            rules.rotate.output[0],
        output:
            f"{WORK}/response/{{fid}}/{ROT_PATTERN}.json",
        params:
            smooth=lambda w: canon(smooth_for(w.period)),
        log:
            f"{WORK}/logs/response/{{fid}}/{ROT_PATTERN}.log",
        shell:
            "{JAMANA:q} response {input} --smooth {params.smooth} -o {output} > {log} 2>&1"

    def _threshold_runs(w):
        """Every rotate run of the threshold state (phi, sigma, period, seed), all delta_sigma."""
        return [f"{WORK}/rotate/{w.fid}/" + ROT_PATTERN.format(**r) + ".h5" for r in ROT_RUNS
                if (r["phi"], r["sigma"], r["period"], r["mu"], r["seed"]) ==
                (w.phi, w.sigma, w.period, w.mu, w.seed)]

    rule response_threshold:
        # jamana response over several delta_sigma of one state: the delta_sigma_c bracket.
        input:
            _threshold_runs,
        output:
            f"{WORK}/response/{{fid}}/threshold/phi~{{phi}}/sigma~{{sigma}}/period~{{period}}/mu~{{mu}}/seed~{{seed}}.json",
        params:
            smooth=RESP["smooth"],
        log:
            f"{WORK}/logs/response_threshold/{{fid}}/phi~{{phi}}/sigma~{{sigma}}/period~{{period}}/mu~{{mu}}/seed~{{seed}}.log",
        shell:
            "{JAMANA:q} response {input} --smooth {params.smooth} -o {output} > {log} 2>&1"

    THRESHOLD_FILES = [f"{WORK}/response/{FID}/threshold/phi~{canon(phi)}/"
                       f"sigma~{canon(RESP['sigma'])}/period~{canon(RESP['period'])}/mu~{EXP_MU}/seed~{canon(s)}.json"
                       for phi in RESP["threshold"]["phi"] for s in _seeds(RESP["seeds"])]

    # --- cycle ---------------------------------------------------------------------
    rule cycle_scene:
        output:
            f"{WORK}/scenes/{{fid}}/cycle/{CYC_PATTERN}/run.json",
        params:
            scene=lambda w: (checked(w, "phi", "sigma_m", "ramp", "mu", "seed"),
                             scene_text(cycle_scene(w.phi, w.sigma_m, w.ramp, w.mu, w.seed)))[1],
        log:
            f"{WORK}/logs/cycle_scene/{{fid}}/{CYC_PATTERN}.log",
        shell:
            "printf '%s\\n' {params.scene:q} > {output} 2> {log}"

    rule cycle:
        input:
            scene=rules.cycle_scene.output[0],
            packing=f"{WORK}/packings/{{fid}}/phi~{{phi}}/seed~{{seed}}.h5",
        output:
            f"{WORK}/cycle/{{fid}}/{CYC_PATTERN}.h5",
        log:
            f"{WORK}/logs/cycle/{{fid}}/{CYC_PATTERN}.log",
        benchmark:
            f"{WORK}/benchmarks/cycle/{{fid}}/{CYC_PATTERN}.tsv"
        threads: 1
        resources:
            mem_mb=config["resources"]["mem_mb"],
            runtime=lambda w: exp_minutes(2 * float(w.ramp) + CYC["t_after"]),
        shell:
            "{JAMSIM:q} run {input.scene} --from {input.packing} -o {output} > {log} 2>&1"

    rule cycle_analysis:
        input:
            rules.cycle.output[0],
        output:
            f"{WORK}/cycle_analysis/{{fid}}/{CYC_PATTERN}.json",
        log:
            f"{WORK}/logs/cycle_analysis/{{fid}}/{CYC_PATTERN}.log",
        shell:
            "{JAMANA:q} cycle {input} -o {output} > {log} 2>&1"

    rule cycle_fit_table:
        # jamana fit's table (phi, value, error, seed) of one sweep: one row per run.
        input:
            lambda w: [f"{WORK}/cycle_analysis/{FID}/" + CYC_PATTERN.format(**r) + ".json" for r in CYC_RUNS
                       if (r["sigma_m"], r["ramp"]) == (w.sigma_m, w.ramp)],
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

    CYC_FIT_FILES = [f"{WORK}/cycle_fit/sigma_m~{sm}/ramp~{ramp}/residual_strain.json" for sm, ramp in CYC_FITS]

    # --- tables, figures, comparison ------------------------------------------------
    EXP_PARAMS = dict(
        jamsim=JAMSIM, jamana=JAMANA, repo=REPO, fidelity=FID,
        config={k: v for k, v in config.items() if k not in ("results", "build_dir", "repro", "resources", "batch")},
    )
    EXP_T = f"{EXP_OUT}/tables"
    EXP_F = f"{EXP_OUT}/figures"

    rule force_network_tables:
        input:
            contacts=run_files("contacts", "json"),
            runs=run_files("runs", "h5"),
            packings=expand(f"{WORK}/packings/{FID}/phi~{{phi}}/seed~{{seed}}.h5", zip,
                            phi=PACKINGS.phi, seed=PACKINGS.seed),
        output:
            csv=f"{EXP_T}/force_network.csv",
            md=f"{EXP_T}/force_network.md",
            png=f"{EXP_F}/force_network.png",
        params:
            **EXP_PARAMS,
        log:
            f"{WORK}/logs/experiments/force_network.log",
        script:
            "../scripts/exp_force_network.py"

    rule response_tables:
        input:
            response=rot_files("response", "json"),
            runs=rot_files("rotate", "h5"),
            threshold=THRESHOLD_FILES,
            packings=exp_packings(ROT_RUNS),
        output:
            runs_csv=f"{EXP_T}/response_runs.csv",
            runs_md=f"{EXP_T}/response_runs.md",
            summary_csv=f"{EXP_T}/response_summary.csv",
            summary_md=f"{EXP_T}/response_summary.md",
        params:
            **EXP_PARAMS,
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
            runs=cyc_files("cycle", "h5"),
            fits=CYC_FIT_FILES,
            packings=exp_packings(CYC_RUNS),
        output:
            runs_csv=f"{EXP_T}/cycle_runs.csv",
            runs_md=f"{EXP_T}/cycle_runs.md",
            summary_csv=f"{EXP_T}/cycle_summary.csv",
            summary_md=f"{EXP_T}/cycle_summary.md",
        params:
            **EXP_PARAMS,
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
    HESS_RUNS = [r for r in ROT_RUNS if HESS and float(r["phi"]) in [float(p) for p in HESS["phi"]]
                 and r["dsigma"] == canon(RESP["paths"]["delta_sigma"]) and r["period"] == canon(RESP["period"])]
    HESS_RULES = [canon(n) for n in HESS.get("rattler_min_contacts", [2, 3])]

    wildcard_constraints:
        rattler=r"[0-9]+",

    rule hessian:
        input:
            f"{WORK}/rotate/{{fid}}/{ROT_PATTERN}.h5",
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
            runs=[f"{WORK}/rotate/{FID}/" + ROT_PATTERN.format(**r) + ".h5" for r in HESS_RUNS],
            packings=exp_packings(HESS_RUNS),
        output:
            csv=f"{EXP_T}/hessian.csv",
            md=f"{EXP_T}/hessian.md",
        params:
            **EXP_PARAMS,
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

    rule experiments:
        input:
            rules.hessian_modes.input,
            rules.force_network.input,
            rules.fragility.input,
            rules.cycles.input,
            COMPARISON,
