// ehss-cli: the headless front end (scripts, studies, CI). Exit codes: 0 success, 2 bad usage
// or input (message on stderr), 1 run failure.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "CliArgs.h"
#include "Commands.h"
#include "ehss/Version.h"
#include "io/Recorder.h"
#include "model/JsonFile.h"

namespace {

// The one table of commands: the dispatcher, --help and the unknown-command message read it.
struct Command {
    const char* name;
    const char* synopsis;  // the name with its arguments, as --help shows it
    const char* summary;
    int (*run)(ehss::cli::Args&);
};
constexpr Command kCommands[] = {
    {"list", "list [--json]", "experiments, controllers, supplies and every parameter", ehss::cli::runList},
    {"run", "run EXPERIMENT [options]", "run an experiment (built-in id, .json setup or .csv reference)",
     ehss::cli::runRun},
    {"bench", "bench [options]", "integrator benchmark and convergence study on 'harmonic'", ehss::cli::runBench},
    {"sweep", "sweep EXPERIMENT --param K=S", "parameter study (grid, Monte Carlo, shards), parallel",
     ehss::cli::runSweepCommand},
    {"merge", "merge FILES...", "merge the JSON of sharded sweeps", ehss::cli::runMerge},
    {"replay", "replay FILE", "paper-style energies from a 'run --record' file", ehss::cli::runReplay},
    {"fit", "fit RECORDING... --fit KEY", "fit plant parameters to recordings (rig calibration)", ehss::cli::runFit},
    {"twin-baseline", "twin-baseline RECORDING...", "shadow-twin alarm thresholds from clean recordings",
     ehss::cli::runTwinBaseline},
    {"paper", "paper [--json]", "the paper's figures beside simulated ones (both profiles)", ehss::cli::runPaper},
};

std::string helpText() {
    std::string t = "ehss-cli " EHSS_VERSION " - energy-saving electro-hydraulic servo simulator (headless)\n"
                    "\n"
                    "usage: ehss-cli COMMAND [options]\n"
                    "\n"
                    "commands:\n";
    for (const Command& c : kCommands) {
        std::string line = std::string("  ") + c.synopsis;
        line.resize(std::max<std::size_t>(line.size() + 1, 32), ' ');
        t += line + c.summary + "\n";
    }
    return t + "  --help, --version\n"
               "\n"
               "Run 'ehss-cli COMMAND --help' for the options of a command.\n";
}

}  // namespace

int main(int argc, char** argv) {
    using namespace ehss::cli;
    ehss::io::ignoreFileSizeSignal();  // a file size limit fails a recording, it does not kill a rig run
    if (argc < 2) {
        std::fputs(helpText().c_str(), stderr);
        return 2;
    }
    const std::string cmd = argv[1];
    try {
        if (cmd == "--help" || cmd == "-h" || cmd == "help") {
            std::fputs(helpText().c_str(), stdout);
            return 0;
        }
        if (cmd == "--version") {
            std::printf("ehss-cli %s\n", EHSS_VERSION);
            return 0;
        }
        Args args(argc, argv, 2);
        for (const Command& c : kCommands) {
            if (cmd == c.name) return c.run(args);
        }
        std::string names;
        for (const Command& c : kCommands) names += (names.empty() ? "" : ", ") + std::string(c.name);
        throw UsageError("unknown command '" + ehss::model::quoteCapped(cmd) + "'; allowed: " + names +
                         ", --help, --version");
    } catch (const UsageError& e) {
        std::fprintf(stderr, "ehss-cli: %s\n", e.what());
        return 2;
    } catch (const std::invalid_argument& e) {  // bad input: parameters, files, experiments
        std::fprintf(stderr, "ehss-cli: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ehss-cli: run failed: %s\n", e.what());
        return 1;
    }
}
