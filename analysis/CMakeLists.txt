find_package(GSL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Spectra (Lanczos on Eigen) is header-only: the system package, no download.
find_path(SPECTRA_INCLUDE_DIR Spectra/SymEigsShiftSolver.h REQUIRED)
add_library(spectra INTERFACE)
target_include_directories(spectra SYSTEM INTERFACE ${SPECTRA_INCLUDE_DIR})
target_link_libraries(spectra INTERFACE Eigen3::Eigen)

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
  src/censored_fit.cpp
  src/fit_command.cpp
  src/statistics.cpp
  src/line_posterior.cpp
  src/run_inputs.cpp
  src/proposal.cpp
  src/propose_command.cpp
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
  src/hessian.cpp
  src/hessian_command.cpp
)
target_include_directories(jammap_analysis PUBLIC src)
target_link_libraries(jammap_analysis PUBLIC jammap_engine GSL::gsl spectra)

add_executable(jamana src/main.cpp)
target_link_libraries(jamana PRIVATE jammap_analysis)
