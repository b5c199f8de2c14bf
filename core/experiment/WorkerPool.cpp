#include "experiment/WorkerPool.h"

#include <algorithm>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>

namespace ehss::experiment {

std::string currentExceptionMessage() {
    try {
        throw;
    } catch (const std::exception& e) {
        return e.what();
    } catch (...) {
        return "unknown exception";
    }
}

std::vector<JobOutcome> runJobs(std::size_t count, const std::function<void(std::size_t)>& job,
                                const WorkerPoolOptions& options) {
    std::vector<JobOutcome> outcomes(count);
    std::atomic<std::size_t> next{0};
    std::atomic<bool> halted{false};  // onJobDone failed
    std::mutex mutex;
    std::size_t ended = 0;
    auto worker = [&]() noexcept {
        for (;;) {
            if (halted.load() || (options.stop && options.stop->load())) return;
            const std::size_t i = next.fetch_add(1);
            if (i >= count) return;
            JobOutcome outcome;
            try {
                job(i);
                outcome.state = JobState::Done;
            } catch (...) {
                outcome.state = JobState::Failed;
                outcome.error = currentExceptionMessage();
            }
            try {
                std::lock_guard<std::mutex> lock(mutex);
                outcomes[i] = outcome;
                ++ended;
                if (options.onJobDone) options.onJobDone(i, outcomes[i], ended);
            } catch (...) {
                std::lock_guard<std::mutex> lock(mutex);
                outcomes[i].state = JobState::Failed;
                outcomes[i].error = currentExceptionMessage();
                halted.store(true);
            }
        }
    };
    const int threads = static_cast<int>(std::clamp<std::size_t>(
        static_cast<std::size_t>(std::max(1, options.jobs)), 1, std::max<std::size_t>(count, 1)));
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(threads - 1));
    for (int t = 1; t < threads; ++t) {
        try {
            pool.emplace_back(worker);
        } catch (const std::system_error&) {
            break;  // no more threads from the OS: the ones we have do all the jobs
        }
    }
    worker();
    for (auto& t : pool) t.join();
    return outcomes;
}

}  // namespace ehss::experiment
