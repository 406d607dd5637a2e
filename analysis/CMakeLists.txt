find_package(GSL REQUIRED)

# Everything but main(), so that tests exercise the same code as the executable.
add_library(jammap_analysis STATIC
  src/hdf5_handle.cpp
  src/command_line.cpp
  src/repro.cpp
  src/repro_command.cpp
  src/run_data.cpp
  src/classify.cpp
  src/classify_command.cpp
  src/contacts.cpp
  src/contacts_command.cpp
  src/fit.cpp
  src/fit_command.cpp
  src/statistics.cpp
  src/phase.cpp
  src/phase_command.cpp
  src/response.cpp
  src/response_command.cpp
  src/cycle.cpp
  src/cycle_command.cpp
  src/early_stop_command.cpp
  src/collision.cpp
  src/collision_command.cpp
  src/force_balance.cpp
)
target_include_directories(jammap_analysis PUBLIC src)
target_link_libraries(jammap_analysis PUBLIC jammap_engine GSL::gsl)

add_executable(jamana src/main.cpp)
target_link_libraries(jamana PRIVATE jammap_analysis)
