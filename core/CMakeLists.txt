# core/: the Qt-free engine. One static library per layer so each test links the smallest
# target that holds its code. Dependencies point one way:
# experiment -> {control, rig} -> model -> sim; io -> experiment; session -> {io, experiment} (checked by ehss_check_layer).
function(ehss_core_library name dir)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  add_library(${name} STATIC ${_src})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ehss_warnings)
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# The one-way dependencies, enforced: a layer's sources may include only the layers it links
# (every library shares the include root core/, so the compiler alone would not notice).
function(ehss_check_layer dir)
  file(GLOB _files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.h ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  foreach(_f ${_files})
    file(STRINGS ${_f} _includes REGEX "^#include \"[a-z]+/")
    foreach(_line ${_includes})
      string(REGEX REPLACE "^#include \"([a-z]+)/.*" "\\1" _layer "${_line}")
      if(NOT _layer STREQUAL dir AND NOT _layer IN_LIST ARGN)
        message(FATAL_ERROR "${_f}: '${_line}': core/${dir} may include only ${ARGN}")
      endif()
    endforeach()
  endforeach()
endfunction()
ehss_check_layer(sim)
ehss_check_layer(model sim)
ehss_check_layer(control model sim)
ehss_check_layer(rig model sim)
ehss_check_layer(experiment control rig model sim)
ehss_check_layer(io experiment control rig model sim)
ehss_check_layer(session io experiment control rig model sim)
ehss_check_layer(calibrate io experiment control rig model sim)

configure_file(Version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/ehss/Version.h @ONLY)

ehss_core_library(ehss_sim sim)
target_include_directories(ehss_sim PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(ehss_sim PRIVATE SUNDIALS::cvodes SUNDIALS::nvecserial
                      SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)

ehss_core_library(ehss_model model)
target_link_libraries(ehss_model PUBLIC ehss_sim nlohmann_json::nlohmann_json)
# The shipped resource files the core reads as built-ins (model/EmbeddedFiles.h).
set(_embedded experiments/harmonic.json experiments/harmonic-alpha-0.7.json
    experiments/multistep.json experiments/alpha-study.json register-maps/virtual-rig.json)
set(_embedded_paths ${_embedded})
list(TRANSFORM _embedded_paths PREPEND ${EHSS_RESOURCE_DIR}/)
list(JOIN _embedded "|" _embedded_arg)
set(_embedded_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/EmbeddedFiles.cpp)
add_custom_command(OUTPUT ${_embedded_cpp}
  COMMAND ${CMAKE_COMMAND} -DROOT=${EHSS_RESOURCE_DIR} -DFILES=${_embedded_arg} -DOUT=${_embedded_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/EmbedFiles.cmake
  DEPENDS ${_embedded_paths} ${CMAKE_CURRENT_SOURCE_DIR}/EmbedFiles.cmake
  COMMENT "Embedding the built-in experiments and the default register map"
  VERBATIM)
target_sources(ehss_model PRIVATE ${_embedded_cpp})

ehss_core_library(ehss_control control)
target_link_libraries(ehss_control PUBLIC ehss_model)

ehss_core_library(ehss_rig rig)
target_link_libraries(ehss_rig PUBLIC ehss_model ehss_sim Threads::Threads PRIVATE PkgConfig::MODBUS)

ehss_core_library(ehss_experiment experiment)
target_link_libraries(ehss_experiment PUBLIC ehss_control ehss_rig ehss_model ehss_sim)

file(GLOB _io_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
add_library(ehss_core INTERFACE)
target_link_libraries(ehss_core INTERFACE ehss_experiment)
if(_io_src)
  ehss_core_library(ehss_io io)
  target_link_libraries(ehss_io PUBLIC ehss_experiment PRIVATE PkgConfig::MATIO ZLIB::ZLIB)
  target_link_libraries(ehss_core INTERFACE ehss_io)
endif()

# The run session (setup files, backend URL and factory, the lanes, recording, the result
# JSON) that ehss-cli, ehss-lab and later the Python package share.
ehss_core_library(ehss_session session)
target_link_libraries(ehss_session PUBLIC ehss_io ehss_experiment)
target_link_libraries(ehss_core INTERFACE ehss_session)

# Rig calibration: the plant parameters fitted to recordings (ehss-cli fit, the GUI's Calibrate
# dialog), NLopt's bounded derivative-free optimisers.
ehss_core_library(ehss_calibrate calibrate)
target_link_libraries(ehss_calibrate PUBLIC ehss_io ehss_experiment PRIVATE NLopt::nlopt Eigen3::Eigen)
target_link_libraries(ehss_core INTERFACE ehss_calibrate)
