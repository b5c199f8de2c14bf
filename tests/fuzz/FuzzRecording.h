#pragma once
// fuzz_recording_csv and fuzz_recording_mat: a recording as ehss-cli replay reads it (the
// reader, then the paper-style energies of every lane), written to a file with the extension
// that picks the format.
#include "FuzzSupport.h"
#include "io/Replay.h"

namespace ehss::fuzz {

inline int replayInput(const char* extension, const std::uint8_t* data, std::size_t size) {
    const std::string path = writeScratch(std::string("recording") + extension, asText(data, size));
    expectSuccessOrBadInput([&] {
        const io::ReplayResult r = io::replayRecording(path);
        (void)io::toJson(r).dump();
        (void)io::formatReplay(r);
    });
    return 0;
}

}  // namespace ehss::fuzz
