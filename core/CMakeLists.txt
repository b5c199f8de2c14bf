# core/: the Qt-free engine. One static library per layer so each test links the smallest
# target that holds its code. Dependencies point one way:
# experiment -> {control, rig} -> model -> sim; io -> experiment; session -> {io, experiment}.
function(ehss_core_library name dir)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  add_library(${name} STATIC ${_src})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ehss_warnings)
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

configure_file(Version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/ehss/Version.h @ONLY)

ehss_core_library(ehss_sim sim)
target_include_directories(ehss_sim PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(ehss_sim PRIVATE SUNDIALS::cvodes SUNDIALS::nvecserial
                      SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)

ehss_core_library(ehss_model model)
target_link_libraries(ehss_model PUBLIC ehss_sim nlohmann_json::nlohmann_json)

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
  target_link_libraries(ehss_io PUBLIC ehss_experiment PRIVATE PkgConfig::MATIO)
  target_link_libraries(ehss_core INTERFACE ehss_io)
endif()

# The run session (setup files, backend URL and factory, the lanes, recording, the result
# JSON) that ehss-cli, ehss-lab and later the Python package share.
ehss_core_library(ehss_session session)
target_link_libraries(ehss_session PUBLIC ehss_io ehss_experiment)
target_link_libraries(ehss_core INTERFACE ehss_session)
