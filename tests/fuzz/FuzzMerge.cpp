// fuzz_merge: sweep shard documents as ehss-cli merge reads them (read, merge, CSV table).
// The input holds one to four shards separated by lines "----".
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "FuzzSupport.h"
#include "experiment/Sweep.h"
#include "model/JsonFile.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace ehss;
    const std::string_view text = fuzz::asText(data, size);
    std::vector<std::string> paths;
    for (std::size_t begin = 0; begin <= text.size() && paths.size() < 4;) {
        const std::size_t sep = text.find("\n----\n", begin);
        const std::string_view part = text.substr(begin, sep == std::string_view::npos ? sep : sep - begin);
        paths.push_back(fuzz::writeScratch("shard" + std::to_string(paths.size()) + ".json", part));
        if (sep == std::string_view::npos) break;
        begin = sep + 6;
    }
    fuzz::expectSuccessOrBadInput([&] {
        std::vector<nlohmann::json> docs;
        for (const auto& p : paths) docs.push_back(model::readJsonFile(p, "sweep document"));
        const nlohmann::json merged = experiment::mergeSweepDocuments(docs, paths);
        std::vector<std::string> keys;
        for (const auto& k : merged.at("sweep").value("params", nlohmann::json::array())) {
            keys.push_back(k.at("key").get<std::string>());
        }
        std::string csv = experiment::sweepCsvHeader(keys);
        for (const auto& p : merged.at("points")) csv += experiment::sweepCsvRow(keys, p);
        (void)merged.dump(2);
    });
    return 0;
}
