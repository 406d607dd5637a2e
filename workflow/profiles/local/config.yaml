# snakemake --profile workflow/profiles/local : all jobs on this machine.
cores: all
printshellcmds: false
rerun-incomplete: true
keep-going: false
latency-wait: 5
show-failed-logs: true
