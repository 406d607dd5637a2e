cmake_minimum_required(VERSION 3.25)
project(jammap VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(JAMMAP_WERROR "Treat warnings as errors" ON)
option(JAMMAP_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
# Opt-in: code for this machine's CPU only (AVX2/AVX-512). Binaries do not run on older
# CPUs. Multiply-adds are not fused, so results are bitwise those of the default build;
# adding -ffp-contract=fast (FMA) gains more, but changes results at round-off.
option(JAMMAP_NATIVE "Compile for the building machine's CPU (-march=native -ffp-contract=off)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(JAMMAP_WERROR)
  add_compile_options(-Werror)
endif()
if(JAMMAP_NATIVE)
  add_compile_options(-march=native -ffp-contract=off)
endif()
if(JAMMAP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(HDF5 REQUIRED COMPONENTS C)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

enable_testing()
add_subdirectory(engine)
if(EXISTS ${CMAKE_SOURCE_DIR}/analysis/CMakeLists.txt)
  add_subdirectory(analysis)
endif()
add_subdirectory(tests)
if(EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
