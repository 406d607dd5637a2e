# Benchmarks print their figures; they are never timed tests.
add_executable(bench_contact_laws contact_laws.cpp)
target_link_libraries(bench_contact_laws PRIVATE jammap_core)
add_executable(bench_thread_sync thread_sync.cpp)
target_link_libraries(bench_thread_sync PRIVATE jammap_core)
add_executable(bench_core_latency core_latency.cpp)
target_link_libraries(bench_core_latency PRIVATE Threads::Threads)
