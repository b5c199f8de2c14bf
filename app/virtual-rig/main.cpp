// ehss-virtual-rig: the simulated rig behind Modbus TCP (see VirtualRig.h). Exit codes: 0 on
// SIGINT/SIGTERM, 2 bad usage (message on stderr), 1 runtime failure.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "VirtualRig.h"
#include "ehss/Version.h"
#include "model/Number.h"
#include "model/PlantProfile.h"

namespace {

const char* kHelp =
    "usage: ehss-virtual-rig [options]      (--help, --version)\n"
    "  --listen HOST:PORT        address to serve Modbus TCP on (default 127.0.0.1:1502; port 0 = any,\n"
    "                            the bound port is printed as 'listening on HOST:PORT')\n"
    "  --register-map FILE       register map (default: the built-in virtual-rig map)\n"
    "  --profile reference|nonideal   plant profile (default reference)\n"
    "  --supply fixed|vspc|load_sensing   supply architecture (default load_sensing)\n"
    "  --watchdog-ms N           heartbeat watchdog, 1..60000 ms (default 100)\n"
    "  --params FILE             plant/supply parameters from a JSON file (e.g. ehss-cli fit --out)\n"
    "  --set KEY=VALUE           plant/supply parameter in SI units (repeatable, after --params)\n"
    "  --initial-position-mm X   rest position at start (default 50)\n"
    "  --noise-lsb N             sensor dither +-N LSB, 0..100 (default 1; 0 = noiseless)\n"
    "  --seed N                  noise seed (default 1)\n"
    "  --inject LIST             faults from the start: drop,freeze,out-of-range,disconnect\n"
    "  --inject-latency-ms N     added reply latency, 0..10000 ms\n"
    "  --inject-after-ms N       command-line faults start N ms after start (default 0)\n"
    "  --first-reply-delay-ms N  answer the first request N ms late, 0..60000 (a rig still booting)\n"
    "  --plant-fault KIND:VALUE@T_S   plant fault from T_S seconds after the rig's first enable\n"
    "                            (the start of a client's run), repeatable; SI units:\n"
    "                              leakage:N          internal leakage x N, 0..1000\n"
    "                              flow_gain:F        valve flow gain x F, 0.01..10 (worn spool)\n"
    "                              supply_deficit:DP  supply DP Pa below the pump's, 0..1e7\n"
    "                              load:DF            load step DF N, -1e6..1e6\n"
    "                              offset:SIGNAL:V    transmitter offset (SIGNAL x m, p1, p2, ps Pa),\n"
    "                                                 within the signal's sensor span\n"
    "                              gain:SIGNAL:F      transmitter gain, 0.1..10\n"
    "                            e.g. --plant-fault leakage:20@5 --plant-fault offset:p1:2e5@1\n"
    "  --verbose                 log connections\n"
    "At run time a client may set the fault_injection register (bits: 1 drop, 2 freeze,\n"
    "4 out-of-range, 8 disconnect pulse of 500 ms) and fault_latency_ms, and start a plant fault\n"
    "at once: plant_fault_signal (0 x, 1 p1, 2 p2, 3 ps) and plant_fault_value (float32, SI)\n"
    "first, then plant_fault_kind (1 leakage, 2 offset, 3 gain, 4 flow_gain, 5 supply_deficit,\n"
    "6 load); the rig sets plant_fault_kind back to 0 (started) or 65535 (refused). A leakage\n"
    "factor above 10 makes the plant stiff: a rig started with such a --plant-fault integrates\n"
    "with CVODE instead of RK4; without one, the register refuses leakage factors above 10.\n";

ehss::vrig::VirtualRig* gRig = nullptr;
void onSignal(int) {
    if (gRig) gRig->stop();
}

struct Usage : std::runtime_error {
    using std::runtime_error::runtime_error;
};

long parseLong(const std::string& opt, const std::string& v, long lo, long hi, const char* unit) {
    return static_cast<long>(ehss::model::parseWholeNumber<Usage>(v, opt, unit, lo, hi));
}

}  // namespace

