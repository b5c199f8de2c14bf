#include "session/BackendFactory.h"

#include <cstdio>
#include <map>
#include <mutex>

#include "model/JsonFile.h"
#include "rig/ModbusBackend.h"
#include "rig/SimulatedBackend.h"

namespace ehss::session {

namespace {

std::string checkRigFields(const RigConnection& c);  // reply timeout and unit id, no file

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

std::vector<std::unique_ptr<rig::Backend>> makeModbus(const BackendRequest& r) {
    if (r.supplies.size() != 1) {
        throw std::invalid_argument("backend '" + r.url.text + "': a hardware run drives one supply, " +
                                    std::to_string(r.supplies.size()) +
                                    " requested; choose one of fixed, vspc, load_sensing");
    }
    std::shared_ptr<const rig::RegisterMap> map = r.registerMap;
    if (!map) {
        try {
            map = loadRigConnection(r.rig);
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument("backend '" + r.url.text + "': " + e.what());
        }
    } else if (const std::string bad = checkRigFields(r.rig); !bad.empty()) {
        throw std::invalid_argument("backend '" + r.url.text + "': " + bad);
    }
    rig::ModbusBackendConfig mc;
    mc.host = r.url.host;
    mc.port = r.url.port;
    mc.map = *map;
    if (r.rig.unitId != -1) mc.map.unitId = r.rig.unitId;
    mc.replyTimeout_s = r.rig.replyTimeout_s;
    // Two control periods: a loop that wakes up later than that re-reads its sensors.
    mc.maxSampleAge_s = 2.0 * r.params.get("control.sample_time");
    mc.label = model::supplyName(r.supplies.front());
    std::vector<std::unique_ptr<rig::Backend>> out;
    out.push_back(std::make_unique<rig::ModbusBackend>(mc));
    return out;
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

namespace {

// kBackendUrlForms and every other scheme registered at run time.
std::string allowedBackendForms() {
    std::string forms = kBackendUrlForms;
    auto& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    for (const auto& [scheme, factory] : r.factories) {
        if (scheme != "sim" && scheme != "modbus") forms += ", " + scheme + "://...";
    }
    return forms;
}

}  // namespace

BackendUrl BackendUrl::parse(const std::string& text) {
    const auto bad = [&](const std::string& why) {
        return std::invalid_argument("backend '" + model::quoteCapped(text) + "': " + why + "; allowed: " +
                                     allowedBackendForms());
    };
    BackendUrl u;
    u.text = text;
    if (text == "sim" || text == "sim://") {
        u.scheme = "sim";
        return u;
    }
    const auto sep = text.find("://");
    if (sep == std::string::npos || sep == 0) throw bad("not a URL");
    u.scheme = text.substr(0, sep);
    u.address = text.substr(sep + 3);
    if (u.scheme == "sim") throw bad("the simulation takes no address");
    if (u.scheme != "modbus") {
        // The registry decides: a factory registered for the scheme parses its own address.
        if (!isBackendSchemeAvailable(u.scheme)) throw bad("unknown scheme '" + model::quoteCapped(u.scheme) + "'");
        return u;
    }
    const std::string& rest = u.address;
    const auto colon = rest.rfind(':');
    if (colon == std::string::npos || colon == 0) throw bad("missing HOST:PORT");
    u.host = rest.substr(0, colon);
    if (u.host.find_first_of("/ ") != std::string::npos) throw bad("host '" + model::quoteCapped(u.host) + "' is not valid");
    const std::string port = rest.substr(colon + 1);
    if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos ||
        std::stoi(port) < 1 || std::stoi(port) > 65535) {
        throw bad("port '" + model::quoteCapped(port) + "' is out of range");
    }
    u.port = std::stoi(port);
    return u;
}

bool BackendUrl::namesSimulation(const std::string& text) noexcept {
    try {
        return parse(text).simulated();
    } catch (...) {
        return false;
    }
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

rig::RegisterMap registerMapFor(const RigConnection& c) {
    return c.registerMapFile.empty() ? rig::RegisterMap::defaultMap() : rig::RegisterMap::loadFile(c.registerMapFile);
}

std::shared_ptr<const rig::RegisterMap> loadRigConnection(const RigConnection& c) {
    if (const std::string bad = checkRigFields(c); !bad.empty()) throw std::invalid_argument(bad);
    return std::make_shared<const rig::RegisterMap>(registerMapFor(c));
}

std::string checkRigConnection(const RigConnection& c) {
    try {
        loadRigConnection(c);
    } catch (const std::exception& e) {
        return e.what();
    }
    return {};
}

namespace {

std::string checkRigFields(const RigConnection& c) {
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
    return {};
}

}  // namespace

std::vector<std::unique_ptr<rig::Backend>> makeBackends(const BackendRequest& request) {
    if (request.supplies.empty()) throw std::invalid_argument("backend '" + request.url.text + "': no supply requested");
    BackendListFactory f;
    {
        auto& r = registry();
        std::lock_guard<std::mutex> lock(r.mutex);
        const auto it = r.factories.find(request.url.scheme);
        if (it != r.factories.end()) f = it->second;
    }
    if (!f) {
        throw BackendUnavailable("the hardware backend '" + request.url.scheme + "' is not available in this build (" +
                                 request.url.text + "); use the simulated backend 'sim'");
    }
    return f(request);
}

rig::SafetyLimits safetyLimitsFor(const BackendRequest& request) {
    if (!request.url.simulated()) {
        return rig::SafetyLimits::fromMap(request.registerMap ? *request.registerMap : registerMapFor(request.rig),
                                          request.params);
    }
    rig::SafetyLimits l = rig::SafetyLimits::defaults(request.params);
    l.frozenCycles = 0;  // a noiseless simulated plant at rest may legitimately repeat itself
    return l;
}

}  // namespace ehss::session
