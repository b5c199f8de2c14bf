# Rig tests (label rig): register maps and the safety supervisor without network; the Modbus
# path against ehss-virtual-rig, mbpoll, a pymodbus server and a junk server on 127.0.0.1 only.
ehss_add_test(NAME tst_register_map SOURCES tst_register_map.cpp LIBS ehss_session LABELS rig TIMEOUT 60)
ehss_add_test(NAME tst_supervisor SOURCES tst_supervisor.cpp LIBS ehss_experiment LABELS rig TIMEOUT 120)
ehss_add_test(NAME tst_modbus_interop SOURCES tst_modbus_interop.cpp RigTestSupport.h
              LIBS ehss_rig PkgConfig::MODBUS LABELS rig TIMEOUT 180)
add_dependencies(tst_modbus_interop ehss-virtual-rig)
ehss_add_test(NAME tst_modbus_rig SOURCES tst_modbus_rig.cpp RigTestSupport.h HardwareRunSupport.h
              LIBS ehss_session PkgConfig::MODBUS LABELS rig TIMEOUT 300)
add_dependencies(tst_modbus_rig ehss-virtual-rig ehss-cli)
ehss_add_test(NAME tst_rig_safety SOURCES tst_rig_safety.cpp RigTestSupport.h HardwareRunSupport.h
              LIBS ehss_session PkgConfig::MODBUS LABELS rig TIMEOUT 300)
add_dependencies(tst_rig_safety ehss-virtual-rig)
# Rig calibration against a known truth: two recordings over Modbus, then ehss-cli fit.
ehss_add_test(NAME tst_fit_rig SOURCES tst_fit_rig.cpp RigTestSupport.h
              LIBS nlohmann_json::nlohmann_json PkgConfig::MODBUS LABELS rig TIMEOUT 420)
add_dependencies(tst_fit_rig ehss-virtual-rig ehss-cli)
# Plant faults of the virtual rig (issue 12) seen over Modbus, one fault kind per case.
ehss_add_test(NAME tst_plant_faults SOURCES tst_plant_faults.cpp RigTestSupport.h
              LIBS ehss_rig PkgConfig::MODBUS LABELS rig TIMEOUT 120)
add_dependencies(tst_plant_faults ehss-virtual-rig)
# The virtual rig unlike the model (issue 20): each option changes the plant as its help says.
ehss_add_test(NAME tst_unlike_model SOURCES tst_unlike_model.cpp RigTestSupport.h
              LIBS ehss_rig PkgConfig::MODBUS LABELS rig TIMEOUT 180)
add_dependencies(tst_unlike_model ehss-virtual-rig)
# The shadow twin on the rig: 77 s of clean runs without alarm, each plant fault detected.
ehss_add_test(NAME tst_twin_rig SOURCES tst_twin_rig.cpp RigTestSupport.h
              LIBS nlohmann_json::nlohmann_json PkgConfig::MODBUS LABELS rig TIMEOUT 480)
add_dependencies(tst_twin_rig ehss-virtual-rig ehss-cli)
# A rig run whose recording fails (a file size limit): a trip naming the file and errno, or a warning.
ehss_add_test(NAME tst_record_failure SOURCES tst_record_failure.cpp RigTestSupport.h
              LIBS nlohmann_json::nlohmann_json PkgConfig::MODBUS LABELS rig TIMEOUT 240)
add_dependencies(tst_record_failure ehss-virtual-rig ehss-cli)
# Real-time runs against a real-time child process: not beside other CPU-heavy tests on 2 vCPUs.
set_tests_properties(tst_modbus_rig tst_rig_safety tst_fit_rig tst_plant_faults tst_twin_rig tst_unlike_model
                     tst_record_failure PROPERTIES RUN_SERIAL TRUE)
# The GUI on the hardware backend against ehss-virtual-rig (offscreen).
if(EHSS_BUILD_GUI)
  ehss_add_test(NAME tst_ui_rig SOURCES tst_ui_rig.cpp RigTestSupport.h
                LIBS ehss_ui PkgConfig::MODBUS LABELS rig GUI TIMEOUT 120)
  add_dependencies(tst_ui_rig ehss-virtual-rig)
  set_tests_properties(tst_ui_rig PROPERTIES RUN_SERIAL TRUE)
endif()
