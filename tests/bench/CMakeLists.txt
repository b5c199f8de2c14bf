# Benchmarks: executables, registered with CTest (label bench) only when they finish in < 60 s.
if(EHSS_BUILD_GUI)
  # GUI frame benchmark: 60 s at 10x + 10 s at 1x, about 17 s wall.
  add_executable(bench_gui_frames bench_gui_frames.cpp)
  target_link_libraries(bench_gui_frames PRIVATE ehss_ui Qt6::Test ehss_warnings)
  set_target_properties(bench_gui_frames PROPERTIES AUTOMOC ON)
  add_test(NAME bench_gui_frames COMMAND bench_gui_frames)
  set_tests_properties(bench_gui_frames PROPERTIES LABELS bench TIMEOUT 120
                       ENVIRONMENT "QT_QPA_PLATFORM=offscreen;XDG_RUNTIME_DIR=${EHSS_TEST_RUNTIME_DIR}")
  # Long-run memory: RSS every 30 min of an 8-hour run at maximum speed, redraw times at its
  # end (minutes of wall time; by hand, not registered):
  #   build/<dir>/tests/bench/bench_long_run [--duration 28800] [--every 1800]
  add_executable(bench_long_run bench_long_run.cpp)
  target_link_libraries(bench_long_run PRIVATE ehss_ui Qt6::Test ehss_warnings)
endif()

# MAT recording memory: chunk writes as a 1 kHz hardware run makes them (one per 50 ms
# flush), RSS and write time per simulated hour (by hand, not registered):
#   build/<dir>/tests/bench/bench_mat_recording [--hours 2]
add_executable(bench_mat_recording bench_mat_recording.cpp)
target_link_libraries(bench_mat_recording PRIVATE ehss_io ehss_warnings)

# Modbus loop benchmark against ehss-virtual-rig (60 s per loop by default; --duration S).
# Registered as a 2 s smoke run; the full run is by hand:
#   build/<dir>/tests/bench/bench_modbus_latency --duration 60
add_executable(bench_modbus_latency bench_modbus_latency.cpp)
target_link_libraries(bench_modbus_latency PRIVATE ehss_session PkgConfig::MODBUS Threads::Threads ehss_warnings)
target_compile_definitions(bench_modbus_latency PRIVATE EHSS_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(bench_modbus_latency ehss-virtual-rig)
add_test(NAME bench_modbus_latency_smoke COMMAND bench_modbus_latency --duration 2 --no-rt)
set_tests_properties(bench_modbus_latency_smoke PROPERTIES LABELS bench TIMEOUT 60 RUN_SERIAL TRUE)

# Sweep benchmark: 11-point alpha sweep of harmonic, --jobs 1 vs 2 (about 3 s wall).
add_executable(bench_sweep bench_sweep.cpp)
target_link_libraries(bench_sweep PRIVATE ehss_experiment ehss_warnings)
add_test(NAME bench_sweep COMMAND bench_sweep --repeat 2)
set_tests_properties(bench_sweep PROPERTIES LABELS bench TIMEOUT 60 RUN_SERIAL TRUE)

# Rig calibration: 4 parameters fitted to a 15 s harmonic recording with 1 and all jobs; wall
# time, simulations per second and the simulation / optimiser split (by hand, ~30 s):
#   build/<dir>/tests/bench/bench_fit [--jobs N]
add_executable(bench_fit bench_fit.cpp)
target_link_libraries(bench_fit PRIVATE ehss_calibrate ehss_warnings)
