// ehss-cli: the headless front end (scripts, studies, CI). Exit codes: 0 success, 2 bad usage
// or input (message on stderr), 1 run failure.
#include <cstdio>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "CliArgs.h"
#include "Commands.h"
#include "ehss/Version.h"
#include "model/JsonFile.h"

namespace {

const char* kHelp =
    "ehss-cli " EHSS_VERSION " - energy-saving electro-hydraulic servo simulator (headless)\n"
    "\n"
    "usage: ehss-cli COMMAND [options]\n"
    "\n"
    "commands:\n"
    "  list [--json]                 experiments, controllers, supplies and every parameter\n"
    "  run EXPERIMENT [options]      run an experiment (built-in id, .json setup or .csv reference)\n"
    "  bench [options]               integrator benchmark and convergence study on 'harmonic'\n"
    "  sweep EXPERIMENT --param K=S  parameter study (grid, Monte Carlo, shards), parallel\n"
    "  merge FILES...                merge the JSON of sharded sweeps\n"
    "  replay FILE                   paper-style energies from a 'run --record' file\n"
    "  paper [--json]                the paper's figures beside simulated ones (both profiles)\n"
    "  --help, --version\n"
    "\n"
    "Run 'ehss-cli COMMAND --help' for the options of a command.\n";

// The one table of commands: the dispatcher and the unknown-command message both read it.
struct Command {
    const char* name;
    int (*run)(ehss::cli::Args&);
};
constexpr Command kCommands[] = {
    {"list", ehss::cli::runList},        {"run", ehss::cli::runRun},       {"bench", ehss::cli::runBench},
    {"sweep", ehss::cli::runSweepCommand}, {"merge", ehss::cli::runMerge}, {"replay", ehss::cli::runReplay},
    {"paper", ehss::cli::runPaper},
};

}  // namespace

int main(int argc, char** argv) {
    using namespace ehss::cli;
    if (argc < 2) {
        std::fputs(kHelp, stderr);
        return 2;
    }
    const std::string cmd = argv[1];
    try {
        if (cmd == "--help" || cmd == "-h" || cmd == "help") {
            std::fputs(kHelp, stdout);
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
