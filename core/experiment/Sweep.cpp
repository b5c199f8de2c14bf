#include "experiment/Sweep.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "experiment/RunReport.h"
#include "experiment/WorkerPool.h"
#include "model/JsonFile.h"
#include "model/Number.h"
#include "model/PlantProfile.h"
#include "model/SensorModel.h"

namespace ehss::experiment {

namespace {

using model::ParameterError;
using model::formatValue;

constexpr std::size_t kMaxPoints = 100000;
constexpr const char* kSupplies[] = {"fixed", "vspc", "load_sensing"};
constexpr const char* kMetrics[] = {"energy_J", "max_abs_error_m", "mean_abs_error_m", "rms_error_m",
                                    "max_pressure_margin_Pa", "peak_pump_flow_m3_per_s",
                                    "valve_saturation_fraction"};

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t");
    if (b == std::string::npos) return "";
    return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

double number(const std::string& what, const std::string& text) {
    return model::parseNumber<ParameterError>(text, what);
}

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::size_t start = 0;
    for (;;) {
        const auto p = s.find(sep, start);
        out.push_back(s.substr(start, p == std::string::npos ? std::string::npos : p - start));
        if (p == std::string::npos) break;
        start = p + 1;
    }
    return out;
}

void checkInRange(const std::string& key, double v, const std::string& what) {
    const auto& spec = model::ParameterRegistry::instance().spec(key);
    model::ParameterSet probe;
    try {
        probe.set(key, v);
    } catch (const ParameterError& e) {
        throw ParameterError("sweep " + what + ": " + e.what());
    }
    (void)spec;
}

// Deterministic stream per (seed, sample, axis): independent of jobs and shards.
std::uint64_t mix64(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

model::NoiseStream streamFor(std::uint64_t seed, std::size_t sample, std::size_t axis) {
    model::NoiseStream s;
    // Hash (seed, sample, axis) twice so neighbouring samples start far apart.
    s.seed(mix64(mix64(seed + 0x632be59bd9b4e019ULL) ^ mix64(static_cast<std::uint64_t>(sample) * 0xd1b54a32d192ed03ULL +
                                                          static_cast<std::uint64_t>(axis) + 1)));
    return s;
}

double draw(const SweepAxis& ax, model::NoiseStream& s) {
    return ax.kind == SweepAxis::Kind::Normal ? ax.a + ax.b * s.gaussian()
                                              : ax.a + (ax.b - ax.a) * s.uniform();
}

}  // namespace

SweepAxis parseSweepAxis(const std::string& spec) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos || eq == 0) {
        throw ParameterError("--param '" + spec + "': expected KEY=LIST, KEY=START:STOP:STEP, "
                             "KEY=normal(MEAN,SD) or KEY=uniform(LO,HI)");
    }
    SweepAxis ax;
    ax.key = trim(spec.substr(0, eq));
    ax.text = trim(spec.substr(eq + 1));
    const auto& ps = model::ParameterRegistry::instance().spec(ax.key);  // throws if unknown
    const std::string where = "--param " + ax.key;
    const std::string& t = ax.text;
    if (t.empty()) throw ParameterError(where + ": no values given (empty list)");
    auto dist = [&](const char* name) -> bool {
        const std::string n = std::string(name) + "(";
        if (t.rfind(n, 0) != 0) return false;
        if (t.back() != ')') throw ParameterError(where + ": '" + t + "' lacks the closing ')'");
        const auto args = split(t.substr(n.size(), t.size() - n.size() - 1), ',');
        if (args.size() != 2) {
            throw ParameterError(where + ": " + name + " takes two numbers, got '" + t + "'");
        }
        ax.a = number(where, args[0]);
        ax.b = number(where, args[1]);
        return true;
    };
    if (dist("normal")) {
        ax.kind = SweepAxis::Kind::Normal;
        if (!(ax.b > 0.0)) {
            throw ParameterError(where + ": normal(MEAN,SD) needs SD > 0, got " + formatValue(ax.b) + " " + ps.unit);
        }
        checkInRange(ax.key, ax.a, "normal mean");
        return ax;
    }
    if (dist("uniform")) {
        ax.kind = SweepAxis::Kind::Uniform;
        if (!(ax.b > ax.a)) {
            throw ParameterError(where + ": uniform(LO,HI) needs LO < HI, got LO = " + formatValue(ax.a) +
                                 ", HI = " + formatValue(ax.b) + " " + ps.unit);
        }
        checkInRange(ax.key, ax.a, "uniform LO");
        checkInRange(ax.key, ax.b, "uniform HI");
        return ax;
    }
    if (t.find('(') != std::string::npos) {
        throw ParameterError(where + ": unknown distribution '" + t + "'; allowed normal(MEAN,SD), uniform(LO,HI)");
    }
    if (t.find(':') != std::string::npos) {
        const auto parts = split(t, ':');
        if (parts.size() != 3) throw ParameterError(where + ": range '" + t + "' must be START:STOP:STEP");
        const double a = number(where + " START", parts[0]);
        const double b = number(where + " STOP", parts[1]);
        const double st = number(where + " STEP", parts[2]);
        if (st == 0.0) throw ParameterError(where + ": STEP is zero in '" + t + "'");
        if ((b - a) * st < 0.0) {
            throw ParameterError(where + ": STEP " + formatValue(st) + " has the wrong sign for START " +
                                 formatValue(a) + " -> STOP " + formatValue(b) + " (empty range)");
        }
        const double n = std::floor((b - a) / st + 1e-9);
        if (n + 1 > static_cast<double>(kMaxPoints)) {
            throw ParameterError(where + ": range '" + t + "' has more than 100000 points");
        }
        for (long i = 0; i <= static_cast<long>(n); ++i) {
            // Round to 12 significant digits so 0.5 + 9 * 0.05 prints as 0.95.
            const double v = a + static_cast<double>(i) * st;
            ax.values.push_back(std::stod(formatValue(std::round(v * 1e12) / 1e12)));
        }
    } else {
        for (const auto& item : split(t, ',')) {
            if (trim(item).empty()) throw ParameterError(where + ": empty item in list '" + t + "'");
            ax.values.push_back(number(where, item));
        }
    }
    for (double v : ax.values) checkInRange(ax.key, v, "value");
    return ax;
}

