ehss_add_test(NAME tst_integrators SOURCES tst_integrators.cpp LIBS ehss_sim LABELS core)
ehss_add_test(NAME tst_parameters SOURCES tst_parameters.cpp LIBS ehss_model LABELS core)
ehss_add_test(NAME tst_plant SOURCES tst_plant.cpp LIBS ehss_rig LABELS core)
ehss_add_test(NAME tst_jacobian SOURCES tst_jacobian.cpp LIBS ehss_model LABELS core)
ehss_add_test(NAME tst_control SOURCES tst_control.cpp LIBS ehss_control LABELS core)
ehss_add_test(NAME tst_runner SOURCES tst_runner.cpp LIBS ehss_experiment LABELS core TIMEOUT 600)
ehss_add_test(NAME tst_run_phases SOURCES tst_run_phases.cpp LIBS ehss_session LABELS core TIMEOUT 600)
ehss_add_test(NAME tst_reference SOURCES tst_reference.cpp LIBS ehss_experiment LABELS core)
ehss_add_test(NAME tst_cli SOURCES tst_cli.cpp LIBS nlohmann_json::nlohmann_json LABELS core TIMEOUT 600)
target_compile_definitions(tst_cli PRIVATE EHSS_CLI_PATH="$<TARGET_FILE:ehss-cli>"
                           EHSS_VERSION_STRING="${PROJECT_VERSION}")
add_dependencies(tst_cli ehss-cli)
ehss_add_test(NAME tst_sample_ring SOURCES tst_sample_ring.cpp LIBS ehss_experiment LABELS core)
ehss_add_test(NAME tst_live_run SOURCES tst_live_run.cpp LIBS ehss_experiment LABELS core TIMEOUT 300)
ehss_add_test(NAME tst_physical_pump SOURCES tst_physical_pump.cpp LIBS ehss_rig LABELS core)
ehss_add_test(NAME tst_profile SOURCES tst_profile.cpp LIBS ehss_rig LABELS core)
ehss_add_test(NAME tst_sweep SOURCES tst_sweep.cpp LIBS ehss_experiment LABELS core)
ehss_add_test(NAME tst_io SOURCES tst_io.cpp LIBS ehss_io PkgConfig::MATIO LABELS core)
ehss_add_test(NAME tst_signals SOURCES tst_signals.cpp LIBS ehss_io LABELS core)
# The MAT writer keeps no state per chunk (long hardware runs) and reads back whole.
ehss_add_test(NAME tst_mat_writer SOURCES tst_mat_writer.cpp LIBS ehss_io LABELS core)
ehss_add_test(NAME tst_study_cli SOURCES tst_study_cli.cpp LIBS nlohmann_json::nlohmann_json LABELS core TIMEOUT 600)
target_compile_definitions(tst_study_cli PRIVATE EHSS_CLI_PATH="$<TARGET_FILE:ehss-cli>")
add_dependencies(tst_study_cli ehss-cli)
ehss_add_test(NAME tst_setupfile SOURCES tst_setupfile.cpp LIBS ehss_session LABELS core)
ehss_add_test(NAME tst_run_export SOURCES tst_run_export.cpp LIBS ehss_session LABELS core)
# The bounded sample store (long runs): window, min/max history, lockstep lanes.
ehss_add_test(NAME tst_sample_store SOURCES tst_sample_store.cpp LIBS ehss_session LABELS core)
ehss_add_test(NAME tst_session SOURCES tst_session.cpp LIBS ehss_session LABELS core TIMEOUT 300)
# The run state machine: every transition (and refusal), and a live session driving it.
ehss_add_test(NAME tst_run_state SOURCES tst_run_state.cpp LIBS ehss_session LABELS core TIMEOUT 120)
# Rig calibration: known truth on the simulated backend, jobs invariance, ehss-cli fit's bad input.
ehss_add_test(NAME tst_calibrate SOURCES tst_calibrate.cpp LIBS ehss_calibrate LABELS core TIMEOUT 300)
target_compile_definitions(tst_calibrate PRIVATE EHSS_CLI_PATH="$<TARGET_FILE:ehss-cli>")
add_dependencies(tst_calibrate ehss-cli)
# The shadow twin and its residual monitor beside a simulated rig: no residual for a perfect
# model, faults detected within 2 s and told apart.
ehss_add_test(NAME tst_twin SOURCES tst_twin.cpp LIBS ehss_io LABELS core TIMEOUT 120)
# The twin baseline: known answers on simulated recordings, ehss-cli twin-baseline end to end
# (record, baseline, a run with it raises no alarm) and its bad input.
ehss_add_test(NAME tst_twin_baseline SOURCES tst_twin_baseline.cpp LIBS ehss_calibrate LABELS core TIMEOUT 300)
target_compile_definitions(tst_twin_baseline PRIVATE EHSS_CLI_PATH="$<TARGET_FILE:ehss-cli>")
add_dependencies(tst_twin_baseline ehss-cli)
