find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB JAMMAP_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(unit_tests ${JAMMAP_UNIT_TESTS})
target_link_libraries(unit_tests PRIVATE jammap_cli GTest::gtest GTest::gtest_main)
target_compile_definitions(unit_tests PRIVATE JAMMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  JAMSIM_EXE="$<TARGET_FILE:jamsim>")
# build_info.h: the revision the run files record (test_run_file checks it).
target_include_directories(unit_tests PRIVATE ${CMAKE_BINARY_DIR}/engine/generated)
add_dependencies(unit_tests jamsim)
gtest_discover_tests(unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/analysis/CMakeLists.txt)
  add_subdirectory(analysis)
endif()

# Stability and trust tests that drive the jamsim executable.
add_test(NAME stability.kill_and_resume
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stability/kill_and_resume.sh $<TARGET_FILE:jamsim>)
set_tests_properties(stability.kill_and_resume PROPERTIES LABELS stability)
# One settle, many delta_sigma and periods: `jamsim settle` + `run --settled` is bitwise the run on its own.
add_test(NAME stability.settle_and_branch
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stability/settle_and_branch.sh $<TARGET_FILE:jamsim>)
set_tests_properties(stability.settle_and_branch PROPERTIES LABELS stability TIMEOUT 300)
# The AVX-512, AVX2 and baseline clones of the pair kernel agree bitwise (qemu-user
# forces the AVX2 and the baseline ones); label trust, not stability: not run under the sanitizers.
add_test(NAME trust.vectorised_clones
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stability/vectorised_clones.sh $<TARGET_FILE:jamsim>)
set_tests_properties(trust.vectorised_clones PROPERTIES LABELS trust TIMEOUT 400 SKIP_RETURN_CODE 77)
# A full disk (issue 19): the write failure injected (any user), and a real one on a
# 1 MB tmpfs (root only; otherwise a SKIP).
add_test(NAME stability.disk_full
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stability/disk_full.sh $<TARGET_FILE:jamsim> inject)
add_test(NAME stability.disk_full_tmpfs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stability/disk_full.sh $<TARGET_FILE:jamsim> tmpfs)
add_test(NAME stability.signals
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stability/signals.sh $<TARGET_FILE:jamsim>)
add_test(NAME stability.byte_identical
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stability/byte_identical.sh $<TARGET_FILE:jamsim>)
set_tests_properties(stability.disk_full stability.disk_full_tmpfs stability.signals stability.byte_identical
  PROPERTIES LABELS stability TIMEOUT 900 SKIP_RETURN_CODE 77)