void parseShard(const std::string& text, int& index, int& count) {
    const auto slash = text.find('/');
    auto bad = [&]() {
        return ParameterError("--shard '" + text + "': expected I/N with whole numbers 1 <= I <= N <= 10000");
    };
    if (slash == std::string::npos) throw bad();
    double i = 0, n = 0;
    try {
        i = number("--shard", text.substr(0, slash));
        n = number("--shard", text.substr(slash + 1));
    } catch (const ParameterError&) {
        throw bad();
    }
    if (std::floor(i) != i || std::floor(n) != n || i < 1 || n < 1 || i > n || n > 10000) throw bad();
    index = static_cast<int>(i);
    count = static_cast<int>(n);
}

bool SweepSpec::monteCarlo() const {
    return !axes.empty() && axes.front().kind != SweepAxis::Kind::List;
}

std::size_t SweepSpec::totalPoints() const {
    if (axes.empty()) return 0;
    if (monteCarlo()) return static_cast<std::size_t>(samples);
    std::size_t n = 1;
    for (const auto& a : axes) n *= a.values.size();
    return n;
}

void SweepSpec::validate() const {
    if (axes.empty()) throw ParameterError("sweep: at least one --param KEY=... is required");
    std::set<std::string> keys;
    for (const auto& a : axes) {
        if (!keys.insert(a.key).second) throw ParameterError("sweep: parameter '" + a.key + "' is swept twice");
        if ((a.kind == SweepAxis::Kind::List) != !monteCarlo()) {
            throw ParameterError("sweep: cannot mix grid values and distributions ('" + a.key + "=" + a.text +
                                 "'); sweep either a grid or a Monte Carlo sample");
        }
    }
    if (!monteCarlo()) {
        if (axes.size() > 2) {
            throw ParameterError("sweep: a grid sweeps one or two parameters, got " + std::to_string(axes.size()));
        }
        if (samples != 0) throw ParameterError("sweep: --samples is for distributions (normal(...), uniform(...))");
        if (totalPoints() > kMaxPoints) {
            throw ParameterError("sweep: the grid has " + std::to_string(totalPoints()) + " points; at most 100000");
        }
    } else if (samples < 1 || samples > static_cast<int>(kMaxPoints)) {
        throw ParameterError("sweep: Monte Carlo needs --samples N with N in [1, 100000], got " +
                             std::to_string(samples));
    }
    if (shardCount < 1 || shardIndex < 1 || shardIndex > shardCount) {
        throw ParameterError("sweep: shard " + std::to_string(shardIndex) + "/" + std::to_string(shardCount) +
                             " is not I/N with 1 <= I <= N");
    }
}

