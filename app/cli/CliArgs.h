#pragma once
// Small command-line helpers shared by the ehss-cli commands. Bad usage throws UsageError
// (exit code 2) with a message naming the option, the value and what is allowed.
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiment/ExperimentRunner.h"
#include "sim/Integrator.h"

namespace ehss::cli {

class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class Args {
public:
    Args(int argc, char** argv, int first);
    bool empty() const { return pos_ >= args_.size(); }
    const std::string& peek() const { return args_[pos_]; }
    std::string next() { return args_[pos_++]; }
    // The value after an option, e.g. "--controller absmc" or "--controller=absmc".
    std::string value(const std::string& option);
    // Splits "--opt=value" into option and pending value.
    std::string take();

private:
    std::vector<std::string> args_;
    std::size_t pos_ = 0;
    std::string pendingValue_;
    bool hasPending_ = false;
};

// An --out file written whole or not at all: opened (as a temporary file beside it) before
// the work, so a bad directory is reported at once (UsageError naming the option and the
// reason), and renamed over the target once commit() has written it: a reader never sees half a
// file; destroyed without a commit (the work failed) it leaves nothing behind.
class AtomicOutFile {
public:
    AtomicOutFile(const std::string& option, const std::string& path);
    AtomicOutFile(const AtomicOutFile&) = delete;
    AtomicOutFile& operator=(const AtomicOutFile&) = delete;
    ~AtomicOutFile();
    // Throws std::runtime_error naming the file on a failed write or rename.
    void commit(const std::string& text);

private:
    std::string option_, path_, tmp_;
    std::ofstream out_;
    bool committed_ = false;
};

double parseNumber(const std::string& option, const std::string& text, double lo, double hi,
                   const std::string& unit);
int parseInt(const std::string& option, const std::string& text, int lo, int hi);

// --integrator, --rk4-substeps, --rtol, --reinit, --jacobian: returns true if it consumed opt.
bool parseIntegratorOption(const std::string& opt, Args& args, sim::IntegratorConfig& cfg);
std::string integratorOptionsHelp();
// The default integrator settings (chosen from the committed convergence study).
sim::IntegratorConfig defaultIntegrator();
sim::IntegratorConfig defaultCvode();

}  // namespace ehss::cli
