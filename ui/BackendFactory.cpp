#include "BackendFactory.h"

#include <cstdio>
#include <map>
#include <mutex>

#include "rig/SimulatedBackend.h"
#include "rig/BackendFactory.h"

namespace ehss::ui {

namespace {

std::vector<std::unique_ptr<rig::Backend>> makeSimulated(const BackendRequest& r) {
    std::vector<std::unique_ptr<rig::Backend>> out;
    for (const auto supply : r.supplies) {
        rig::SimulatedBackendConfig bc;
        bc.params = r.params;
        bc.supply = supply;
        bc.integrator = r.integrator;
        bc.initialPosition_m = r.initialPosition_m;
        out.push_back(std::make_unique<rig::SimulatedBackend>(bc));
    }
    return out;
}

// The hardware rig (core/rig ModbusBackend): one backend for the one real supply.
std::vector<std::unique_ptr<rig::Backend>> makeModbus(const BackendRequest& r) {
    rig::BackendOptions o;
    o.supplies = r.supplies;
    o.params = r.params;
    o.integrator = r.integrator;
    o.initialPosition_m = r.initialPosition_m;
    o.registerMapFile = r.rig.registerMapFile;
    o.replyTimeout_s = r.rig.replyTimeout_s;
    o.unitId = r.rig.unitId;
    return rig::makeBackends(r.url.text, o);
}

struct Registry {
    std::mutex mutex;
    std::map<std::string, BackendListFactory> factories{
        {"sim", makeSimulated},
        {"modbus", makeModbus},
    };
};

Registry& registry() {
    static Registry r;
    return r;
}

}  // namespace

BackendUrl BackendUrl::parse(const std::string& text) {
    BackendUrl u;
    u.text = text;
    if (text == "sim") {
        u.scheme = "sim";
        return u;
    }
    const std::string bad = "backend '" + text + "' is not valid; allowed: sim, modbus://HOST:PORT (port 1-65535)";
    const auto sep = text.find("://");
    if (sep == std::string::npos || sep == 0) throw std::invalid_argument(bad);
    u.scheme = text.substr(0, sep);
    const std::string rest = text.substr(sep + 3);
    const auto colon = rest.rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 >= rest.size()) throw std::invalid_argument(bad);
    u.host = rest.substr(0, colon);
    const std::string port = rest.substr(colon + 1);
    if (port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos) throw std::invalid_argument(bad);
    u.port = std::stoi(port);
    if (u.port < 1 || u.port > 65535) throw std::invalid_argument(bad);
    if (u.host.find_first_of("/ ") != std::string::npos) throw std::invalid_argument(bad);
    if (u.scheme != "modbus") {
        throw std::invalid_argument("backend scheme '" + u.scheme + "' in '" + text +
                                    "' is unknown; allowed: sim, modbus://HOST:PORT");
    }
    return u;
}

void registerBackendScheme(const std::string& scheme, BackendListFactory factory) {
    auto& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    if (factory) r.factories[scheme] = std::move(factory);
    else r.factories.erase(scheme);
}

bool isBackendSchemeAvailable(const std::string& scheme) {
    auto& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    return r.factories.count(scheme) > 0;
}

std::string checkRigConnection(const RigConnection& c) {
    char buf[200];
    if (!(c.replyTimeout_s >= 0.001 && c.replyTimeout_s <= 1.0)) {
        std::snprintf(buf, sizeof buf, "reply timeout = %g ms is out of range; allowed [1, 1000] ms",
                      c.replyTimeout_s * 1e3);
        return buf;
    }
    if (c.unitId < -1 || c.unitId > 255) {
        std::snprintf(buf, sizeof buf, "unit id = %d is out of range; allowed [0, 255] (-1: the register map's)",
                      c.unitId);
        return buf;
    }
    if (!c.registerMapFile.empty()) {
        try {
            rig::BackendOptions o;
            o.registerMapFile = c.registerMapFile;
            rig::registerMapFor(o);
        } catch (const std::exception& e) {
            return e.what();
        }
    }
    return {};
}

std::vector<std::unique_ptr<rig::Backend>> makeBackends(const BackendRequest& request) {
    BackendListFactory f;
    {
        auto& r = registry();
        std::lock_guard<std::mutex> lock(r.mutex);
        const auto it = r.factories.find(request.url.scheme);
        if (it != r.factories.end()) f = it->second;
    }
    if (!f) {
        throw BackendUnavailable("the hardware backend '" + request.url.scheme +
                                 "' is not available in this build (" + request.url.text +
                                 "); use the simulated backend 'sim'");
    }
    return f(request);
}

}  // namespace ehss::ui
