// fuzz_register_map: a register map (JSON) as ehss-cli --register-map FILE and
// ehss-virtual-rig read it. An accepted map must give register blocks inside the Modbus
// address space and survive a JSON round trip.
#include <cstdio>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "FuzzSupport.h"
#include "rig/RegisterMap.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace ehss;
    const std::string path = fuzz::writeScratch("map.json", fuzz::asText(data, size));
    fuzz::expectSuccessOrBadInput([&] {
        const rig::RegisterMap m = rig::RegisterMap::loadFile(path);
        for (const auto& b : {m.readBlock(rig::RegisterType::Holding), m.readBlock(rig::RegisterType::Input),
                              m.writeBlock()}) {
            if (b.count < 0 || b.count > 125 || b.start < 0 || b.start + b.count > 65536) {
                std::fprintf(stderr, "fuzz: register block [%d, +%d) outside one Modbus request\n", b.start,
                             b.count);
                std::abort();
            }
        }
        const rig::RegisterMap again = rig::RegisterMap::fromJson(m.toJson(), "round trip");
        if (again.toJson() != m.toJson()) {
            std::fprintf(stderr, "fuzz: register map changed in a JSON round trip\n");
            std::abort();
        }
    });
    return 0;
}
