# Installing tumble and its Debian package (issue 49): the three programs, the Python module
# (analysis/CMakeLists.txt installs it into Debian's dist-packages), the cases and campaigns under
# share/tumble, and the man pages, generated here at build time: section 1 from each program's
# own --help and --version (Debian's help2man), section 5 (tumble-case) from the case-key table
# (tumble-sim --case-keys, the table docs/case-keys.md is). The version is the project's
# (CMakeLists.txt, project()), and the programs' --version prints the same.
#   cmake --build build --target package    ->  build/tumble_<version>_amd64.deb
# A package for any amd64 machine is built with -DTUMBLE_ISA=x86-64 (the default, auto, takes
# this machine's widest level, and the package says which in its description).
include(GNUInstallDirs)
# The package's maintainer (Debian's Maintainer field and changelog); the default's .invalid (RFC
# 2606) says plainly that it reaches no one: whoever ships a package names themselves.
set(TUMBLE_PACKAGE_MAINTAINER "the tumble developers <tumble@tumble.invalid>" CACHE STRING
    "the Debian package's maintainer, NAME <ADDRESS>")
find_program(TUMBLE_HELP2MAN help2man)
find_program(TUMBLE_GZIP gzip REQUIRED)
find_program(TUMBLE_PACKAGING_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)

set(man ${CMAKE_BINARY_DIR}/man)
set(pages)
if(TUMBLE_HELP2MAN AND TUMBLE_PACKAGING_PYTHON3)
  set(summary_tumble-sim "DEM of bead beds in a rotating, baffled, contact-heated drum")
  set(summary_tumble-analyze "segregation indices (MSI, TSI, TSI') and per-bead analyses of tumble logs")
  set(summary_tumble-render "headless images and movies of the drum's cross-section from a tumble log")
  foreach(program tumble-sim tumble-analyze tumble-render)
    add_custom_command(OUTPUT ${man}/${program}.1
      COMMAND ${CMAKE_COMMAND} -E make_directory ${man}
      COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY ${TUMBLE_HELP2MAN} --no-info --section 1
              --name "${summary_${program}}" --output ${man}/${program}.1 $<TARGET_FILE:${program}>
      DEPENDS ${program} VERBATIM)
    list(APPEND pages ${man}/${program}.1)
  endforeach()
  add_custom_command(OUTPUT ${man}/tumble-case.5
    COMMAND ${CMAKE_COMMAND} -E make_directory ${man}
    COMMAND sh -c "$<TARGET_FILE:tumble-sim> --case-keys | ${TUMBLE_PACKAGING_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/case_keys_man.py ${PROJECT_VERSION} > ${man}/tumble-case.5.tmp && mv ${man}/tumble-case.5.tmp ${man}/tumble-case.5"
    DEPENDS tumble-sim ${CMAKE_CURRENT_SOURCE_DIR}/case_keys_man.py VERBATIM)
  list(APPEND pages ${man}/tumble-case.5)
  set(compressed)
  foreach(page ${pages})
    add_custom_command(OUTPUT ${page}.gz COMMAND ${TUMBLE_GZIP} -9 -n -c ${page} > ${page}.gz DEPENDS ${page})
    list(APPEND compressed ${page}.gz)
  endforeach()
  add_custom_target(tumble_man_pages ALL DEPENDS ${compressed})
  install(FILES ${man}/tumble-sim.1.gz ${man}/tumble-analyze.1.gz ${man}/tumble-render.1.gz
          DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  install(FILES ${man}/tumble-case.5.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man5)
else()
  message(STATUS "tumble: no man pages (needs help2man: scripts/setup.sh installs it)")
endif()

install(TARGETS tumble-sim tumble-analyze tumble-render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/cases/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tumble/cases)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})
# Debian wants a changelog in every package: the project's one line per version.
configure_file(changelog.in ${CMAKE_BINARY_DIR}/packaging/changelog @ONLY)
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/packaging/changelog.gz
  COMMAND ${TUMBLE_GZIP} -9 -n -c ${CMAKE_BINARY_DIR}/packaging/changelog > ${CMAKE_BINARY_DIR}/packaging/changelog.gz
  DEPENDS ${CMAKE_BINARY_DIR}/packaging/changelog)
add_custom_target(tumble_changelog ALL DEPENDS ${CMAKE_BINARY_DIR}/packaging/changelog.gz)
install(FILES ${CMAKE_BINARY_DIR}/packaging/changelog.gz DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME tumble)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "${TUMBLE_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "DEM of bead beds in a rotating, contact-heated drum, and their segregation")
set(CPACK_PACKAGE_DESCRIPTION "tumble simulates milli-beads in a rotating, baffled slice drum heated
through its wall (Hertz-Mindlin contacts, rolling friction, bead-bead and
bead-wall heat conduction) into compact HDF5 logs, computes the mechanical
and thermal segregation indices (MSI, TSI, TSI') from them over any grid
and populations, and draws the drum's cross-section headless.
Programs: tumble-sim, tumble-analyze, tumble-render; Python module: tumble.
The core is compiled for ${TUMBLE_CORE_ISA}.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-numpy")
set(CPACK_STRIP_FILES ON)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
include(CPack)