nlohmann::json SweepSpec::toJson() const {
    nlohmann::json j;
    j["mode"] = monteCarlo() ? "monte_carlo" : "grid";
    for (const auto& a : axes) j["params"].push_back({{"key", a.key}, {"spec", a.text}});
    if (monteCarlo()) {
        j["samples"] = samples;
        j["seed"] = seed;
    }
    j["total_points"] = totalPoints();
    return j;
}

std::vector<SweepPoint> sweepPoints(const SweepSpec& spec, const model::ParameterSet& base) {
    spec.validate();
    std::vector<SweepPoint> pts;
    const std::size_t n = spec.totalPoints();
    pts.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        SweepPoint p;
        p.index = i;
        if (spec.monteCarlo()) {
            for (std::size_t k = 0; k < spec.axes.size(); ++k) {
                const auto& ax = spec.axes[k];
                const auto& ps = model::ParameterRegistry::instance().spec(ax.key);
                auto s = streamFor(spec.seed, i, k);
                double v = draw(ax, s);
                int tries = 0;
                while ((v < ps.min || v > ps.max) && ++tries < 1000) v = draw(ax, s);
                if (v < ps.min || v > ps.max) {
                    throw ParameterError("sweep: " + ax.key + "=" + ax.text + " gives no value inside " +
                                         ps.rangeText() + " in 1000 draws");
                }
                if (ps.integer) v = std::round(v);
                p.values.push_back(v);
            }
        } else {
            std::size_t rest = i;
            // Last axis fastest: points run row by row of the grid.
            std::vector<double> vals(spec.axes.size());
            for (std::size_t k = spec.axes.size(); k-- > 0;) {
                const auto& v = spec.axes[k].values;
                vals[k] = v[rest % v.size()];
                rest /= v.size();
            }
            p.values = vals;
        }
        pts.push_back(std::move(p));
    }
    // Every point must make a valid parameter set (cross-field rules too) before work starts.
    for (const auto& p : pts) {
        model::ParameterSet s = base;
        for (std::size_t k = 0; k < spec.axes.size(); ++k) s.set(spec.axes[k].key, p.values[k]);
        try {
            s.validate();
        } catch (const ParameterError& e) {
            throw ParameterError("sweep point " + std::to_string(p.index) + ": " + e.what());
        }
    }
    return pts;
}

std::vector<SweepPoint> shardPoints(const SweepSpec& spec, const model::ParameterSet& base) {
    std::vector<SweepPoint> all = sweepPoints(spec, base), mine;
    for (auto& p : all) {
        if (p.index % static_cast<std::size_t>(spec.shardCount) == static_cast<std::size_t>(spec.shardIndex - 1)) {
            mine.push_back(std::move(p));
        }
    }
    return mine;
}

nlohmann::json sweepPointJson(const SweepSpec& spec, const SweepPoint& p, const RunResult& r) {
    const nlohmann::json full = toJson(r);
    nlohmann::json j;
    j["index"] = p.index;
    nlohmann::json values = nlohmann::json::object();
    for (std::size_t k = 0; k < spec.axes.size(); ++k) values[spec.axes[k].key] = p.values[k];
    j["values"] = values;
    j["ok"] = r.ok;
    if (!r.ok) j["error"] = r.error;
    for (const char* key : {"supplies", "saving_vs_fixed", "saving_load_sensing_vs_vspc", "paper_style"}) {
        j[key] = full[key];
    }
    return j;
}

