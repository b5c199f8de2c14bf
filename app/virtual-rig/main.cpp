// ehss-virtual-rig: the simulated rig behind Modbus TCP (see VirtualRig.h). Exit codes: 0 on
// SIGINT/SIGTERM, 2 bad usage (message on stderr), 1 runtime failure.
#include <array>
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
    "Unlike the model (the console's twin and fit assume the nominal plant; these make the rig differ):\n"
    "  --spool-lag-ms T          valve spool first-order lag T, 0..100 ms (sets profile.spool_time_constant,\n"
    "                            after --profile, --params and --set; the nominal model has none)\n"
    "  --noise-x-mm S            Gaussian noise of standard deviation S on the position, 0..10 mm\n"
    "  --noise-p-bar S           the same on p1, p2 and ps, 0..50 bar; --noise-p1-bar, --noise-p2-bar,\n"
    "                            --noise-ps-bar set one pressure (0..50 bar, they win over --noise-p-bar)\n"
    "  --quantise-x-mm Q         ADC step of the position, 0..10 mm (0: only the register's LSB)\n"
    "  --quantise-p-bar Q        ADC step of p1, p2 and ps, 0..50 bar; noise first, then the step;\n"
    "                            both after a transmitter --plant-fault, before the register encoding.\n"
    "                            Seeded by --seed. Add --noise-lsb 0 for noise of exactly S.\n"
    "  --command-delay-ms D      a command acts D after it arrives, 0..100 ms; any fraction of the 1 ms\n"
    "                            step (the plant is integrated to that instant)\n"
    "  --friction LAW            friction law of the plant: model (F_c tanh(v/v_s), default),\n"
    "                            coulomb-viscous: F_C tanh(v/v_s) + B_f v, or\n"
    "                            stribeck: (F_C + (F_S - F_C) exp(-(v/v_St)^2)) tanh(v/v_s) + B_f v\n"
    "                            (v_s = plant.friction_velocity; B_f adds to plant.viscous_damping)\n"
    "  --friction-coulomb-n F_C  0..100000 N (default 100)\n"
    "  --friction-static-n F_S   stribeck only, F_C..100000 N (default 250)\n"
    "  --friction-stribeck-mm-s V   stribeck only, 0.01..1000 mm/s (default 10)\n"
    "  --friction-viscous-n-s-per-m B_f   0..1000000 N s/m (default 500)\n"
    "  --stall-reply-ms N        hold a control reply N ms, 1..10000 ms, served when it arrived (sensors\n"
    "  --stall-at-ms T           sampled, commands taken): a client preempted between request and reply;\n"
    "                            at T ms after the first enable, repeatable; the two go together\n"
    "  --no-fc23                 answer function 23 (read/write multiple registers) with exception 01\n"
    "                            (illegal function), as a device without it; a client's map then needs\n"
    "                            \"function_23\": false (FC16 + FC3)\n"
    "  --no-device-id            answer device identification (FC43/14) with exception 01; without it\n"
    "                            the rig reports vendor 'EHSS Lab', product 'ehss-virtual-rig', its version\n"
    "  --any-master              take every client's writes (a rig that does not arbitrate); by default\n"
    "                            the first client to write an output (valve, PRV, heartbeat, enable)\n"
    "                            controls the rig until it disconnects, and the others' writes of\n"
    "                            outputs are refused with exception 06 (server device busy)\n"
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
        double spoolLag_s = -1.0;  // < 0: as the profile and parameters have it
        double noiseP_Pa = 0.0;
        std::array<double, 3> noisePressure_Pa{-1.0, -1.0, -1.0};  // p1, p2, ps; < 0: noiseP_Pa
        std::string friction = "model";
        double frictionCoulomb_N = 100.0, frictionStatic_N = 250.0, frictionStribeck_m_s = 0.01,
               frictionViscous_N_s_m = 500.0;
        auto number = [](const std::string& opt, const std::string& v, const char* unit, double lo, double hi) {
            return model::parseNumber<Usage>(v, opt, unit, lo, hi);
        };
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
            } else if (opt == "--spool-lag-ms") {
                spoolLag_s = 1e-3 * number(opt, value(), "ms", 0.0, 100.0);
            } else if (opt == "--noise-x-mm") {
                cfg.transmitters.noise[0] = 1e-3 * number(opt, value(), "mm", 0.0, 10.0);
            } else if (opt == "--noise-p-bar") {
                noiseP_Pa = 1e5 * number(opt, value(), "bar", 0.0, 50.0);
            } else if (opt == "--noise-p1-bar" || opt == "--noise-p2-bar" || opt == "--noise-ps-bar") {
                const std::size_t k = opt == "--noise-p1-bar" ? 0 : opt == "--noise-p2-bar" ? 1 : 2;
                noisePressure_Pa[k] = 1e5 * number(opt, value(), "bar", 0.0, 50.0);
            } else if (opt == "--quantise-x-mm") {
                cfg.transmitters.step[0] = 1e-3 * number(opt, value(), "mm", 0.0, 10.0);
            } else if (opt == "--quantise-p-bar") {
                const double q = 1e5 * number(opt, value(), "bar", 0.0, 50.0);
                cfg.transmitters.step[1] = cfg.transmitters.step[2] = cfg.transmitters.step[3] = q;
            } else if (opt == "--command-delay-ms") {
                cfg.commandDelay_s = 1e-3 * number(opt, value(), "ms", 0.0, 100.0);
            } else if (opt == "--friction") {
                friction = value();
            } else if (opt == "--friction-coulomb-n") {
                frictionCoulomb_N = number(opt, value(), "N", 0.0, 1e5);
            } else if (opt == "--friction-static-n") {
                frictionStatic_N = number(opt, value(), "N", 0.0, 1e5);
            } else if (opt == "--friction-stribeck-mm-s") {
                frictionStribeck_m_s = 1e-3 * number(opt, value(), "mm/s", 0.01, 1000.0);
            } else if (opt == "--friction-viscous-n-s-per-m") {
                frictionViscous_N_s_m = number(opt, value(), "N s/m", 0.0, 1e6);
            } else if (opt == "--stall-reply-ms") {
                cfg.stallReply_ms = static_cast<int>(parseLong(opt, value(), 1, 10000, "ms"));
            } else if (opt == "--stall-at-ms") {
                cfg.stallAt_s.push_back(1e-3 * static_cast<double>(parseLong(opt, value(), 0, 86400000, "ms")));
            } else if (opt == "--no-device-id") {
                cfg.noDeviceId = true;
            } else if (opt == "--no-fc23") {
                cfg.noFunction23 = true;
            } else if (opt == "--any-master") {
                cfg.anyMaster = true;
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
        if (spoolLag_s >= 0.0) cfg.params.set("profile.spool_time_constant", spoolLag_s);
        cfg.params.validate();
        for (std::size_t k = 0; k < 3; ++k) {
            cfg.transmitters.noise[k + 1] = noisePressure_Pa[k] >= 0.0 ? noisePressure_Pa[k] : noiseP_Pa;
        }
        cfg.friction = vrig::makeFrictionLaw(friction, frictionCoulomb_N, frictionStatic_N, frictionStribeck_m_s,
                                             frictionViscous_N_s_m);
        if ((cfg.stallReply_ms > 0) != !cfg.stallAt_s.empty()) {
            throw Usage(cfg.stallReply_ms > 0 ? "--stall-reply-ms needs --stall-at-ms T (when to stall)"
                                              : "--stall-at-ms needs --stall-reply-ms N (how long to stall)");
        }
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
        if (cfg.params.get("profile.spool_time_constant") > 0.0 || cfg.transmitters.any() || cfg.commandDelay_s > 0.0 ||
            cfg.friction.replacesModel) {
            const auto& n = cfg.transmitters.noise;
            const auto& q = cfg.transmitters.step;
            std::printf("unlike the model: spool lag %g ms; noise x %g mm, p1 %g p2 %g ps %g bar; ADC step x %g mm, "
                        "p %g bar; command delay %g ms; friction %s\n",
                        cfg.params.get("profile.spool_time_constant") * 1e3, n[0] * 1e3, n[1] * 1e-5, n[2] * 1e-5,
                        n[3] * 1e-5, q[0] * 1e3, q[1] * 1e-5, cfg.commandDelay_s * 1e3,
                        vrig::describeFrictionLaw(cfg.friction).c_str());
        }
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
