// fuzz_setup: a setup file (JSON) as ehss-lab's File > Open setup and `ehss-cli run --setup
// FILE.json` read it (core/session). An accepted setup must give a run request, and survive a
// JSON round trip: what is saved again reads back as the same setup.
#include <cstdio>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "FuzzSupport.h"
#include "session/Session.h"
#include "session/SetupFile.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace ehss;
    const std::string path = fuzz::writeScratch("setup.json", fuzz::asText(data, size));
    fuzz::expectSuccessOrBadInput([&] {
        const session::Setup s = session::loadSetup(path);
        (void)session::requestFromSetup(s, path, fuzz::scratchDir().string());
        const nlohmann::json saved = session::setupToJson(s);
        const session::Setup again = session::setupFromJson(saved, "round trip", fuzz::scratchDir().string());
        if (session::setupToJson(again) != saved) {
            std::fprintf(stderr, "fuzz: setup changed in a JSON round trip\n");
            std::abort();
        }
    });
    return 0;
}
