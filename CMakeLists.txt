cmake_minimum_required(VERSION 3.25)
# C is enabled as well as C++: Debian's VTK 9.1 CMake package references MPI::MPI_C (design.md).
project(tumble VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TUMBLE_BUILD_TESTS "Build the Catch2 test suite" ON)
option(TUMBLE_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Threads REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(VTK 9.1 REQUIRED COMPONENTS RenderingOpenGL2 RenderingCore IOImage RenderingAnnotation
             ChartsCore ViewsContext2D RenderingContextOpenGL2 RenderingFreeType InteractionStyle
             FiltersSources CommonCore CommonDataModel)
find_library(OSMESA_LIBRARY NAMES OSMesa REQUIRED)

# Warnings on for our own targets only.
add_library(tumble_warnings INTERFACE)
target_compile_options(tumble_warnings INTERFACE -Wall -Wextra -Wpedantic)

# The core's instruction set: TUMBLE_ISA=auto (the default) takes the widest x86-64 level the
# building machine runs: x86-64-v4 (AVX-512) where it has it, 1.1x faster in the flowing drum on a
# Zen 5 than x86-64-v3 (AVX2 + FMA), with the same frames bit for bit; else x86-64-v3; else the
# plain x86-64 baseline. Name a level to build for other machines than this one.
set(TUMBLE_ISA auto CACHE STRING "the core's x86-64 level: auto (this machine's widest), x86-64-v4, x86-64-v3 or x86-64")
set_property(CACHE TUMBLE_ISA PROPERTY STRINGS auto x86-64-v4 x86-64-v3 x86-64)
if(TUMBLE_ISA STREQUAL "auto")
  try_run(isa_run isa_built ${CMAKE_BINARY_DIR}/best_isa SOURCES ${CMAKE_SOURCE_DIR}/cmake/best_isa.cpp
          RUN_OUTPUT_VARIABLE TUMBLE_CORE_ISA)
  if(NOT isa_built OR NOT isa_run EQUAL 0 OR NOT TUMBLE_CORE_ISA MATCHES "^x86-64(-v[34])?$")
    set(TUMBLE_CORE_ISA x86-64-v3)
  endif()
elseif(TUMBLE_ISA MATCHES "^x86-64(-v[34])?$")
  set(TUMBLE_CORE_ISA ${TUMBLE_ISA})
else()
  message(FATAL_ERROR "TUMBLE_ISA=${TUMBLE_ISA}: expected auto, x86-64-v4, x86-64-v3 or x86-64")
endif()
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=${TUMBLE_CORE_ISA} compiler_has_isa)
if(NOT compiler_has_isa)
  message(FATAL_ERROR "TUMBLE_ISA: the compiler does not take -march=${TUMBLE_CORE_ISA} (GCC 11 or later does)")
endif()
message(STATUS "tumble: the core is compiled for ${TUMBLE_CORE_ISA} (TUMBLE_ISA=${TUMBLE_ISA})")

configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/generated/tumble/version.h @ONLY)
add_library(tumble_version INTERFACE)
target_include_directories(tumble_version INTERFACE ${CMAKE_BINARY_DIR}/generated)

# One library per sub-folder, each exporting only its own folder: build/include/<target>/<folder>
# is a link to the folder and the target's one include root, so that #include "log/log_reader.h"
# resolves in a target that links tumble_log (directly or through a library it links) and in no
# other (tests/layers/ checks it). Without SOURCES the library is header-only (INTERFACE).
function(tumble_folder_library target folder)
  cmake_parse_arguments(A "" "" "SOURCES;LINKS" ${ARGN})
  get_filename_component(name ${folder} NAME)
  set(root ${CMAKE_BINARY_DIR}/include/${target})
  file(MAKE_DIRECTORY ${root})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${folder} ${root}/${name} SYMBOLIC)
  if(A_SOURCES)
    add_library(${target} STATIC ${A_SOURCES})
    target_include_directories(${target} PUBLIC ${root})
    target_link_libraries(${target} PUBLIC ${A_LINKS} PRIVATE tumble_warnings)
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${root})
    target_link_libraries(${target} INTERFACE ${A_LINKS})
  endif()
endfunction()

# The core's flags, for what runs in the time step (and the tests that check it as it runs):
# the instruction set chosen above; -fno-math-errno lets sqrt stay inline;
# -fno-trapping-math and -fopenmp-simd (no OpenMP runtime, only its simd loops) let the batched
# contacts (contact/contact_batch.h) run as one vector loop, selects in place of branches.
set(TUMBLE_CORE_FLAGS -march=${TUMBLE_CORE_ISA} -fno-math-errno -fno-trapping-math -fopenmp-simd)

add_subdirectory(sim)
add_subdirectory(render)   # before analysis: its graphics library draws the plots too
add_subdirectory(analysis)
add_subdirectory(packaging) # install rules, man pages, the Debian package (cmake --build build --target package)

if(TUMBLE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
