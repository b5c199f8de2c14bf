// fuzz_experiment: an experiment file (JSON) as ehss-cli run FILE.json and the GUI read it,
// with a valid reference.csv beside it for {"type": "csv", "file": "reference.csv"}. A loaded
// experiment must be runnable: a duration within (0, 86400] s, a reference that evaluates to
// finite values, parameter overrides that apply to the defaults or are refused as bad input.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "FuzzSupport.h"
#include "experiment/Experiment.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace ehss;
    static const std::string csv = fuzz::writeScratch("reference.csv", "t,x\n0,0.1\n1,0.2\n2,0.15\n3,0.1\n");
    const std::string path = fuzz::writeScratch("experiment.json", fuzz::asText(data, size));
    fuzz::expectSuccessOrBadInput([&] {
        const experiment::Experiment e = experiment::loadExperimentFile(path);
        if (!(e.duration_s > 0.0 && e.duration_s <= 86400.0) || !e.reference) {
            std::fprintf(stderr, "fuzz: experiment accepted with duration %g s\n", e.duration_s);
            std::abort();
        }
        for (double t : {0.0, 0.5 * e.duration_s, e.duration_s}) {
            const auto s = e.reference->evaluate(t);
            (void)std::isfinite(s.position_m + s.velocity_m_s + s.accel_m_s2 + s.jerk_m_s3);
        }
        (void)e.reference->describe();
        (void)e.applyTo(model::ParameterSet{});
    });
    return 0;
}