std::vector<nlohmann::json> runSweep(const SweepSpec& spec, const RunnerConfig& base,
                                     const sim::IntegratorConfig& integrator,
                                     const SweepOptions& options) {
    const std::vector<SweepPoint> pts = shardPoints(spec, base.params);
    std::vector<nlohmann::json> results(pts.size());
    // A point whose run throws is a failed point (ok false, the message), never a lost process.
    auto failedPoint = [&](std::size_t i, const std::string& message) {
        RunResult r;
        r.experiment = base.experiment.id;
        r.ok = false;
        r.error = message;
        return sweepPointJson(spec, pts[i], r);
    };
    WorkerPoolOptions pool;
    pool.jobs = options.jobs;
    pool.stop = options.stop;
    std::string callbackError;  // onPointDone failed (e.g. a full disk under --csv)
    pool.onJobDone = [&](std::size_t i, const JobOutcome& outcome, std::size_t ended) {
        if (outcome.state == JobState::Failed) results[i] = failedPoint(i, outcome.error);
        try {
            if (options.onPointDone) options.onPointDone(pts[i], results[i], ended, pts.size());
        } catch (...) {
            callbackError = "sweep point " + std::to_string(pts[i].index) + ": " + currentExceptionMessage();
            throw;  // the pool starts no new point
        }
    };
    const std::vector<JobOutcome> outcomes = runJobs(
        pts.size(),
        [&](std::size_t i) {
            RunnerConfig cfg = base;
            for (std::size_t k = 0; k < spec.axes.size(); ++k) cfg.params.set(spec.axes[k].key, pts[i].values[k]);
            cfg.experiment.overrides.clear();  // the base set already holds the experiment's values
            results[i] = sweepPointJson(spec, pts[i], runSimulation(cfg, integrator));
        },
        pool);
    if (!callbackError.empty()) throw std::runtime_error(callbackError);
    std::vector<nlohmann::json> out;
    for (std::size_t i = 0; i < pts.size(); ++i) {
        if (outcomes[i].state != JobState::NotRun) out.push_back(std::move(results[i]));
    }
    return out;
}

namespace {

// A merged point may lack any member (checkShard checks only the types of those it has): the
// const operator[] of a missing key is undefined behaviour (found by fuzz_merge: it aborted).
double metric(const nlohmann::json& point, const char* supply, const char* key, bool& ok) {
    const auto s = point.find("supplies");
    if (s == point.end() || !s->is_object() || !s->contains(supply) || !(*s)[supply].is_object() ||
        !(*s)[supply].contains(key) || !(*s)[supply][key].is_number()) {
        ok = false;
        return 0.0;
    }
    return (*s)[supply][key].get<double>();
}

// Indices of the non-dominated points, sorted by energy. sign = +1 minimise y, -1 maximise.
nlohmann::json front(const std::vector<nlohmann::json>& points, const char* supply, const char* yKey,
                     double sign) {
    struct P { std::size_t index; double e, y; };
    std::vector<P> ps;
    for (const auto& p : points) {
        if (!p.value("ok", false)) continue;
        bool ok = true;
        const double e = metric(p, supply, "energy_J", ok);
        const double y = metric(p, supply, yKey, ok);
        if (ok) ps.push_back({p["index"].get<std::size_t>(), e, sign * y});
    }
    std::sort(ps.begin(), ps.end(), [](const P& a, const P& b) {
        return a.e != b.e ? a.e < b.e : (a.y != b.y ? a.y < b.y : a.index < b.index);
    });
    nlohmann::json out = nlohmann::json::array();
    double best = HUGE_VAL;
    for (const auto& p : ps) {
        if (p.y < best) {
            best = p.y;
            out.push_back({{"index", p.index}, {"energy_J", p.e}, {yKey, sign * p.y}});
        }
    }
    return out;
}

}  // namespace

nlohmann::json paretoSummary(const std::vector<nlohmann::json>& points) {
    nlohmann::json j;
    j["note"] = "non-dominated points per supply: energy vs rms tracking error (both minimised); "
                "energy (minimised) vs max pressure margin (maximised: the reserve the energy buys)";
    for (const char* s : kSupplies) {
        j[s]["energy_vs_tracking_error"] = front(points, s, "rms_error_m", 1.0);
        j[s]["energy_vs_pressure_margin"] = front(points, s, "max_pressure_margin_Pa", -1.0);
    }
    return j;
}

