add_executable(ehss-virtual-rig main.cpp VirtualRig.cpp PlantFaults.cpp UnlikeModel.cpp)
target_link_libraries(ehss-virtual-rig PRIVATE ehss_rig ehss_warnings PkgConfig::MODBUS Threads::Threads)
install(TARGETS ehss-virtual-rig RUNTIME DESTINATION bin)
