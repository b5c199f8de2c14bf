#pragma once
#include "CliArgs.h"

namespace ehss::cli {
int runList(Args& args);
int runRun(Args& args);
int runBench(Args& args);
int runSweepCommand(Args& args);  // SweepCommand.cpp
int runMerge(Args& args);         // SweepCommand.cpp
int runReplay(Args& args);        // ReplayCommand.cpp
int runPaper(Args& args);         // PaperCommand.cpp
int runFit(Args& args);           // FitCommand.cpp
int runTwinBaseline(Args& args);  // TwinBaselineCommand.cpp
}  // namespace ehss::cli
