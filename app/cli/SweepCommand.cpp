// ehss-cli sweep / merge: parameter studies (core/experiment/Sweep.h) from the command line.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <iostream>
#include <thread>

#include <nlohmann/json.hpp>

#include "Commands.h"
#include "experiment/RunReport.h"
#include "experiment/Sweep.h"
#include "model/JsonFile.h"
#include "model/Number.h"
#include "model/PlantProfile.h"
#include "session/RunInputs.h"

namespace ehss::cli {

namespace {

const char* kSweepHelp =
    "usage: ehss-cli sweep EXPERIMENT --param KEY=SPEC [--param KEY=SPEC] [options]\n"
    "  --param KEY=LIST|START:STOP:STEP   grid axis (one or two), e.g. vspc.alpha=0.5:1.0:0.05\n"
    "  --param KEY=normal(MEAN,SD)|uniform(LO,HI)   Monte Carlo (any number) with --samples\n"
    "  --samples N --seed S     Monte Carlo sample count and seed (default seed 1)\n"
    "  --controller absmc|smc|pid   --supply fixed|vspc|load_sensing|all   --profile reference|nonideal\n"
    "  --set KEY=VALUE  --params FILE.json   fixed parameters of every point\n"
    "  --jobs N                 parallel runs (default: hardware threads); results do not depend on N\n"
    "  --shard I/N              run only the points with index % N == I-1 (merge with 'ehss-cli merge')\n"
    "  --shard slurm            I and N of this Slurm array task: I = SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN + 1,\n"
    "                           N = SLURM_ARRAY_TASK_COUNT (sbatch --array=0-3 or --array=1-4: shards 1..4 of 4)\n"
    "  --shard slurm/N          the study has N shards, array task ids 0..N-1 are shards 1..N: I = SLURM_ARRAY_TASK_ID + 1\n"
    "                           (re-submit failed tasks with sbatch --array=2,5 and the same slurm/N)\n"
    "  --json                   print one JSON object (points[], pareto) on stdout (default: a table)\n"
    "  --csv FILE               also write the points as a CSV table (rows appear as points finish)\n"
    "  --out FILE.json          also write the JSON document to FILE (rewritten on Ctrl-C)\n"
    "  Ctrl-C stops starting new points; finished points are written and the exit code is 130.\n";

// Slurm's largest array task id (MaxArraySize is at most 4000001).
constexpr long long kMaxSlurmArrayId = 4000000;
// Shards a study may have (experiment::parseShard's limit).
constexpr long long kMaxShards = 10000;

// --shard slurm | slurm/N: the shard of this Slurm array task from the variables sbatch --array
// sets in its environment. "slurm" takes I and N from the array itself, so its ids must be one
// contiguous range (--array=0-3, --array=1-4; not --array=1,3 or 0-6:2). "slurm/N" fixes the
// study's N and reads the array ids as 0-based shard numbers, so a submission of a subset of the
// tasks (re-submitting the failed ones, where SLURM_ARRAY_TASK_COUNT is the subset's size) runs
// exactly those shards. Bad or missing variables are usage errors naming the variable.
void parseSlurmShard(const std::string& text, int& index, int& count) {
    const std::string where = "--shard " + text;
    auto variable = [&](const char* name, long long lo, long long hi) {
        const char* value = std::getenv(name);
        if (value == nullptr) {
            throw UsageError(where + ": " + name + " is not set (run inside a Slurm array job, sbatch --array=0-3)");
        }
        return model::parseWholeNumber<UsageError>(value, where + ": " + name, "", lo, hi);
    };
    if (text == "slurm") {
        const long long id = variable("SLURM_ARRAY_TASK_ID", 0, kMaxSlurmArrayId);
        const long long lo = variable("SLURM_ARRAY_TASK_MIN", 0, kMaxSlurmArrayId);
        const long long hi = variable("SLURM_ARRAY_TASK_MAX", lo, kMaxSlurmArrayId);
        const long long n = variable("SLURM_ARRAY_TASK_COUNT", 1, kMaxShards);
        if (hi - lo + 1 != n) {
            throw UsageError(where + ": the array's task ids " + std::to_string(lo) + ".." + std::to_string(hi) +
                             " are not one contiguous range of SLURM_ARRAY_TASK_COUNT = " + std::to_string(n) +
                             " tasks; submit --array=0-" + std::to_string(n - 1) +
                             ", or give the study's shard count with --shard slurm/N (array ids 0..N-1)");
        }
        if (id < lo || id > hi) {
            throw UsageError(where + ": SLURM_ARRAY_TASK_ID = '" + std::to_string(id) + "' is out of range; allowed [" +
                             std::to_string(lo) + ", " + std::to_string(hi) +
                             "] (SLURM_ARRAY_TASK_MIN..SLURM_ARRAY_TASK_MAX)");
        }
        index = static_cast<int>(id - lo + 1);
        count = static_cast<int>(n);
        return;
    }
    const long long n = model::parseWholeNumber<UsageError>(text.substr(6), where + ": N", "", 1, kMaxShards);
    try {
        index = static_cast<int>(variable("SLURM_ARRAY_TASK_ID", 0, n - 1) + 1);
    } catch (const UsageError& e) {
        throw UsageError(std::string(e.what()) + " (with slurm/N the array task ids 0..N-1 are shards 1..N)");
    }
    count = static_cast<int>(n);
}

std::atomic<bool> gStop{false};
extern "C" void onSigint(int) { gStop.store(true); }

std::string table(const nlohmann::json& doc, const std::vector<std::string>& keys) {
    std::string out;
    char line[512];
    std::snprintf(line, sizeof line, "sweep %s, controller %s, profile %s: %zu points\n",
                  doc.value("experiment", "").c_str(), doc.value("controller", "").c_str(),
                  doc.value("profile", "").c_str(), doc["points"].size());
    out += line;
    std::string h;
    for (const auto& k : keys) {
        std::snprintf(line, sizeof line, "%14s ", k.c_str());
        h += line;
    }
    h += "supply         energy kJ  saved %  max|e| mm mean|e| mm   rms e mm margin bar\n";
    out += h;
    for (const auto& p : doc["points"]) {
        for (const auto& [sname, s] : p["supplies"].items()) {
            std::string r;
            for (const auto& k : keys) {
                std::snprintf(line, sizeof line, "%14.6g ", p["values"][k].get<double>());
                r += line;
            }
            const auto saved = sname == "fixed" ? nlohmann::json(0.0) : p["saving_vs_fixed"].value(sname, nlohmann::json());
            std::snprintf(line, sizeof line, "%-13s %10.3f %8.1f %10.3f %10.3f %10.3f %10.2f\n", sname.c_str(),
                          s["energy_J"].get<double>() / 1e3, saved.is_number() ? 100.0 * saved.get<double>() : 0.0,
                          s["max_abs_error_m"].get<double>() * 1e3, s["mean_abs_error_m"].get<double>() * 1e3,
                          s["rms_error_m"].get<double>() * 1e3,
                          s["max_pressure_margin_Pa"].is_number() ? s["max_pressure_margin_Pa"].get<double>() / 1e5 : 0.0);
            out += r + line;
        }
    }
    if (!doc["missing"].empty()) out += "missing points: " + doc["missing"].dump() + "\n";
    return out;
}

}  // namespace

int runSweepCommand(Args& args) {
    experiment::RunnerConfig cfg;
    sim::IntegratorConfig integ = defaultIntegrator();
    experiment::SweepSpec spec;
    std::string experimentName, profileText, paramsFile, csvPath, outPath;
    std::vector<std::string> sets;
    bool json = false;
    int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    bool seedGiven = false;
    while (!args.empty()) {
        const std::string opt = args.take();
        if (opt == "--help") {
            std::fputs(kSweepHelp, stdout);
            std::fputs(integratorOptionsHelp().c_str(), stdout);
            return 0;
        } else if (opt == "--param") {
            spec.axes.push_back(experiment::parseSweepAxis(args.value(opt)));
        } else if (opt == "--samples") {
            spec.samples = parseInt(opt, args.value(opt), 1, 100000);
        } else if (opt == "--seed") {
            spec.seed = static_cast<std::uint64_t>(parseNumber(opt, args.value(opt), 0, 9.007199254740992e15, ""));
            seedGiven = true;
        } else if (opt == "--jobs") {
            jobs = parseInt(opt, args.value(opt), 1, 256);
        } else if (opt == "--shard") {
            const std::string v = args.value(opt);
            if (v == "slurm" || v.rfind("slurm/", 0) == 0) {
                parseSlurmShard(v, spec.shardIndex, spec.shardCount);
                std::fprintf(stderr, "ehss-cli: sweep: --shard %s: shard %d/%d\n", v.c_str(), spec.shardIndex,
                             spec.shardCount);
            } else {
                experiment::parseShard(v, spec.shardIndex, spec.shardCount);
            }
        } else if (opt == "--json") {
            json = true;
        } else if (opt == "--csv") {
            csvPath = args.value(opt);
        } else if (opt == "--out") {
            outPath = args.value(opt);
        } else if (opt == "--controller") {
            cfg.controller = control::parseControllerKind(args.value(opt));
        } else if (opt == "--supply") {
            cfg.supplies = session::parseSupplies({args.value(opt)});
        } else if (opt == "--profile") {
            profileText = args.value(opt);
            model::parsePlantProfile(profileText);
        } else if (opt == "--set") {
            sets.push_back(args.value(opt));
        } else if (opt == "--params") {
            paramsFile = args.value(opt);
        } else if (parseIntegratorOption(opt, args, integ)) {
        } else if (!opt.empty() && opt[0] == '-') {
            throw UsageError("sweep: unknown option '" + opt + "' (see ehss-cli sweep --help)");
        } else if (experimentName.empty()) {
            experimentName = opt;
        } else {
            throw UsageError("sweep: more than one experiment given ('" + experimentName + "', '" + opt + "')");
        }
    }
    if (experimentName.empty()) throw UsageError("sweep: EXPERIMENT is required (see ehss-cli sweep --help)");
    if (seedGiven && !spec.monteCarlo()) throw UsageError("sweep: --seed is for Monte Carlo (normal(...), uniform(...))");
    session::resolveRunInputs(cfg, experimentName, profileText, paramsFile, sets);
    const model::ParameterSet& params = cfg.params;
    // Validate everything before any work starts: spec, every point, output paths.
    spec.validate();
    const auto points = experiment::shardPoints(spec, params);
    // Opened now (temporary files, renamed whole at the end): a bad path costs no point.
    std::optional<AtomicOutFile> csvSorted, out;
    if (!csvPath.empty()) csvSorted.emplace("--csv", csvPath);
    if (!outPath.empty()) out.emplace("--out", outPath);

    const nlohmann::json header = experiment::sweepHeader(cfg, integ);
    const auto keys = experiment::sweepKeys(spec);

    std::FILE* csv = nullptr;
    if (!csvPath.empty()) {
        csv = std::fopen(csvPath.c_str(), "w");
        if (!csv) throw UsageError("--csv '" + csvPath + "': cannot open for writing");
        std::fputs(experiment::sweepCsvHeader(keys).c_str(), csv);
        std::fflush(csv);
    }
    const bool tty = isatty(STDERR_FILENO) != 0;
    experiment::SweepOptions opts;
    opts.jobs = jobs;
    opts.stop = &gStop;
    opts.onPointDone = [&](const experiment::SweepPoint&, const nlohmann::json& p, std::size_t done, std::size_t total) {
        if (csv) {  // rows in completion order so an interrupted sweep leaves them on disk
            std::fputs(experiment::sweepCsvRow(keys, p).c_str(), csv);
            std::fflush(csv);
        }
        if (tty) {
            const int width = 30;
            const int filled = static_cast<int>(width * done / std::max<std::size_t>(total, 1));
            std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu", filled, "##############################", width - filled, "",
                         done, total);
            if (done == total) std::fputc('\n', stderr);
        }
    };
    struct sigaction sa {};
    sa.sa_handler = onSigint;
    sigemptyset(&sa.sa_mask);
    struct sigaction old {};
    sigaction(SIGINT, &sa, &old);
    std::vector<nlohmann::json> results;
    const auto wall0 = std::chrono::steady_clock::now();
    try {
        results = experiment::runSweep(spec, cfg, integ, opts);
    } catch (...) {
        sigaction(SIGINT, &old, nullptr);
        if (csv) std::fclose(csv);
        throw;
    }
    sigaction(SIGINT, &old, nullptr);
    // Timing on stderr only: stdout stays bit-identical whatever --jobs is.
    std::fprintf(stderr, "ehss-cli: sweep: %zu points, %d jobs, %.3f s wall\n", results.size(), opts.jobs,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count());
    const bool interrupted = gStop.load() && results.size() < points.size();
    if (tty && interrupted) std::fputc('\n', stderr);
    const nlohmann::json doc = experiment::sweepDocument(spec, header, std::move(results), interrupted);
    if (csv) {
        std::fclose(csv);
        std::string text = experiment::sweepCsvHeader(keys);
        for (const auto& p : doc["points"]) text += experiment::sweepCsvRow(keys, p);
        csvSorted->commit(text);  // sorted by index, in place of the rows in completion order
    }
    if (out) out->commit(doc.dump(1) + "\n");
    if (json) std::cout << doc.dump(2) << '\n';
    else std::fputs(table(doc, keys).c_str(), stdout);
    if (interrupted) {
        std::fprintf(stderr, "ehss-cli: sweep interrupted: %zu of %zu points finished and written\n",
                     doc["points"].size(), points.size());
        return 130;
    }
    for (const auto& p : doc["points"]) {
        if (!p.value("ok", false)) {
            std::fprintf(stderr, "ehss-cli: sweep point %zu failed: %s\n", p["index"].get<std::size_t>(),
                         p.value("error", "").c_str());
            return 1;
        }
    }
    return 0;
}

