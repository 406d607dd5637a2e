# Three targets, one per layer, so that the build holds the boundaries:
#   jammap_core  physics: scene structs, contact laws, the step, protocols, preparation.
#                Links neither HDF5 nor nlohmann-json, and its include path is
#                src/core only: an I/O include in physics does not compile.
#   jammap_io    run files (writer and the one reader), checkpoints, scene JSON,
#                the JSON of the engine's reports. The HDF5 helpers (src/hdf5) are
#                private to it.
#   jammap_cli   the jamsim subcommands (jamana does not link it) and the jamsim executable.

# The git revision is baked into every run file (design.md: creator = jammap + sha),
# taken at every build (cmake/write_build_info.cmake).
set(JAMMAP_BUILD_INFO ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.h)
add_custom_target(jammap_build_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/src/io/build_info.h.in
          -DOUT=${JAMMAP_BUILD_INFO} -DPROJECT_VERSION=${PROJECT_VERSION}
          -P ${CMAKE_SOURCE_DIR}/cmake/write_build_info.cmake
  BYPRODUCTS ${JAMMAP_BUILD_INFO}
  COMMENT "build_info.h: the source revision"
  VERBATIM)

add_library(jammap_core STATIC
  src/core/contact_law.cpp
  src/core/plates.cpp
  src/core/packing_plates.cpp
  src/core/neighbour_list.cpp
  src/core/system.cpp
  src/core/simulation.cpp
  src/core/observables.cpp
  src/core/prepare.cpp
  src/core/protocol.cpp
)
target_include_directories(jammap_core PUBLIC src/core)
# nlohmann-json is header-only and on the compiler's default include path, so the
# include path alone would not keep it out of physics: its include guards are defined
# for the core's own sources, and a core file that uses it does not compile.
target_compile_definitions(jammap_core PRIVATE INCLUDE_NLOHMANN_JSON_HPP_ INCLUDE_NLOHMANN_JSON_FWD_HPP_)
target_link_libraries(jammap_core PUBLIC Threads::Threads OpenMP::OpenMP_CXX)
# Floating-point flags that change no result but let the contact arithmetic of the pair
# loop vectorise (pair_forces.h, compute_contacts): sqrt need not set errno (nothing
# reads it), and operations may be computed speculatively, as the Coulomb cap's selects
# need (no floating-point traps are enabled, and no exception flags are read).
# -ffp-contract=off: never fuse a multiply-add, which would change results at round-off
# (GCC fuses by default in C++ wherever the target has FMA, as compute_contacts'
# AVX-512 clone's does; the AVX2 one has no FMA, and neither has baseline x86-64).
# PUBLIC: every target built on the core (io, cli, analysis) compiles with them, as
# before the split.
target_compile_options(jammap_core PUBLIC -fno-math-errno -fno-trapping-math -ffp-contract=off)

add_library(jammap_io STATIC
  src/io/scene_json.cpp
  src/io/report_json.cpp
  src/io/hdf5_file.cpp
  src/io/run_file.cpp
  src/io/run_file_reader.cpp
  src/io/checkpoint.cpp
  src/io/output_path.cpp
  src/io/overlap_check.cpp
)
add_dependencies(jammap_io jammap_build_info)
target_include_directories(jammap_io PUBLIC src/io PRIVATE src/hdf5 ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(jammap_io SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(jammap_io PUBLIC jammap_core ${HDF5_C_LIBRARIES} nlohmann_json::nlohmann_json)
target_compile_definitions(jammap_io PUBLIC ${HDF5_DEFINITIONS})

add_library(jammap_cli STATIC
  src/cli/commands.cpp
  src/cli/batch.cpp
  src/cli/interrupt.cpp
)
target_include_directories(jammap_cli PUBLIC src/cli)
target_link_libraries(jammap_cli PUBLIC jammap_io)

add_executable(jamsim src/cli/main.cpp)
target_link_libraries(jamsim PRIVATE jammap_cli)
