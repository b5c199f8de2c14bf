add_executable(ehss-cli main.cpp CliArgs.cpp ListRunCommands.cpp BenchCommand.cpp SessionRun.cpp
               SweepCommand.cpp PaperCommand.cpp ReplayCommand.cpp FitCommand.cpp
               TwinBaselineCommand.cpp)
target_link_libraries(ehss-cli PRIVATE ehss_session ehss_calibrate ehss_core ehss_warnings)
install(TARGETS ehss-cli RUNTIME DESTINATION bin)