int runMerge(Args& args) {
    std::vector<std::string> files;
    std::string csvPath;
    bool json = false;
    while (!args.empty()) {
        const std::string opt = args.take();
        if (opt == "--help") {
            std::puts("usage: ehss-cli merge SHARD.json... [--json] [--csv FILE]\n"
                      "  merges the JSON documents of 'ehss-cli sweep --shard I/N --json' runs of one study");
            return 0;
        } else if (opt == "--json") {
            json = true;
        } else if (opt == "--csv") {
            csvPath = args.value(opt);
        } else if (!opt.empty() && opt[0] == '-') {
            throw UsageError("merge: unknown option '" + opt + "'");
        } else {
            files.push_back(opt);
        }
    }
    if (files.empty()) throw UsageError("merge: give the shard JSON files to merge");
    std::optional<AtomicOutFile> csv;  // opened now: a bad path costs no reading
    if (!csvPath.empty()) csv.emplace("--csv", csvPath);
    std::vector<nlohmann::json> docs;
    for (const auto& f : files) {
        docs.push_back(model::readJsonFile(f, "sweep document"));
    }
    const nlohmann::json merged = experiment::mergeSweepDocuments(docs, files);
    std::vector<std::string> keys;
    for (const auto& p : merged["sweep"]["params"]) keys.push_back(p["key"].get<std::string>());
    if (!csvPath.empty()) {
        std::string text = experiment::sweepCsvHeader(keys);
        for (const auto& p : merged["points"]) text += experiment::sweepCsvRow(keys, p);
        csv->commit(text);
    }
    if (json) std::cout << merged.dump(2) << '\n';
    else std::fputs(table(merged, keys).c_str(), stdout);
    if (!merged["missing"].empty()) {
        std::fprintf(stderr, "ehss-cli: merge: %zu points missing: %s\n", merged["missing"].size(),
                     merged["missing"].dump().c_str());
        return 1;
    }
    return 0;
}

}  // namespace ehss::cli
