find_package(GSL REQUIRED)

# Everything but main(), so that tests exercise the same code as the executable.
add_library(jammap_analysis STATIC
  src/hdf5_handle.cpp
  src/command_line.cpp
  src/repro.cpp
  src/repro_command.cpp
  src/stub_commands.cpp
)
target_include_directories(jammap_analysis PUBLIC src)
target_link_libraries(jammap_analysis PUBLIC jammap_engine GSL::gsl)

add_executable(jamana src/main.cpp)
target_link_libraries(jamana PRIVATE jammap_analysis)
