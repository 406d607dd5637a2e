# Stage 4: regime probabilities, Kaplan-Meier t_jam and transition lines over all runs.

rule phase_list:
    input:
        run_files("classify", "json"),
    output:
        f"{WORK}/phase/classified.txt",
    log:
        f"{WORK}/logs/phase_list.log",
    shell:
        "printf '%s\\n' {input} > {output} 2> {log}"


rule phase:
    input:
        lst=rules.phase_list.output[0],
        runs=run_files("classify", "json"),
    output:
        json=f"{WORK}/phase/phase.json",
    params:
        flags=flags("classify"),
    log:
        f"{WORK}/logs/phase.log",
    shell:
        "{JAMANA:q} phase --list {input.lst} {params.flags} -o {output.json} > {log} 2>&1"