nlohmann::json sweepHeader(const RunnerConfig& base, const sim::IntegratorConfig& integrator) {
    nlohmann::json header;
    header["experiment"] = base.experiment.id;
    header["controller"] = control::controllerName(base.controller);
    header["profile"] = model::describeProfile(base.params);
    header["integrator"] = sim::integratorName(integrator.kind);
    for (const auto k : base.supplies) header["supplies"].push_back(model::supplyName(k));
    header["parameters"] = base.params.toJson();
    return header;
}

nlohmann::json sweepDocument(const SweepSpec& spec, const nlohmann::json& header,
                             std::vector<nlohmann::json> points, bool interrupted) {
    std::sort(points.begin(), points.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
        return a["index"].get<std::size_t>() < b["index"].get<std::size_t>();
    });
    nlohmann::json j = header;
    j["sweep"] = spec.toJson();
    j["shard"] = {{"index", spec.shardIndex}, {"count", spec.shardCount}};
    // Missing: indices of this shard that have no point.
    std::set<std::size_t> have;
    for (const auto& p : points) have.insert(p["index"].get<std::size_t>());
    nlohmann::json missing = nlohmann::json::array();
    for (std::size_t i = 0; i < spec.totalPoints(); ++i) {
        if (i % static_cast<std::size_t>(spec.shardCount) == static_cast<std::size_t>(spec.shardIndex - 1) &&
            !have.count(i)) {
            missing.push_back(i);
        }
    }
    j["interrupted"] = interrupted;
    j["missing"] = missing;
    j["pareto"] = paretoSummary(points);
    j["points"] = std::move(points);
    return j;
}

namespace {

// The keys merge reads from a shard, checked before any is used: errors name the file and the
// JSON pointer of the key.
void checkShard(const nlohmann::json& doc, const std::string& name) {
    auto bad = [&](const std::string& pointer, const std::string& expected, const nlohmann::json& v) {
        throw std::invalid_argument(name + ": " + pointer + " must be " + expected + ", got " +
                                    std::string(v.type_name()) + " " + model::quoteJson(v));
    };
    if (!doc.is_object()) bad("the document", "a JSON object (a sweep document)", doc);
    if (doc.contains("interrupted") && !doc["interrupted"].is_boolean()) {
        bad("/interrupted", "true or false", doc["interrupted"]);
    }
    // Every sweep document has its points (an empty array for a shard that holds none).
    if (!doc.contains("points")) {
        throw std::invalid_argument(name + ": /points is missing (a sweep document holds its points in an array, "
                                           "empty for a shard without any)");
    }
    if (!doc["points"].is_array()) bad("/points", "an array", doc["points"]);
    for (std::size_t i = 0; i < doc["points"].size(); ++i) {
        const auto& p = doc["points"][i];
        const std::string at = "/points/" + std::to_string(i);
        if (!p.is_object()) bad(at, "an object", p);
        if (!p.contains("index") || !p["index"].is_number_unsigned()) {
            bad(at + "/index", "a whole number >= 0", p.contains("index") ? p["index"] : nlohmann::json());
        }
        if (p.contains("ok") && !p["ok"].is_boolean()) bad(at + "/ok", "true or false", p["ok"]);
        for (const char* k : {"supplies", "values", "saving_vs_fixed"}) {
            if (p.contains(k) && !p[k].is_object()) bad(at + "/" + k, "an object", p[k]);
        }
    }
    if (doc.contains("sweep")) {
        const auto& sw = doc["sweep"];
        if (!sw.is_object()) bad("/sweep", "an object", sw);
        // A study has at most kMaxPoints points: a larger count would make merge list missing
        // indices practically forever.
        if (!sw.contains("total_points") || !sw["total_points"].is_number_unsigned() ||
            sw["total_points"].get<std::size_t>() > kMaxPoints) {
            bad("/sweep/total_points", "a whole number in [0, " + std::to_string(kMaxPoints) + "]",
                sw.value("total_points", nlohmann::json()));
        }
        if (sw.contains("params") && !sw["params"].is_array()) bad("/sweep/params", "an array", sw["params"]);
        for (std::size_t i = 0; sw.contains("params") && i < sw["params"].size(); ++i) {
            const auto& k = sw["params"][i];
            if (!k.is_object() || !k.contains("key") || !k["key"].is_string()) {
                bad("/sweep/params/" + std::to_string(i), "an object with a string 'key'", k);
            }
        }
    }
}

}  // namespace

