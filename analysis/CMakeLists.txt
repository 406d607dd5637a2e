find_package(GSL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Spectra (Lanczos on Eigen) is header-only: the system package, no download.
find_path(SPECTRA_INCLUDE_DIR Spectra/SymEigsShiftSolver.h REQUIRED)
add_library(spectra INTERFACE)
target_include_directories(spectra SYSTEM INTERFACE ${SPECTRA_INCLUDE_DIR})
target_link_libraries(spectra INTERFACE Eigen3::Eigen)

# Everything but main(), so that tests exercise the same code as the executable. Every
# source file of src/ belongs to the library: a new command is a new *_command.cpp and a
# row in commands.h, with no edit here.
file(GLOB JAMMAP_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM JAMMAP_ANALYSIS_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)
add_library(jammap_analysis STATIC ${JAMMAP_ANALYSIS_SOURCES})
target_include_directories(jammap_analysis PUBLIC src)
target_link_libraries(jammap_analysis PUBLIC jammap_io GSL::gsl spectra)

add_executable(jamana src/main.cpp)
target_link_libraries(jamana PRIVATE jammap_analysis)
