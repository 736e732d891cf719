# The simulator's layers, one library per folder (tumble_folder_library, top CMakeLists.txt), lowest
# first. The core's compile flags (TUMBLE_CORE_FLAGS) are set in the top CMakeLists.txt.

# What every layer shares: the one-line error, named tables, Vec3, the programs' main(), the
# output rule, numbers, progress, colour maps, and the core's thread team.
tumble_folder_library(tumble_common common SOURCES common/thread_team.cpp
                      LINKS Eigen3::Eigen Threads::Threads tumble_version CLI11::CLI11)
target_compile_options(tumble_common PRIVATE ${TUMBLE_CORE_FLAGS})

# The log library (with the checkpoint files and XDMF): the bottom beside common, linked by sim/,
# analysis/ and render/.
tumble_folder_library(tumble_log log SOURCES log/h5_handle.cpp log/log_writer.cpp log/log_reader.cpp log/xdmf.cpp
                      log/checkpoint_file.cpp LINKS tumble_common ${HDF5_C_LIBRARIES})
target_include_directories(tumble_log PUBLIC ${HDF5_INCLUDE_DIRS})

# The case files: TOML to a validated Case, --check, derived values.
tumble_folder_library(tumble_case case SOURCES case/case_loader.cpp case/derived.cpp case/case_report.cpp
                      LINKS tumble_common tumble_log tomlplusplus::tomlplusplus)

# Header-only physics: conductance laws, the drum's walls, the contact laws and evaluator.
tumble_folder_library(tumble_heat heat LINKS tumble_case)
tumble_folder_library(tumble_walls walls LINKS tumble_case tumble_common)
tumble_folder_library(tumble_contact contact LINKS tumble_common tumble_heat tumble_walls)

tumble_folder_library(tumble_neighbor neighbor SOURCES neighbor/neighbor_list.cpp LINKS tumble_common)
target_compile_options(tumble_neighbor PRIVATE ${TUMBLE_CORE_FLAGS})

# The DEM core: the state, the time step, insertion, the run driver, checkpoints.
tumble_folder_library(tumble_core core SOURCES core/pair_tables.cpp core/simulation.cpp core/insertion.cpp core/run.cpp core/run_outputs.cpp
                      core/resume.cpp core/checkpoint.cpp
                      LINKS tumble_case tumble_log tumble_contact tumble_heat tumble_walls tumble_neighbor tumble_common)
target_compile_options(tumble_core PRIVATE ${TUMBLE_CORE_FLAGS})

add_executable(tumble-sim main.cpp)
target_link_libraries(tumble-sim PRIVATE tumble_core CLI11::CLI11 tumble_warnings)
