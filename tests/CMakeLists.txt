find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(tumble_test_main STATIC support/catch_main.cpp)
target_link_libraries(tumble_test_main PUBLIC Catch2::Catch2 tumble_common)
target_include_directories(tumble_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(tumble_test_main PUBLIC
  TUMBLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TUMBLE_BIN_DIR="${CMAKE_BINARY_DIR}/bin")

# Tier 1: unit tests (fractions of a second each).
file(GLOB_RECURSE UNIT_SOURCES CONFIGURE_DEPENDS unit/*.cpp)
add_executable(tumble_unit_tests ${UNIT_SOURCES})
target_link_libraries(tumble_unit_tests PRIVATE tumble_test_main tumble_case tumble_log tumble_analysis tumble_scene tumble_plots tumble_warnings)
catch_discover_tests(tumble_unit_tests TEST_PREFIX "unit: ")
vtk_module_autoinit(TARGETS tumble_unit_tests MODULES ${VTK_LIBRARIES})

# Tier 4: fuzzing. The fuzz targets need clang's libFuzzer; they are built as a project of
# their own, and run for a bounded time (TUMBLE_FUZZ_SECONDS) as one CTest test.
find_program(TUMBLE_CLANGXX clang++)
find_program(TUMBLE_CLANG clang)
set(TUMBLE_FUZZ_SECONDS 45 CACHE STRING "seconds of fuzzing in the test suite")
if(TUMBLE_CLANGXX AND TUMBLE_CLANG)
  include(ExternalProject)
  ExternalProject_Add(tumble_fuzz
    SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/fuzz
    BINARY_DIR ${CMAKE_BINARY_DIR}/fuzz
    CMAKE_ARGS -G Ninja -DCMAKE_C_COMPILER=${TUMBLE_CLANG} -DCMAKE_CXX_COMPILER=${TUMBLE_CLANGXX}
               -DCMAKE_BUILD_TYPE=RelWithDebInfo
    BUILD_ALWAYS ON
    INSTALL_COMMAND "")
  add_test(NAME "fuzz: log reader and case loader" COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh
           ${CMAKE_BINARY_DIR}/fuzz ${TUMBLE_FUZZ_SECONDS})
else()
  message(WARNING "clang not found: the fuzz tests are not built")
endif()

# Tier 2: verification against analytic values (seconds each).
file(GLOB VERIFICATION_SOURCES CONFIGURE_DEPENDS verification/*.cpp)
add_executable(tumble_verification_tests ${VERIFICATION_SOURCES})
target_link_libraries(tumble_verification_tests PRIVATE tumble_test_main tumble_core tumble_warnings)
target_compile_options(tumble_verification_tests PRIVATE ${TUMBLE_CORE_FLAGS})
catch_discover_tests(tumble_verification_tests TEST_PREFIX "verification: ")

# Tier 3: end-to-end tests of the three programs.
file(GLOB E2E_SOURCES CONFIGURE_DEPENDS e2e/*.cpp)
add_executable(tumble_e2e_tests ${E2E_SOURCES})
target_link_libraries(tumble_e2e_tests PRIVATE tumble_test_main tumble_log tumble_case tumble_penetration tumble_warnings)
add_dependencies(tumble_e2e_tests tumble-sim tumble-analyze tumble-render)
catch_discover_tests(tumble_e2e_tests TEST_PREFIX "e2e: ")

# The .xmf sidecar read by the reference XDMF 3 library (Debian's libxdmf-dev, serial build; its
# headers need libxml2's). scripts/setup.sh installs it.
find_library(TUMBLE_XDMF_LIBRARY Xdmf PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/xdmf/serial NO_DEFAULT_PATH)
find_library(TUMBLE_XDMF_CORE_LIBRARY XdmfCore PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/xdmf/serial NO_DEFAULT_PATH)
find_path(TUMBLE_XDMF_INCLUDE_DIR XdmfReader.hpp)
find_path(TUMBLE_LIBXML2_INCLUDE_DIR libxml/tree.h PATH_SUFFIXES libxml2)
if(NOT TUMBLE_XDMF_LIBRARY OR NOT TUMBLE_XDMF_CORE_LIBRARY OR NOT TUMBLE_XDMF_INCLUDE_DIR OR NOT TUMBLE_LIBXML2_INCLUDE_DIR)
  message(FATAL_ERROR "libxdmf-dev (XDMF 3) is needed for the sidecar test: apt-get install libxdmf-dev (scripts/setup.sh does)")
endif()
add_executable(tumble_xdmf_tests xdmf/test_xdmf3_reads_sidecar.cpp)
target_include_directories(tumble_xdmf_tests PRIVATE ${TUMBLE_XDMF_INCLUDE_DIR} ${TUMBLE_LIBXML2_INCLUDE_DIR})
target_link_libraries(tumble_xdmf_tests PRIVATE tumble_test_main tumble_log ${TUMBLE_XDMF_LIBRARY} ${TUMBLE_XDMF_CORE_LIBRARY})
set_target_properties(tumble_xdmf_tests PROPERTIES BUILD_RPATH /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/xdmf/serial)
catch_discover_tests(tumble_xdmf_tests TEST_PREFIX "xdmf: ")

# The Python example (docs/python.md) with Debian's python3 (h5py and numpy from its packages;
# a python3 earlier in PATH, e.g. pyenv's, may lack them).
find_program(TUMBLE_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT TUMBLE_PYTHON3)
  message(FATAL_ERROR "/usr/bin/python3 is needed for the Python example's test (scripts/setup.sh installs python3-h5py)")
endif()
add_test(NAME "python: docs/examples/read_log.py matches tumble-analyze to 1e-6 K"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/run_read_log.sh ${CMAKE_BINARY_DIR}/bin ${TUMBLE_PYTHON3} ${PROJECT_SOURCE_DIR})
add_test(NAME "python: scripts/paper_claims.py gives the verdicts synthetic beds were built for"
         COMMAND ${TUMBLE_PYTHON3} -X dev ${CMAKE_CURRENT_SOURCE_DIR}/python/test_paper_claims.py)
# The Python module (analysis/python/, when built): its index tables against tumble-analyze's CSV
# bit for bit on a fresh run, the arrays, errors, a closed log, a growing log, the GIL (pytest).
if(TUMBLE_HAVE_PYTHON)
  add_test(NAME "python: the tumble module equals tumble-analyze bit for bit, with its arrays, errors, a growing log and the GIL"
           COMMAND ${TUMBLE_PYTHON3} -X dev -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_module.py)
  set_tests_properties("python: the tumble module equals tumble-analyze bit for bit, with its arrays, errors, a growing log and the GIL"
                       PROPERTIES ENVIRONMENT "TUMBLE_BIN=${CMAKE_BINARY_DIR}/bin;PYTHONPATH=${CMAKE_BINARY_DIR}/python")
endif()
add_test(NAME "python: scripts/penetration_model.py follows its equations and scalings"
         COMMAND ${TUMBLE_PYTHON3} -X dev ${CMAKE_CURRENT_SOURCE_DIR}/python/test_penetration_model.py)
add_test(NAME "python: scripts/ensemble_claims.py judges the ensemble by its stated rule"
         COMMAND ${TUMBLE_PYTHON3} -X dev ${CMAKE_CURRENT_SOURCE_DIR}/python/test_ensemble_claims.py)
add_test(NAME "python: scripts/reading_claims.py judges every reading over one span, as paper_claims.py does"
         COMMAND ${TUMBLE_PYTHON3} -X dev ${CMAKE_CURRENT_SOURCE_DIR}/python/test_reading_claims.py)
add_test(NAME "python: scripts/penetration_table.py tables tumble-analyze --penetration's numbers as they are"
         COMMAND ${TUMBLE_PYTHON3} -X dev ${CMAKE_CURRENT_SOURCE_DIR}/python/test_penetration_table.py)
add_test(NAME "python: scripts/reading_combinations.py estimates a combination of readings from its singles, judges it and checks it"
         COMMAND ${TUMBLE_PYTHON3} -X dev ${CMAKE_CURRENT_SOURCE_DIR}/python/test_reading_combinations.py)
add_test(NAME "python: scripts/results_page.py puts each analysis file's table on the results page, byte for byte"
         COMMAND ${TUMBLE_PYTHON3} -X dev ${CMAKE_CURRENT_SOURCE_DIR}/python/test_results_page.py)
add_test(NAME "python: scripts/ensemble_answer.py answers on made-up beds as they were built to, calling a difference beyond 2 SE"
         COMMAND ${TUMBLE_PYTHON3} -X dev ${CMAKE_CURRENT_SOURCE_DIR}/python/test_ensemble_answer.py)
add_test(NAME "python: scripts/sweep_figure.py's final indices, in its CSV and table, as made-up runs were built for"
         COMMAND ${TUMBLE_PYTHON3} -X dev ${CMAKE_CURRENT_SOURCE_DIR}/python/test_sweep_figure.py)
add_test(NAME "python: scripts/normalised_answer.py gives each normalisation's answer made-up beds were built for"
         COMMAND ${TUMBLE_PYTHON3} -X dev ${CMAKE_CURRENT_SOURCE_DIR}/python/test_normalised_answer.py)
add_test(NAME "python: scripts/counterfactual_effect.py gives the own-minus-counterfactual effect made-up tables were built for"
         COMMAND ${TUMBLE_PYTHON3} -X dev ${CMAKE_CURRENT_SOURCE_DIR}/python/test_counterfactual_effect.py)
add_test(NAME "python: scripts/claims_robustness.py finds where made-up beds' verdicts turn over each threshold"
         COMMAND ${TUMBLE_PYTHON3} -X dev ${CMAKE_CURRENT_SOURCE_DIR}/python/test_claims_robustness.py)
add_test(NAME "python: scripts/exposure_tables.py sums the walls' heat budget as made-up beds were built for"
         COMMAND ${TUMBLE_PYTHON3} -X dev ${CMAKE_CURRENT_SOURCE_DIR}/python/test_exposure_tables.py)

# scripts/campaign --status's pace of a running run, from its progress line and its checkpoints
# (well under 1 s).
add_test(NAME "python: campaign --status gives a running run's pace from its progress line and checkpoints, none for a stale one"
         COMMAND ${TUMBLE_PYTHON3} -X dev -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_campaign_status.py)

# The campaign scripts keep the programs' file rule (issue 45): outputs confined to the campaign's
# folders, no write through a planted link (as root), a running log's files never replaced, the
# plan bounded up front, any path carried to Snakemake. About 15 s.
add_test(NAME "python: the campaign scripts write only inside their folders, never through a link nor over a running log"
         COMMAND ${TUMBLE_PYTHON3} -X dev -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_campaign_files.py)
set_tests_properties("python: the campaign scripts write only inside their folders, never through a link nor over a running log"
                     PROPERTIES ENVIRONMENT "TUMBLE_BIN=${CMAKE_BINARY_DIR}/bin;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
                     PROCESSORS 2)

# No function of sim/, analysis/, render/ (C++) or scripts/ (Python) over 60 lines (style.md): the scanner checked on
# made-up sources of known lengths, then the tree.
add_test(NAME "style: no function outside tests runs over 60 lines, C++ or Python"
         COMMAND sh -c "${TUMBLE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/function_lengths.py --self-test && ${TUMBLE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/function_lengths.py ${PROJECT_SOURCE_DIR}")

# One name per quantity, with docs/notation.md the source: every code name it gives exists (the
# checker's self-test first: it refuses each kind of missing name). And the changed C++ lines are
# as .clang-format lays them out (since .clang-format-base; skipped outside a git checkout).
add_test(NAME "style: every code name docs/notation.md gives exists in the code"
         COMMAND sh -c "${TUMBLE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/notation_names.py --self-test && ${TUMBLE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/notation_names.py ${PROJECT_SOURCE_DIR}")
add_test(NAME "style: the C++ lines changed since .clang-format-base are as .clang-format lays them out"
         COMMAND sh -c "${CMAKE_CURRENT_SOURCE_DIR}/scripts/format_check.sh --self-test && ${CMAKE_CURRENT_SOURCE_DIR}/scripts/format_check.sh ${PROJECT_SOURCE_DIR}")
set_tests_properties("style: the C++ lines changed since .clang-format-base are as .clang-format lays them out" PROPERTIES SKIP_RETURN_CODE 77)

# The case keys are declared once (sim/case/case_keys.h): no other file where the case is read
# writes a key's name (the checker's self-test first), and docs/case-keys.md is the table as
# tumble-sim --case-keys prints it.
add_test(NAME "style: a case key's name is written in its record alone"
         COMMAND sh -c "${TUMBLE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/case_keys_once.py --self-test && ${TUMBLE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/case_keys_once.py ${PROJECT_SOURCE_DIR}")
add_test(NAME "docs: docs/case-keys.md is the key table as tumble-sim --case-keys prints it"
         COMMAND sh -c "$<TARGET_FILE:tumble-sim> --case-keys | diff -u ${PROJECT_SOURCE_DIR}/docs/case-keys.md - && echo 'docs/case-keys.md: current'")

# The documentation site: docs/ and the README built by mkdocs with warnings as errors
# (scripts/site), then every page opened in headless Chromium: every image loads, nothing on the
# console, no link or resource to a file the site lacks, nothing fetched from outside (the
# checker's self-test first, on a site broken on each count).
add_test(NAME "docs: the site builds with no warning and every page loads in headless Chromium, images and links whole"
         COMMAND sh -c "${TUMBLE_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/site --out ${CMAKE_BINARY_DIR}/site && ${TUMBLE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/site_check.py --self-test && ${TUMBLE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/site_check.py ${CMAKE_BINARY_DIR}/site")
set_tests_properties("docs: the site builds with no warning and every page loads in headless Chromium, images and links whole"
                     PROPERTIES PROCESSORS 2)

# The notebook tutorial (docs/tutorials/first-run.ipynb) executed top to bottom by Debian's
# jupyter-nbconvert on this build's programs and module, its cells asserting what they show;
# committed without outputs.
add_test(NAME "docs: the tutorial notebook is committed without outputs and executes top to bottom"
         COMMAND sh -c "${TUMBLE_PYTHON3} -c \"import json,sys; nb=json.load(open(sys.argv[1])); bad=[i for i,c in enumerate(nb['cells']) if c.get('outputs') or c.get('execution_count')]; sys.exit('first-run.ipynb: cells %s hold outputs: commit it cleared' % bad if bad else 0)\" ${PROJECT_SOURCE_DIR}/docs/tutorials/first-run.ipynb && jupyter nbconvert --to notebook --execute --ExecutePreprocessor.timeout=600 --output-dir ${CMAKE_BINARY_DIR}/tutorial ${PROJECT_SOURCE_DIR}/docs/tutorials/first-run.ipynb")
set_tests_properties("docs: the tutorial notebook is committed without outputs and executes top to bottom"
                     PROPERTIES PROCESSORS 2 ENVIRONMENT
                     "PATH=${CMAKE_BINARY_DIR}/bin:$ENV{PATH};PYTHONPATH=${CMAKE_BINARY_DIR}/python;TUMBLE_CASES=${PROJECT_SOURCE_DIR}/cases;PYDEVD_DISABLE_FILE_VALIDATION=1")

# The Debian package (packaging/): built by CPack from this build, extracted into an empty root,
# and from there alone the programs' --version and --help, a 0.05 s demo run, an analysis, a
# render and `import tumble`; every man page renders and names every option --help prints;
# lintian reports no error.
add_test(NAME "package: the Debian package works from an empty root, its man pages name every option, lintian finds no error"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/package_check.sh ${CMAKE_BINARY_DIR})

# The campaigns on Snakemake (scripts/campaign, scripts/workflow/) on the built programs and the
# quick campaign's tiny beds: end to end through scripts/reproduce --quick (every analysis kind,
# then a rerun that does nothing, then a longer one that only resumes); killed mid-run and rerun
# (the unbroken run's frames, bit for bit); through a stand-in sbatch (threads, memory, ranks
# declared; mpirun -np 2); bad campaign files; a failing run; the ensembles' statistics and
# claims (issue 29). About 35, 25, 55, 7, 10 and 20 s.
# The quick campaign has a 2-rank run: OpenMPI's settings for root and two cores.
set(TUMBLE_CAMPAIGN_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
foreach(mode_title
    "quick|the quick campaign runs every analysis, reruns nothing, and extends only what grew"
    "kill|a campaign killed mid-run and rerun ends with the unbroken run's frames"
    "cluster|a campaign through a stand-in sbatch declares threads, memory and ranks"
    "bad|bad campaign files get one line each, before anything runs"
    "failing|a failing run names itself, stops what depends on it, and the rest goes on"
    "ensemble|the ensembles' statistics match the realizations and every reading's claims are judged; analyses first, extensions last, tables cut at until_s")
  string(REPLACE "|" ";" parts "${mode_title}")
  list(GET parts 0 mode)
  list(GET parts 1 title)
  add_test(NAME "campaign: ${title}"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/run_campaigns.sh ${mode} ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
  set_tests_properties("campaign: ${title}" PROPERTIES ENVIRONMENT "${TUMBLE_CAMPAIGN_ENV}" PROCESSORS 2)
endforeach()

# scripts/bench cannot rot either: every step in its smoke mode (tiny beds, seconds). It calls
# the build (a no-op here), hence the lock.
add_test(NAME "scripts: bench runs every step to its end (smoke mode, tiny beds)"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/run_bench_smoke.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties("scripts: bench runs every step to its end (smoke mode, tiny beds)" PROPERTIES RESOURCE_LOCK build_tree PROCESSORS 2)

# The layers are real: a target sees the headers of the libraries it links and no others. Two
# probes built on demand (serially: they share the build tree): one that includes a header of a
# library it does not link must fail to compile for want of it, its control must build.
add_executable(layer_probe_log_includes_case EXCLUDE_FROM_ALL layers/log_includes_case.cpp)
target_link_libraries(layer_probe_log_includes_case PRIVATE tumble_log)
add_executable(layer_probe_log_includes_log EXCLUDE_FROM_ALL layers/log_includes_log.cpp)
target_link_libraries(layer_probe_log_includes_log PRIVATE tumble_log)
add_test(NAME "layers: a target cannot include a header of a library it does not link"
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layer_probe_log_includes_case)
set_tests_properties("layers: a target cannot include a header of a library it does not link" PROPERTIES
                     PASS_REGULAR_EXPRESSION "case/case.h: No such file or directory" RESOURCE_LOCK build_tree)
add_test(NAME "layers: the control probe, including a header of a linked library, builds"
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layer_probe_log_includes_log)
set_tests_properties("layers: the control probe, including a header of a linked library, builds" PROPERTIES
                     RESOURCE_LOCK build_tree)

# The analysis and the renderer stand on the log: probes linked as tumble-analyze and tumble-render
# are (their CMakeLists.txt), each including a header of a layer they must not reach.
set(analysis_program_links tumble_report tumble_plots tumble_info tumble_penetration tumble_pipeline)
foreach(probe analysis_includes_case:tumble_analyze_links:case/case.h analysis_includes_contact:tumble_analyze_links:contact/contact_law.h
              render_includes_analysis:tumble_render_links:pipeline/analyze_logs.h)
  string(REPLACE ":" ";" parts ${probe})
  list(GET parts 0 name)
  list(GET parts 1 links)
  list(GET parts 2 header)
  add_executable(layer_probe_${name} EXCLUDE_FROM_ALL layers/${name}.cpp)
  if(links STREQUAL "tumble_analyze_links")
    target_link_libraries(layer_probe_${name} PRIVATE ${analysis_program_links})
  else()
    target_link_libraries(layer_probe_${name} PRIVATE tumble_scene tumble_selection)
  endif()
  add_test(NAME "layers: ${name} (${header}) does not compile" COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layer_probe_${name})
  set_tests_properties("layers: ${name} (${header}) does not compile" PROPERTIES
                       PASS_REGULAR_EXPRESSION "${header}: No such file or directory" RESOURCE_LOCK build_tree)
endforeach()
add_executable(layer_probe_analysis_includes_physics EXCLUDE_FROM_ALL layers/analysis_includes_physics.cpp)
target_link_libraries(layer_probe_analysis_includes_physics PRIVATE ${analysis_program_links})
add_test(NAME "layers: the analysis' control probe, including the lowest physics and the selection, builds"
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layer_probe_analysis_includes_physics)
set_tests_properties("layers: the analysis' control probe, including the lowest physics and the selection, builds" PROPERTIES
                     RESOURCE_LOCK build_tree)

# Benchmarks (scripts/bench), not tests.
add_executable(log_access_bench bench/log_access_bench.cpp)
target_link_libraries(log_access_bench PRIVATE tumble_log tumble_warnings)
add_executable(liggghts_inputs bench/liggghts_inputs.cpp)
target_link_libraries(liggghts_inputs PRIVATE tumble_log tumble_case tumble_warnings)
add_executable(big_bed_bench bench/big_bed_bench.cpp)
target_link_libraries(big_bed_bench PRIVATE tumble_core tumble_warnings)
target_compile_options(big_bed_bench PRIVATE ${TUMBLE_CORE_FLAGS})

# The MPI decomposition (sim/parallel), when it is built: the decomposed bed against the lone bed
# in one process per rank, under mpirun with 2 and 4 ranks (oversubscribed on 2 cores), and the
# programs under mpirun end to end (a 2-rank run against the lone run, kill and resume on 2
# ranks, another rank count). OMPI_ALLOW_RUN_AS_ROOT: CI machines run as root.
if(TUMBLE_HAVE_MPI)
  find_program(TUMBLE_MPIEXEC NAMES mpiexec mpirun REQUIRED)
  set(TUMBLE_MPI_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  add_executable(tumble_mpi_tests mpi/test_decomposition.cpp)
  target_include_directories(tumble_mpi_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(tumble_mpi_tests PRIVATE Catch2::Catch2 tumble_parallel tumble_warnings)
  target_compile_options(tumble_mpi_tests PRIVATE ${TUMBLE_CORE_FLAGS})
  foreach(ranks 2 4)
    add_test(NAME "mpi: the decomposed bed steps as the lone bed, ${ranks} ranks"
             COMMAND ${TUMBLE_MPIEXEC} -np ${ranks} $<TARGET_FILE:tumble_mpi_tests>)
    set_tests_properties("mpi: the decomposed bed steps as the lone bed, ${ranks} ranks" PROPERTIES
                         ENVIRONMENT "${TUMBLE_MPI_ENV}" PROCESSORS 2)
  endforeach()
  add_executable(tumble_mpi_e2e_tests mpi/test_mpi_e2e.cpp)
  target_link_libraries(tumble_mpi_e2e_tests PRIVATE tumble_test_main tumble_log tumble_warnings)
  target_compile_definitions(tumble_mpi_e2e_tests PRIVATE TUMBLE_MPIEXEC="${TUMBLE_MPIEXEC}")
  add_dependencies(tumble_mpi_e2e_tests tumble-sim)
  catch_discover_tests(tumble_mpi_e2e_tests TEST_PREFIX "mpi e2e: " PROPERTIES PROCESSORS 2) # (mpirun's settings: in the test)
endif()

# A sanitized build (scripts/test --sanitize): its Python module is instrumented, and an
# uninstrumented /usr/bin/python3 can load it only with the sanitizers' runtimes loaded first
# (ASan must come first; loaded later, its allocator and glibc's free each other's memory). So the
# tests that run Python (the module's, the scripts', the campaigns', whose analyses import it) get
# them preloaded; the others (Chromium among them, which a preloaded ASan takes down) do not.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=address")
  set(preload "")
  foreach(runtime libasan.so libubsan.so)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${runtime} OUTPUT_VARIABLE path OUTPUT_STRIP_TRAILING_WHITESPACE)
    string(APPEND preload " ${path}")
  endforeach()
  string(STRIP "${preload}" preload)
  get_property(all_tests DIRECTORY PROPERTY TESTS)
  foreach(t IN LISTS all_tests)
    if(t MATCHES "^(python|campaign):")
      set_property(TEST "${t}" APPEND PROPERTY ENVIRONMENT "LD_PRELOAD=${preload}")
    endif()
  endforeach()
endif()
