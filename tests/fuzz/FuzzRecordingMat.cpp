// fuzz_recording_mat: a MAT recording (ehss-cli run --record FILE.mat) read by replay through
// matio.
#include "FuzzRecording.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return ehss::fuzz::replayInput(".mat", data, size);
}