file(GLOB JAMMAP_STABILITY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stability/*.cpp)
add_executable(stability_tests ${JAMMAP_STABILITY_TESTS})
target_include_directories(stability_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
target_link_libraries(stability_tests PRIVATE jammap_cli GTest::gtest GTest::gtest_main)
target_compile_definitions(stability_tests PRIVATE JAMSIM_EXE="$<TARGET_FILE:jamsim>")
add_dependencies(stability_tests jamsim)
gtest_discover_tests(stability_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS stability)

# Validation against LAMMPS gran/hooke/history (tests/lammps, docs/validation.md).
add_test(NAME validation.lammps COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/lammps/compare_lammps.py --jamsim $<TARGET_FILE:jamsim>)
set_tests_properties(validation.lammps PROPERTIES TIMEOUT 170 SKIP_RETURN_CODE 77)
# A bidisperse slab (50:50 at ratio 1.4) against LAMMPS: per-grain forces and torques,
# radii and masses, positions after 200 steps (docs/validation.md). Skips only without lmp.
add_test(NAME validation.lammps_bidisperse
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/lammps/compare_bidisperse.py --jamsim $<TARGET_FILE:jamsim>)
set_tests_properties(validation.lammps_bidisperse PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)

# Workflow tests (tests/workflow, docs/workflow.md): the Snakemake sweep on config/test.yaml
# end to end, the paper grid's job count, and bad configs failing with the key's name.
add_test(NAME workflow.end_to_end
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/workflow/test_end_to_end.sh ${CMAKE_BINARY_DIR})
add_test(NAME workflow.paper_dryrun
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/workflow/test_paper_dryrun.sh ${CMAKE_BINARY_DIR})
add_test(NAME workflow.bad_config
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/workflow/test_bad_config.sh ${CMAKE_BINARY_DIR})
add_test(NAME workflow.map
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/workflow/test_map.sh ${CMAKE_BINARY_DIR})
set_tests_properties(workflow.map PROPERTIES LABELS workflow TIMEOUT 900)
# A mapping resumed on a fresh machine from its committed compact summaries alone
# (docs/workflow.md, "Resuming a mapping on another machine").
add_test(NAME workflow.map_resume
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/workflow/test_map_resume.sh ${CMAKE_BINARY_DIR})
set_tests_properties(workflow.map_resume PROPERTIES LABELS workflow TIMEOUT 900)
add_test(NAME workflow.dirty_refusal
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/workflow/test_dirty_refusal.sh ${CMAKE_BINARY_DIR})
set_tests_properties(workflow.dirty_refusal PROPERTIES LABELS workflow TIMEOUT 240 SKIP_RETURN_CODE 77)
add_test(NAME workflow.accuracy_lines
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/workflow/test_accuracy_lines.sh ${CMAKE_BINARY_DIR})
set_tests_properties(workflow.accuracy_lines PROPERTIES LABELS workflow TIMEOUT 900)
add_test(NAME workflow.accuracy_dryrun
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/workflow/test_accuracy_dryrun.sh ${CMAKE_BINARY_DIR})
# The workflow's Python package (workflow/scripts/jammap): unit tests, no simulation.
add_test(NAME workflow.package
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/workflow/test_jammap_package.py)
# A Python unittest script of tests/workflow/, labelled workflow, with its timeout (seconds)
# and any further test properties.
function(jammap_python_test name script timeout)
  add_test(NAME ${name} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/workflow/${script})
  set_tests_properties(${name} PROPERTIES LABELS workflow TIMEOUT ${timeout} ${ARGN})
endfunction()
# The paper-fidelity campaign's configs: stages share their runs, the budget counts them.
jammap_python_test(workflow.paper_campaign test_paper_campaign.py 120)
# The plates study's paper anchors: Fig. 2 brackets and container heights on a made-up mapping.
jammap_python_test(workflow.plates_table test_plates_table.py 120)
# The settle probe's table (issue 20, item 4) on a made-up run: windows, arrest test, start state.
jammap_python_test(workflow.settle_probe test_settle_probe.py 120)
# The comparison page's preparation check (Fig. 8's phi_j3 where the packings jam) on made-up sweeps.
jammap_python_test(workflow.paper_checks test_paper_checks.py 120)
# The driver that regenerates every published result from one clean commit (issue 17):
# --list names every stage, an unknown stage and a dirty tree are refused, every committed
# result's header belongs to a stage (tests/workflow/test_regenerate.py). No simulation.
jammap_python_test(workflow.regenerate_list test_regenerate.py 60)
# The figures quoted by results/README.md, results/plates/README.md and docs/accuracy.md are
# generated blocks that agree with the committed tables; a hand edit fails (issue 17,
# workflow/scripts/results_prose.py --check). No simulation.
jammap_python_test(workflow.results_prose test_results_prose.py 60)
# bench/vs_lammps.py writes bench/RESULTS.md only from a build of a clean tree (issue 17).
jammap_python_test(workflow.bench_dirty test_bench_dirty.py 60 SKIP_RETURN_CODE 77)
# A bidisperse size distribution as a config `scene:` value: dry run, generated scenes, a bad ratio.
add_test(NAME workflow.sizes_dryrun
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/workflow/test_sizes_dryrun.sh ${CMAKE_BINARY_DIR})
set_tests_properties(workflow.sizes_dryrun PROPERTIES LABELS workflow TIMEOUT 240)
# The paper's experiments: dry-run job counts of both experiment configs, a bad key, and a
# tiny config end to end (tests/workflow/test_experiments.sh).
add_test(NAME workflow.experiments
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/workflow/test_experiments.sh ${CMAKE_BINARY_DIR})
set_tests_properties(workflow.end_to_end workflow.paper_dryrun workflow.bad_config workflow.accuracy_dryrun workflow.experiments
  workflow.package PROPERTIES LABELS workflow TIMEOUT 240)
set_tests_properties(workflow.experiments PROPERTIES TIMEOUT 600)
# The experiments resumed from their committed compact summaries alone (docs/workflow.md,
# "Resuming the experiments on another machine").
add_test(NAME workflow.experiments_resume
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/workflow/test_experiments_resume.sh ${CMAKE_BINARY_DIR})
set_tests_properties(workflow.experiments_resume PROPERTIES LABELS workflow TIMEOUT 600)
# ~30 Snakemake loads: minutes on a loaded machine
set_tests_properties(workflow.bad_config PROPERTIES TIMEOUT 600)

# The config schema's classify keys and bounds against jamana's one list of thresholds.
add_test(NAME workflow.classify_schema
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/workflow/test_classify_schema.py $<TARGET_FILE:jamana>
          ${CMAKE_SOURCE_DIR}/workflow/schemas/config.schema.yaml)
set_tests_properties(workflow.classify_schema PROPERTIES LABELS workflow)

# The SLURM path (docs/workflow.md, "A one-node SLURM cluster"): a one-node cluster on this
# machine runs config/test.yaml through workflow/profiles/slurm, and a job no node can run
# is refused or cancelled with a message. Skipped (77) without slurm-wlm/munge or root,
# except under CI=true, where that is a failure.
add_test(NAME workflow.slurm
  COMMAND bash ${CMAKE_SOURCE_DIR}/workflow/scripts/slurm_localhost.sh test ${CMAKE_BINARY_DIR})
set_tests_properties(workflow.slurm PROPERTIES LABELS workflow TIMEOUT 900 SKIP_RETURN_CODE 77)

# Fuzz test (tests/fuzz, docs/validation.md): mutated scenes for jamsim check/run, mutated
# run files and tables for jamana; no crash, sanitizer report or hang. Only in the
# sanitizer build, where a memory error is caught where it happens. CI's share: 2000
# scenes, 40 bounded runs, 250 run files x 9 commands, 100 tables (160 s with the script's
# defaults of 80 runs and 500 run files kept CI too close to its 30 minutes).
if(JAMMAP_SANITIZE)
  add_test(NAME fuzz.inputs
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_inputs.py --jamsim $<TARGET_FILE:jamsim>
            --jamana $<TARGET_FILE:jamana> --work ${CMAKE_CURRENT_BINARY_DIR}/fuzz --seed 1 --jobs 2
            --scenes 2000 --runs 40 --run-files 250 --tables 100)
  set_tests_properties(fuzz.inputs PROPERTIES LABELS fuzz TIMEOUT 600 PROCESSORS 2)
endif()

# LAMMPS' own unit test of gran/hooke/history (atomic-pair-gran_hooke_history.yaml's set-up,
# regenerated with lmp) run through jamsim as a scene: a box periodic in z, limit_damping,
# gamma_t = 25 and LAMMPS' first-contact rule (docs/validation.md). Skips only without lmp.
add_test(NAME validation.lammps_unit_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/lammps/lammps_unit_test.py --jamsim $<TARGET_FILE:jamsim>)
set_tests_properties(validation.lammps_unit_test PROPERTIES TIMEOUT 170 SKIP_RETURN_CODE 77)
