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

add_executable(jamsim src/main.cpp)
target_link_libraries(jamsim PRIVATE jammap_engine)
