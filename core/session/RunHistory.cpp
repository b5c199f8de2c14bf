#include "session/RunHistory.h"

#include <algorithm>

namespace ehss::session {

std::string RunRecord::describe() const {
    std::string d = label + ": " + experiment.id + ", " + controller + ", " + backend;
    if (result && !result->complete) d += " (incomplete: " + result->incompleteReason + ")";
    return d;
}

RunRecord& RunHistory::add(std::unique_ptr<RunRecord> run) {
    run->id = nextId_++;
    if (run->label.empty()) run->label = "run " + std::to_string(run->id);
    runs_.push_back(std::move(run));
    while (runs_.size() > kMaxRuns) runs_.pop_front();
    return *runs_.back();
}

RunRecord* RunHistory::find(int id) {
    for (auto& r : runs_) {
        if (r->id == id) return r.get();
    }
    return nullptr;
}

const RunRecord* RunHistory::find(int id) const { return const_cast<RunHistory*>(this)->find(id); }

bool RunHistory::remove(int id) {
    const auto it = std::find_if(runs_.begin(), runs_.end(), [id](const auto& r) { return r->id == id; });
    if (it == runs_.end()) return false;
    runs_.erase(it);
    return true;
}

std::size_t RunHistory::unexportedCount() const {
    return static_cast<std::size_t>(
        std::count_if(runs_.begin(), runs_.end(), [](const auto& r) { return r->hasSamples() && !r->exported; }));
}

}  // namespace ehss::session
