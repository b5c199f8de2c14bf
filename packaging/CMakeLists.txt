# Desktop integration and the Debian package (CPack). Everything installed here is what a
# Linux user expects from a desktop application: launcher, AppStream metainfo, icons, man pages.
include(GNUInstallDirs)

install(FILES ehss-lab.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
# The release entry carries the project version (the one place it is set).
configure_file(io.github.ehsslab.ehss_lab.metainfo.xml.in
               ${CMAKE_CURRENT_BINARY_DIR}/io.github.ehsslab.ehss_lab.metainfo.xml @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/io.github.ehsslab.ehss_lab.metainfo.xml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
install(FILES ${EHSS_RESOURCE_DIR}/icons/ehss-lab.svg
        DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
foreach(size 48 64 128 256)
  install(FILES ${EHSS_RESOURCE_DIR}/icons/ehss-lab-${size}.png
          DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/${size}x${size}/apps
          RENAME ehss-lab.png)
endforeach()
install(DIRECTORY ${EHSS_RESOURCE_DIR}/experiments/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ehss-lab/experiments
        FILES_MATCHING PATTERN "*.json" PATTERN "*.csv")
if(EXISTS ${EHSS_RESOURCE_DIR}/register-maps)
  install(DIRECTORY ${EHSS_RESOURCE_DIR}/register-maps/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ehss-lab/register-maps)
endif()

# The Slurm array-job scripts of a study (README, Studies on a Slurm cluster): installed beside
# the experiments, so a cluster with the package installed on its nodes needs no source tree.
install(PROGRAMS slurm/submit-study.sh slurm/ehss-sweep.sbatch slurm/ehss-merge.sbatch
        DESTINATION ${CMAKE_INSTALL_DATADIR}/ehss-lab/slurm)

install(FILES copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})

# Man pages generated from each executable's --help (help2man), so they never drift.
find_program(HELP2MAN help2man)
if(HELP2MAN)
  set(_name_ehss-cli "headless simulator, studies and benchmarks of EHSS Lab")
  set(_name_ehss-lab "operator and student console of EHSS Lab")
  set(_name_ehss-virtual-rig "Modbus TCP virtual test rig for EHSS Lab")
  foreach(exe ehss-cli ehss-lab ehss-virtual-rig)
    if(TARGET ${exe})
      set(_page ${CMAKE_CURRENT_BINARY_DIR}/${exe}.1)
      set(_include_cmd "")
      set(_include_arg "")
      if(exe STREQUAL "ehss-cli")
        # ehss-cli's top-level --help lists the commands; their options go in as a section.
        set(_inc ${CMAKE_CURRENT_BINARY_DIR}/${exe}.h2m)
        set(_include_cmd COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${exe}>
                -DCOMMANDS=list,run,sweep,merge,replay,paper,bench -DOUT=${_inc}
                -P ${CMAKE_CURRENT_SOURCE_DIR}/man-include.cmake)
        set(_include_arg --include=${_inc})
      endif()
      add_custom_command(OUTPUT ${_page}.gz
        ${_include_cmd}
        COMMAND ${CMAKE_COMMAND} -E env QT_QPA_PLATFORM=offscreen
                ${HELP2MAN} --no-info --no-discard-stderr --version-string=${PROJECT_VERSION}
                "--name=${_name_${exe}}" ${_include_arg} --output=${_page} $<TARGET_FILE:${exe}>
        COMMAND gzip -9nf ${_page}
        DEPENDS ${exe} ${CMAKE_CURRENT_SOURCE_DIR}/man-include.cmake VERBATIM)
      add_custom_target(man-${exe} ALL DEPENDS ${_page}.gz)
      install(FILES ${_page}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
    endif()
  endforeach()
endif()

set(CPACK_PACKAGE_NAME ehss-lab)
set(CPACK_PACKAGE_VENDOR "EHSS Lab developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "EHSS Lab developers <ehss-lab@users.noreply.github.com>")
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # ehss-lab_<version>_amd64.deb
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)   # runtime dependencies computed by dpkg-shlibdeps
if(EHSS_PYTHON)
  # The Python package (python/CMakeLists.txt installs it into dist-packages): its module is
  # built for one CPython ABI and links no libpython, so shlibdeps cannot see the interpreter;
  # numpy is imported by the module's arrays. dpkg-shlibdeps adds the C++ libraries to these.
  math(EXPR _py_next "${Python3_VERSION_MINOR} + 1")
  set(CPACK_DEBIAN_PACKAGE_DEPENDS
      "python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}), python3 (<< ${Python3_VERSION_MAJOR}.${_py_next}), python3-numpy")
  # to_dataframe(), ehss.sweep(client=) on Dask, the example notebook's plots.
  set(CPACK_DEBIAN_PACKAGE_SUGGESTS "python3-pandas, python3-distributed, python3-matplotlib, ")
endif()
# The Slurm scripts (share/ehss-lab/slurm) submit with sbatch.
string(APPEND CPACK_DEBIAN_PACKAGE_SUGGESTS "slurm-client")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_PACKAGE_DESCRIPTION
    "Fixed-displacement, VSPC and load-sensing supplies compared live on one plant and reference, with adaptive backstepping sliding-mode, sliding-mode and PID position control, parameter sweeps, a Modbus TCP hardware backend, a virtual rig and a safety supervisor.")
set(CPACK_STRIP_FILES ON)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
include(CPack)
