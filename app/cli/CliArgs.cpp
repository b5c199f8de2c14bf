#include "CliArgs.h"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "model/JsonFile.h"
#include "model/Number.h"
#include "model/Parameters.h"
#include "model/PlantProfile.h"

namespace ehss::cli {

AtomicOutFile::AtomicOutFile(const std::string& option, const std::string& path)
    : option_(option), path_(path), tmp_(path + ".tmp-" + std::to_string(static_cast<long>(getpid()))) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        throw UsageError(option_ + " '" + model::quoteCapped(path) + "' is a directory; give a file name");
    }
    out_.open(tmp_, std::ios::trunc);
    if (!out_) {
        const std::string reason = std::strerror(errno);
        const std::filesystem::path dir = std::filesystem::path(path).parent_path();
        throw UsageError(option_ + " '" + model::quoteCapped(path) + "': cannot write in directory '" +
                         model::quoteCapped(dir.empty() ? "." : dir.string()) + "': " + reason);
    }
}

AtomicOutFile::~AtomicOutFile() {
    if (!committed_) {
        out_.close();
        std::error_code ec;
        std::filesystem::remove(tmp_, ec);
    }
}

void AtomicOutFile::commit(const std::string& text) {
    out_ << text;
    out_.close();
    if (!out_) throw std::runtime_error(option_ + " '" + path_ + "': writing '" + tmp_ + "' failed");
    std::error_code ec;
    std::filesystem::rename(tmp_, path_, ec);
    if (ec) throw std::runtime_error(option_ + " '" + path_ + "': renaming '" + tmp_ + "' failed: " + ec.message());
    committed_ = true;
}


Args::Args(int argc, char** argv, int first) {
    for (int i = first; i < argc; ++i) args_.emplace_back(argv[i]);
}

std::string Args::take() {
    std::string a = next();
    if (a.rfind("--", 0) == 0) {
        const auto eq = a.find('=');
        if (eq != std::string::npos) {
            pendingValue_ = a.substr(eq + 1);
            hasPending_ = true;
            a = a.substr(0, eq);
        }
    }
    return a;
}

std::string Args::value(const std::string& option) {
    if (hasPending_) {
        hasPending_ = false;
        return pendingValue_;
    }
    if (empty()) throw UsageError("option " + option + " needs a value");
    return next();
}

double parseNumber(const std::string& option, const std::string& text, double lo, double hi,
                   const std::string& unit) {
    return model::parseNumber<UsageError>(text, option, unit, lo, hi);
}

int parseInt(const std::string& option, const std::string& text, int lo, int hi) {
    return static_cast<int>(model::parseWholeNumber<UsageError>(text, option, "", lo, hi));
}

sim::IntegratorConfig defaultIntegrator() {
    return sim::defaultIntegratorConfig(sim::IntegratorKind::Rk4);
}

sim::IntegratorConfig defaultCvode() {
    return sim::defaultIntegratorConfig(sim::IntegratorKind::Cvode);
}

bool parseIntegratorOption(const std::string& opt, Args& args, sim::IntegratorConfig& cfg) {
    if (opt == "--integrator") {
        const std::string v = args.value(opt);
        try {
            const auto kind = sim::parseIntegratorKind(v);
            const int substeps = cfg.rk4Substeps;
            cfg = kind == sim::IntegratorKind::Cvode ? defaultCvode() : defaultIntegrator();
            if (kind == sim::IntegratorKind::Rk4) cfg.rk4Substeps = substeps;
        } catch (const std::invalid_argument& e) {
            throw UsageError(std::string("--integrator: ") + e.what());
        }
        return true;
    }
    if (opt == "--rk4-substeps") {
        cfg.rk4Substeps = parseInt(opt, args.value(opt), 1, 1000);
        return true;
    }
    if (opt == "--rtol") {
        cfg.relTol = parseNumber(opt, args.value(opt), 1e-12, 1e-2, "");
        cfg.absTolFactor = cfg.relTol;
        return true;
    }
    if (opt == "--max-steps") {
        cfg.maxStepsPerCall = parseInt(opt, args.value(opt), 1, 1000000);
        return true;
    }
    if (opt == "--reinit") {
        const std::string v = args.value(opt);
        if (v == "never") cfg.reinit = sim::ReinitPolicy::Never;
        else if (v == "always") cfg.reinit = sim::ReinitPolicy::Always;
        else throw UsageError("--reinit = '" + v + "': allowed never, always");
        return true;
    }
    if (opt == "--jacobian") {
        const std::string v = args.value(opt);
        if (v == "analytic") cfg.analyticJacobian = true;
        else if (v == "fd") cfg.analyticJacobian = false;
        else throw UsageError("--jacobian = '" + v + "': allowed analytic, fd");
        return true;
    }
    return false;
}

std::string integratorOptionsHelp() {
    return "  --integrator rk4|cvode   fixed-step RK4 (default, 5 substeps per tick) or CVODE BDF\n"
           "  --rk4-substeps N         RK4 substeps per 1 ms control tick, 1..1000 (default 5)\n"
           "  --rtol R                 CVODE relative tolerance (default 1e-4; atol scaled alike)\n"
           "  --reinit never|always    CVODE restart at each zero-order-hold jump (default always)\n"
           "  --jacobian analytic|fd   CVODE Jacobian (default analytic)\n"
           "  --max-steps N            CVODE internal steps allowed per tick (default 20000)\n";
}

}  // namespace ehss::cli