int main(int argc, char** argv) {
    using namespace ehss;
    try {
        vrig::VirtualRigConfig cfg;
        std::string profile = "reference";
        std::vector<std::string> sets;
        std::string paramsFile;
        std::vector<std::string> plantFaults;
        for (int i = 1; i < argc; ++i) {
            std::string opt = argv[i];
            std::string val;
            const auto eq = opt.find('=');
            if (opt.rfind("--", 0) == 0 && eq != std::string::npos) {
                val = opt.substr(eq + 1);
                opt = opt.substr(0, eq);
            }
            auto value = [&]() -> std::string {
                if (!val.empty()) return val;
                if (i + 1 >= argc) throw Usage(opt + " needs a value (see --help)");
                return argv[++i];
            };
            if (opt == "--help" || opt == "-h") {
                std::fputs(kHelp, stdout);
                return 0;
            } else if (opt == "--version") {
                std::printf("ehss-virtual-rig %s\n", EHSS_VERSION);
                return 0;
            } else if (opt == "--listen") {
                const std::string v = value();
                const auto colon = v.rfind(':');
                if (colon == std::string::npos || colon == 0) throw Usage("--listen = '" + v + "': expected HOST:PORT");
                cfg.host = v.substr(0, colon);
                cfg.port = static_cast<int>(parseLong("--listen port", v.substr(colon + 1), 0, 65535, ""));
            } else if (opt == "--register-map") {
                cfg.map = rig::RegisterMap::loadFile(value());
            } else if (opt == "--profile") {
                profile = value();
            } else if (opt == "--supply") {
                cfg.supply = model::parseSupplyKind(value());
            } else if (opt == "--watchdog-ms") {
                cfg.watchdog_s = 1e-3 * static_cast<double>(parseLong(opt, value(), 1, 60000, "ms"));
            } else if (opt == "--params") {
                paramsFile = value();
            } else if (opt == "--set") {
                sets.push_back(value());
            } else if (opt == "--initial-position-mm") {
                cfg.initialPosition_m = 1e-3 * static_cast<double>(parseLong(opt, value(), 0, 5000, "mm"));
            } else if (opt == "--noise-lsb") {
                cfg.noiseLsb = static_cast<double>(parseLong(opt, value(), 0, 100, "LSB"));
            } else if (opt == "--seed") {
                cfg.seed = static_cast<std::uint32_t>(parseLong(opt, value(), 0, 0x7fffffff, ""));
            } else if (opt == "--inject") {
                std::string list = value() + ",";
                for (std::size_t p = 0; (p = list.find(',')) != std::string::npos; list.erase(0, p + 1)) {
                    const std::string f = list.substr(0, p);
                    if (f == "drop") cfg.injectMask |= rig::kInjectDrop;
                    else if (f == "freeze") cfg.injectMask |= rig::kInjectFreeze;
                    else if (f == "out-of-range") cfg.injectMask |= rig::kInjectOutOfRange;
                    else if (f == "disconnect") cfg.injectMask |= rig::kInjectDisconnect;
                    else if (!f.empty()) {
                        throw Usage("--inject: unknown fault '" + f + "'; allowed: drop, freeze, out-of-range, disconnect");
                    }
                }
            } else if (opt == "--inject-latency-ms") {
                cfg.latency_ms = static_cast<int>(parseLong(opt, value(), 0, 10000, "ms"));
            } else if (opt == "--first-reply-delay-ms") {
                cfg.firstReplyDelay_ms = static_cast<int>(parseLong(opt, value(), 0, 60000, "ms"));
            } else if (opt == "--inject-after-ms") {
                cfg.injectAfter_s = 1e-3 * static_cast<double>(parseLong(opt, value(), 0, 86400000, "ms"));
            } else if (opt == "--plant-fault") {
                plantFaults.push_back(value());  // parsed below, against the final register map
            } else if (opt == "--verbose") {
                cfg.verbose = true;
            } else {
                throw Usage("unknown option '" + opt + "' (see --help)");
            }
        }
        // The non-ideal profile (MODEL.md section 7) lives in SimulatedBackend's profile.*
        // parameters; the plant follows it, the Modbus client never sees it.
        model::applyProfile(cfg.params, model::parsePlantProfile(profile));
        if (!paramsFile.empty()) cfg.params.loadFile(paramsFile);
        for (const auto& s : sets) cfg.params.assign(s);
        cfg.params.validate();
        for (const auto& f : plantFaults) cfg.plantFaults.push_back(vrig::parsePlantFault(f, cfg.map));
        vrig::VirtualRig rig(cfg);
        const int port = rig.listen();
        gRig = &rig;
        std::signal(SIGINT, onSignal);
        std::signal(SIGTERM, onSignal);
        std::signal(SIGPIPE, SIG_IGN);
        std::printf("listening on %s:%d (supply %s, profile %s, watchdog %.0f ms, map '%s')\n", cfg.host.c_str(),
                    port, model::supplyName(cfg.supply), profile.c_str(), cfg.watchdog_s * 1e3,
                    cfg.map.device.c_str());
        std::fflush(stdout);
        return rig.run();
    } catch (const Usage& e) {
        std::fprintf(stderr, "ehss-virtual-rig: %s\n", e.what());
        return 2;
    } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "ehss-virtual-rig: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ehss-virtual-rig: %s\n", e.what());
        return 1;
    }
}
