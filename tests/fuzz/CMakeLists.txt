# The fuzz targets, built by clang with libFuzzer + AddressSanitizer as a project of their own
# (the main build uses g++); tests/CMakeLists.txt builds this as an external project.
cmake_minimum_required(VERSION 3.25)
project(tumble_fuzz C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(HDF5 REQUIRED COMPONENTS C)
set(SIM ${CMAKE_CURRENT_SOURCE_DIR}/../../sim)
add_library(log_fuzz_lib STATIC ${SIM}/common/safe_files.cpp ${SIM}/log/h5_handle.cpp ${SIM}/log/bead_series.cpp ${SIM}/log/frame_chunks.cpp ${SIM}/log/log_writer.cpp ${SIM}/log/log_reader.cpp ${SIM}/log/xdmf.cpp)
target_include_directories(log_fuzz_lib PUBLIC ${SIM} ${HDF5_INCLUDE_DIRS})
target_link_libraries(log_fuzz_lib PUBLIC ${HDF5_C_LIBRARIES})
target_compile_options(log_fuzz_lib PUBLIC -g -O1 -fsanitize=address,fuzzer-no-link)
target_link_options(log_fuzz_lib PUBLIC -fsanitize=address)

add_executable(fuzz_log_reader fuzz_log_reader.cpp)
target_link_libraries(fuzz_log_reader PRIVATE log_fuzz_lib)
target_link_options(fuzz_log_reader PRIVATE -fsanitize=fuzzer)

# The one header check every reader runs, against its invariant stated apart (and through a log).
add_executable(fuzz_log_header fuzz_log_header.cpp)
target_link_libraries(fuzz_log_header PRIVATE log_fuzz_lib)
target_link_options(fuzz_log_header PRIVATE -fsanitize=fuzzer)

add_executable(make_log_seeds make_log_seeds.cpp)
target_include_directories(make_log_seeds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(make_log_seeds PRIVATE log_fuzz_lib)

# The case loader (toml++ is header-only).
find_path(TOMLPP_INCLUDE toml++/toml.h REQUIRED)
find_path(EIGEN_INCLUDE Eigen/Core PATH_SUFFIXES eigen3 REQUIRED)
add_executable(fuzz_case_loader fuzz_case_loader.cpp ${SIM}/common/safe_files.cpp ${SIM}/case/case_loader.cpp ${SIM}/case/case_keys.cpp ${SIM}/case/heat_variants.cpp ${SIM}/case/toml_shape.cpp ${SIM}/case/derived.cpp ${SIM}/case/case_report.cpp)
target_include_directories(fuzz_case_loader PRIVATE ${SIM} ${TOMLPP_INCLUDE} ${EIGEN_INCLUDE})
target_compile_options(fuzz_case_loader PRIVATE -g -O1 -fsanitize=address,fuzzer-no-link)
target_link_options(fuzz_case_loader PRIVATE -fsanitize=address,fuzzer)
