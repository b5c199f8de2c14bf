#include "LabOptions.h"

#include <cmath>
#include <vector>

#include "session/BackendFactory.h"
#include "control/Controller.h"
#include "model/Number.h"

namespace ehss::lab {

const char* kLabHelp =
    "usage: ehss-lab [--experiment NAME|FILE] [--controller absmc|smc|pid] [--backend sim|modbus://HOST:PORT]\n"
"                [--register-map FILE] [--reply-timeout-ms N] [--unit-id N]\n"
    "                [--setup FILE.json] [--autostart] [--speed X|max] [--screenshot FILE.png [--after SECONDS]]\n"
    "                [--size WxH] [--settings FILE.ini] [--lang CODE] [--version]\n"
    "  --experiment  built-in id (harmonic, harmonic-alpha-0.7, multistep, alpha-study), experiment .json or\n"
    "                reference .csv; it starts from its own parameters (the last session's changes are\n"
    "                offered in the setup dock, not applied)\n"
    "  --register-map    register map of the rig (JSON; default: the built-in virtual-rig map)\n"
    "  --reply-timeout-ms  Modbus reply timeout, 1..1000 ms (default 20)\n"
    "  --unit-id     Modbus unit id, 0..255 (default: the register map's)\n"
    "  --speed       0.1 .. 10 times real time, or 'max' (as fast as possible)\n"
    "  --screenshot  run for --after simulated seconds (default 5), save the main window as PNG, exit 0\n"
    "  --lang        user-interface language: en or de (default: the system locale; an unknown code warns\n"
    "                and falls back to English)\n"
    "  --version     print the version and exit\n"
    "exit codes: 0 success, 2 bad usage or input, 1 failure\n";

namespace {

double number(const std::string& opt, const std::string& v, double lo, double hi, const std::string& unit) {
    return model::parseNumber<LabUsageError>(v, opt, unit, lo, hi);
}

}  // namespace

LabOptions parseLabOptions(int argc, char** argv) {
    LabOptions o;
    std::vector<std::string> a(argv + 1, argv + argc);
    auto rig = [&o]() -> session::RigConnection& { return o.rig ? *o.rig : o.rig.emplace(); };
    for (std::size_t i = 0; i < a.size(); ++i) {
        std::string opt = a[i], val;
        bool hasVal = false;
        if (const auto eq = opt.find('='); opt.rfind("--", 0) == 0 && eq != std::string::npos) {
            val = opt.substr(eq + 1);
            opt = opt.substr(0, eq);
            hasVal = true;
        }
        auto value = [&]() -> std::string {
            if (hasVal) return val;
            if (i + 1 >= a.size() || a[i + 1].rfind("--", 0) == 0) throw LabUsageError(opt + " needs a value");
            return a[++i];
        };
        if (opt == "--help" || opt == "-h") {
            o.help = true;
        } else if (opt == "--version") {
            o.version = true;
        } else if (opt == "--experiment") {
            o.experiment = value();
        } else if (opt == "--controller") {
            const std::string v = value();
            try {
                control::parseControllerKind(v);
            } catch (const std::exception&) {
                throw LabUsageError("--controller '" + v + "' is not valid; allowed: absmc, smc, pid");
            }
            o.controller = v;
        } else if (opt == "--backend") {
            const std::string v = value();
            try {
                session::BackendUrl::parse(v);
            } catch (const std::exception& e) {
                throw LabUsageError(std::string("--backend: ") + e.what());
            }
            o.backend = v;
        } else if (opt == "--register-map") {
            rig().registerMapFile = value();
        } else if (opt == "--reply-timeout-ms") {
            rig().replyTimeout_s = 1e-3 * number("--reply-timeout-ms", value(), 1.0, 1000.0, "ms");
        } else if (opt == "--unit-id") {
            const std::string v = value();
            const double id = number("--unit-id", v, 0.0, 255.0, "(a whole number)");
            if (std::floor(id) != id) throw LabUsageError("--unit-id '" + v + "' is not valid; allowed a whole number in [0, 255]");
            rig().unitId = static_cast<int>(id);
        } else if (opt == "--setup") {
            o.setup = value();
        } else if (opt == "--autostart") {
            o.autostart = true;
        } else if (opt == "--speed") {
            const std::string v = value();
            o.speed = v == "max" ? 0.0 : number("--speed", v, 0.1, 10.0, "x real time (or 'max')");
        } else if (opt == "--screenshot") {
            o.screenshot = value();
            if (o.screenshot->size() < 5 || o.screenshot->substr(o.screenshot->size() - 4) != ".png") {
                throw LabUsageError("--screenshot '" + *o.screenshot + "' must name a .png file");
            }
        } else if (opt == "--after") {
            o.after_s = number("--after", value(), 0.0, 86400.0, "s (simulated)");
            o.afterGiven = true;
        } else if (opt == "--size") {
            const std::string v = value();
            const auto x = v.find('x');
            double w = 0.0, h = 0.0;
            if (x == std::string::npos || model::toNumber(v.substr(0, x), w) != model::NumberStatus::Ok ||
                model::toNumber(v.substr(x + 1), h) != model::NumberStatus::Ok || std::floor(w) != w ||
                std::floor(h) != h || w < 640 || w > 7680 || h < 480 || h > 4320) {
                throw LabUsageError("--size '" + v + "' is not valid; allowed WxH with W in [640, 7680], H in [480, 4320]");
            }
            o.width = static_cast<int>(w);
            o.height = static_cast<int>(h);
            o.sizeGiven = true;
        } else if (opt == "--lang") {
            o.lang = value();
        } else if (opt == "--settings") {
            o.settingsFile = value();
        } else {
            throw LabUsageError("unknown option '" + a[i] + "' (see --help)");
        }
    }
    if (o.afterGiven && !o.screenshot) throw LabUsageError("--after needs --screenshot FILE.png");
    if (o.rig) {
        if (const std::string bad = session::checkRigConnection(*o.rig); !bad.empty()) throw LabUsageError("rig connection: " + bad);
    }
    return o;
}

}  // namespace ehss::lab
