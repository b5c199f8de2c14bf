# libFuzzer harnesses, one executable fuzz_<name> per parser (configure with the fuzz preset:
# clang, EHSS_FUZZ=ON). Each harness feeds its input to one parser and fails only on what a
# bad file must never cause: a crash, a sanitizer report, a leak, a hang, an out-of-memory or
# an exception other than the std::invalid_argument that reaches the user as exit code 2.
# Seeds: corpus/<name>/ (valid files), dictionaries: <name>.dict. .ci/run runs each for a
# bounded time on a copy of its corpus; tests/fuzz/run-fuzzers.sh runs them longer.
#
# ehss_add_fuzzer(<name> <source> <libraries>...): adds the executable fuzz_<name>.
function(ehss_add_fuzzer name source)
  add_executable(fuzz_${name} ${source})
  target_link_libraries(fuzz_${name} PRIVATE ehss_warnings ${ARGN})
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(fuzz_${name} PRIVATE EHSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endfunction()

ehss_add_fuzzer(experiment FuzzExperiment.cpp ehss_experiment)
ehss_add_fuzzer(parameters FuzzParameters.cpp ehss_model)
ehss_add_fuzzer(register_map FuzzRegisterMap.cpp ehss_rig)
ehss_add_fuzzer(csv_reference FuzzCsvReference.cpp ehss_experiment)
ehss_add_fuzzer(recording_csv FuzzRecordingCsv.cpp ehss_io)
ehss_add_fuzzer(recording_mat FuzzRecordingMat.cpp ehss_io)
ehss_add_fuzzer(merge FuzzMerge.cpp ehss_experiment)
ehss_add_fuzzer(modbus_reply FuzzModbusReply.cpp ehss_rig)
ehss_add_fuzzer(setup FuzzSetup.cpp ehss_session)
