# Benchmarks print their figures; they are never timed tests.
add_executable(bench_contact_laws contact_laws.cpp)
target_link_libraries(bench_contact_laws PRIVATE jammap_core)
