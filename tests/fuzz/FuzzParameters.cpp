// fuzz_parameters: a parameter file (JSON) as ehss-cli --params FILE and the GUI read it.
// An accepted file must give a set that validates and survives a JSON round trip.
#include <cstdio>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "FuzzSupport.h"
#include "model/Parameters.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace ehss;
    const std::string path = fuzz::writeScratch("parameters.json", fuzz::asText(data, size));
    fuzz::expectSuccessOrBadInput([&] {
        model::ParameterSet p;
        p.loadFile(path);
        p.validate();
        model::ParameterSet again;
        again.mergeJson(p.toJson(), "round trip");
        if (again.toJson() != p.toJson()) {
            std::fprintf(stderr, "fuzz: parameter set changed in a JSON round trip\n");
            std::abort();
        }
    });
    return 0;
}