nlohmann::json mergeSweepDocuments(const std::vector<nlohmann::json>& docs,
                                   const std::vector<std::string>& names) {
    if (docs.empty()) throw std::invalid_argument("merge: no input files");
    for (std::size_t f = 0; f < docs.size(); ++f) checkShard(docs[f], names[f]);
    auto identity = [](const nlohmann::json& d) {
        nlohmann::json id = d;
        for (const char* k : {"shard", "points", "pareto", "missing", "interrupted"}) id.erase(k);
        return id;
    };
    const nlohmann::json id0 = identity(docs[0]);
    if (!id0.contains("sweep")) throw std::invalid_argument(names[0] + ": not a sweep document (no 'sweep' key)");
    std::map<std::size_t, nlohmann::json> points;
    bool interrupted = false;
    for (std::size_t f = 0; f < docs.size(); ++f) {
        if (identity(docs[f]) != id0) {
            throw std::invalid_argument("merge: " + names[f] + " is from a different study than " + names[0] +
                                        " (experiment, controller, profile, parameters or sweep differ)");
        }
        interrupted = interrupted || docs[f].value("interrupted", false);
        for (const auto& p : docs[f]["points"]) {
            const std::size_t i = p["index"].get<std::size_t>();
            auto [it, inserted] = points.emplace(i, p);
            if (!inserted && it->second != p) {
                throw std::invalid_argument("merge: point " + std::to_string(i) + " differs between files");
            }
        }
    }
    nlohmann::json sweep = id0["sweep"];
    const std::size_t total = sweep["total_points"].get<std::size_t>();
    std::vector<nlohmann::json> all;
    nlohmann::json missing = nlohmann::json::array();
    for (std::size_t i = 0; i < total; ++i) {
        auto it = points.find(i);
        if (it == points.end()) missing.push_back(i);
        else all.push_back(it->second);
    }
    nlohmann::json j = id0;
    j["shard"] = {{"index", 1}, {"count", 1}, {"merged_files", docs.size()}};
    j["interrupted"] = interrupted;
    j["missing"] = missing;
    j["pareto"] = paretoSummary(all);
    j["points"] = std::move(all);
    return j;
}

std::vector<std::string> sweepKeys(const SweepSpec& spec) {
    std::vector<std::string> k;
    for (const auto& a : spec.axes) k.push_back(a.key);
    return k;
}

std::string sweepCsvHeader(const std::vector<std::string>& keys) {
    std::string h = "index";
    for (const auto& k : keys) h += "," + k;
    for (const char* s : kSupplies) {
        for (const char* m : kMetrics) h += std::string(",") + s + "." + m;
    }
    h += ",saving_vs_fixed.vspc,saving_vs_fixed.load_sensing,ok\n";
    return h;
}

std::string sweepCsvRow(const std::vector<std::string>& keys, const nlohmann::json& p) {
    auto num = [](const nlohmann::json& v) -> std::string {
        if (!v.is_number()) return "";
        char b[32];
        std::snprintf(b, sizeof b, "%.9g", v.get<double>());
        return b;
    };
    // A point read by merge may lack any member (checkShard checks only the types of those it
    // has): a missing one, or a member of a non-object, is an empty cell.
    auto at = [](const nlohmann::json& obj, const std::string& key) -> const nlohmann::json& {
        static const nlohmann::json kNone;
        if (!obj.is_object()) return kNone;
        const auto it = obj.find(key);
        return it == obj.end() ? kNone : *it;
    };
    std::string r = std::to_string(p["index"].get<std::size_t>());
    for (const auto& k : keys) r += "," + num(at(at(p, "values"), k));
    for (const char* s : kSupplies) {
        for (const char* m : kMetrics) r += "," + num(at(at(at(p, "supplies"), s), m));
    }
    r += "," + num(at(at(p, "saving_vs_fixed"), "vspc"));
    r += "," + num(at(at(p, "saving_vs_fixed"), "load_sensing"));
    r += std::string(",") + (p.value("ok", false) ? "1" : "0") + "\n";
    return r;
}

}  // namespace ehss::experiment
