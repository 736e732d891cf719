# The simulator's layers, one library per folder (tumble_folder_library, top CMakeLists.txt), lowest
# first. The core's compile flags (TUMBLE_CORE_FLAGS) are set in the top CMakeLists.txt.

# What every layer shares: the one-line error, named tables, Vec3, the programs' main(), the
# output rule, numbers, progress, color maps, and the core's thread team.
tumble_folder_library(tumble_common common SOURCES common/thread_team.cpp common/safe_files.cpp
                      LINKS Eigen3::Eigen Threads::Threads tumble_version CLI11::CLI11)
target_compile_options(tumble_common PRIVATE ${TUMBLE_CORE_FLAGS})

# The lowest physics (header-only): the selectable models with their name tables, the conductance
# laws as pure functions of resolved numbers, and the thermal model a case resolves to, which the
# log records and the analysis reads (no Case in it).
tumble_folder_library(tumble_physics physics LINKS tumble_common)

# The log library (with the checkpoint files and XDMF): the bottom beside common and physics,
# linked by sim/, analysis/ and render/.
tumble_folder_library(tumble_log log SOURCES log/h5_handle.cpp log/bead_series.cpp log/frame_chunks.cpp log/log_writer.cpp log/log_reader.cpp log/log_copy.cpp log/xdmf.cpp
                      log/checkpoint_file.cpp LINKS tumble_physics tumble_common ${HDF5_C_LIBRARIES})
target_include_directories(tumble_log PUBLIC ${HDF5_INCLUDE_DIRS})

# What a reader of a log selects (tumble-analyze and tumble-render alike): frames, populations
# by rule, quantities with units. Below both, so that neither program reaches into the other.
tumble_folder_library(tumble_selection selection SOURCES selection/common_parse.cpp selection/population_rules.cpp
                      LINKS tumble_log tumble_common)

# The case files: TOML to a validated Case, --check, derived values.
tumble_folder_library(tumble_case case SOURCES case/case_loader.cpp case/case_keys.cpp case/heat_variants.cpp case/toml_shape.cpp case/derived.cpp case/case_report.cpp
                      LINKS tumble_common tumble_log tomlplusplus::tomlplusplus)

# Header-only: the drum's walls, the contact laws and evaluator (neither reads the case).
tumble_folder_library(tumble_walls walls LINKS tumble_physics tumble_common)
tumble_folder_library(tumble_contact contact LINKS tumble_common tumble_physics tumble_walls)

# The one bead store (header-only): every per-bead array, registered once (state/bead_fields.h).
tumble_folder_library(tumble_state state LINKS tumble_physics tumble_common)

tumble_folder_library(tumble_neighbor neighbor SOURCES neighbor/neighbor_list.cpp LINKS tumble_common)
target_compile_options(tumble_neighbor PRIVATE ${TUMBLE_CORE_FLAGS})

# The DEM core: the state, the time step, insertion, the run driver, checkpoints.
tumble_folder_library(tumble_core core SOURCES core/pair_mixing.cpp core/run_parameters.cpp core/simulation.cpp core/bed_observables.cpp core/contact_loop.cpp core/insertion.cpp core/run.cpp core/run_outputs.cpp
                      core/resume.cpp core/checkpoint.cpp
                      LINKS tumble_case tumble_log tumble_state tumble_contact tumble_physics tumble_walls tumble_neighbor tumble_common)
target_compile_options(tumble_core PRIVATE ${TUMBLE_CORE_FLAGS})

add_executable(tumble-sim main.cpp)
target_link_libraries(tumble-sim PRIVATE tumble_core CLI11::CLI11 tumble_warnings)

# The MPI domain decomposition (sim/parallel): built when Debian's OpenMPI (libopenmpi-dev) is
# found, or on demand (-DTUMBLE_MPI=ON fails without it; OFF leaves it out). tumble-sim is then
# one program for both: on one rank it is the lone run, bit for bit.
set(TUMBLE_MPI AUTO CACHE STRING "the MPI build: AUTO (when MPI is found), ON or OFF")
if(NOT TUMBLE_MPI STREQUAL "OFF")
  if(TUMBLE_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS CXX)
  else()
    find_package(MPI QUIET COMPONENTS CXX)
  endif()
endif()
if(MPI_CXX_FOUND AND NOT TUMBLE_MPI STREQUAL "OFF")
  set(TUMBLE_HAVE_MPI ON CACHE INTERNAL "")
  tumble_folder_library(tumble_parallel parallel SOURCES parallel/bisection.cpp parallel/mpi_domain.cpp
                        LINKS tumble_core MPI::MPI_CXX)
  target_compile_options(tumble_parallel PRIVATE ${TUMBLE_CORE_FLAGS})
  target_link_libraries(tumble-sim PRIVATE tumble_parallel)
  target_compile_definitions(tumble-sim PRIVATE TUMBLE_MPI=1)
  message(STATUS "tumble: the MPI build is on (MPI ${MPI_CXX_VERSION})")
else()
  set(TUMBLE_HAVE_MPI OFF CACHE INTERNAL "")
  message(STATUS "tumble: the MPI build is off (TUMBLE_MPI=${TUMBLE_MPI}; Debian: apt-get install libopenmpi-dev)")
endif()
