// fuzz_recording_csv: a CSV recording (ehss-cli run --record FILE.csv) read by replay.
#include "FuzzRecording.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return ehss::fuzz::replayInput(".csv", data, size);
}
