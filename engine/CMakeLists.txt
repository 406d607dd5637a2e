# The git revision is baked into every run file (design.md: creator = jammap + sha),
# taken at every build (cmake/write_build_info.cmake).
set(JAMMAP_BUILD_INFO ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.h)
add_custom_target(jammap_build_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/src/build_info.h.in
          -DOUT=${JAMMAP_BUILD_INFO} -DPROJECT_VERSION=${PROJECT_VERSION}
          -P ${CMAKE_SOURCE_DIR}/cmake/write_build_info.cmake
  BYPRODUCTS ${JAMMAP_BUILD_INFO}
  COMMENT "build_info.h: the source revision"
  VERBATIM)

add_library(jammap_engine STATIC
  src/scene_json.cpp
  src/contact_law.cpp
  src/run_file.cpp
  src/plates.cpp
  src/neighbour_list.cpp
  src/system.cpp
  src/simulation.cpp
  src/prepare.cpp
  src/protocol.cpp
  src/commands.cpp
  src/checkpoint.cpp
  src/batch.cpp
)
add_dependencies(jammap_engine jammap_build_info)
target_include_directories(jammap_engine PUBLIC src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(jammap_engine SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(jammap_engine PUBLIC ${HDF5_C_LIBRARIES} nlohmann_json::nlohmann_json Threads::Threads
  OpenMP::OpenMP_CXX)
target_compile_definitions(jammap_engine PUBLIC ${HDF5_DEFINITIONS})
# Floating-point flags that change no result but let the contact arithmetic of the pair
# loop vectorise (pair_forces.h, compute_contacts): sqrt need not set errno (nothing
# reads it), and operations may be computed speculatively, as the Coulomb cap's selects
# need (no floating-point traps are enabled, and no exception flags are read).
# -ffp-contract=off: never fuse a multiply-add, which would change results at round-off
# (GCC fuses by default in C++ wherever the target has FMA: an AVX-512 clone of
# compute_contacts did; the AVX2 one has no FMA, and neither has baseline x86-64).
target_compile_options(jammap_engine PUBLIC -fno-math-errno -fno-trapping-math -ffp-contract=off)

add_executable(jamsim src/main.cpp)
target_link_libraries(jamsim PRIVATE jammap_engine)
