# Stage 3: per-run analysis with jamana (regime, t_jam, slip; contact network).

rule classify:
    input:
        run_file_unless_summarised,  # a summarised run keeps its JSON (common.smk)
    output:
        f"{WORK}/classify/{{fid}}/{RUN_PATTERN}.json",
    params:
        flags=flags("classify"),
    log:
        f"{WORK}/logs/classify/{{fid}}/{RUN_PATTERN}.log",
    group:
        "simulate"
    shell:
        "{JAMANA:q} classify {input} {params.flags} -o {output} > {log} 2>&1"


rule contacts:
    input:
        run_file_unless_summarised,  # a summarised run keeps its JSON (common.smk)
    output:
        f"{WORK}/contacts/{{fid}}/{RUN_PATTERN}.json",
    params:
        flags=flags("contacts"),
    log:
        f"{WORK}/logs/contacts/{{fid}}/{RUN_PATTERN}.log",
    group:
        "simulate"
    shell:
        "{JAMANA:q} contacts {input} {params.flags} -o {output} > {log} 2>&1"
