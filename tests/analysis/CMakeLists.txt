file(GLOB JAMANA_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(analysis_tests ${JAMANA_TESTS})
target_link_libraries(analysis_tests PRIVATE jammap_analysis GTest::gtest GTest::gtest_main)
target_compile_definitions(analysis_tests PRIVATE JAMMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  JAMANA_EXE="$<TARGET_FILE:jamana>" JAMSIM_EXE="$<TARGET_FILE:jamsim>")
add_dependencies(analysis_tests jamana jamsim)
gtest_discover_tests(analysis_tests DISCOVERY_TIMEOUT 60)

# jamana export read back by ASE's extended XYZ reader (not ours); skips without python3-ase.
add_test(NAME analysis.export_ase
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/export_ase.py --jamsim $<TARGET_FILE:jamsim>
          --jamana $<TARGET_FILE:jamana>)
set_tests_properties(analysis.export_ase PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
