#pragma once
// The one worker pool of the project: sweeps, the paper table and the alpha explorer run their
// independent simulations through runJobs(). N jobs run on J threads (the calling thread is one
// of them); job i writes its result into slot i of the caller's own storage, so the results
// are the same whatever J is. Jobs are handed out in index order; a set stop flag (SIGINT, a
// Cancel button) starts no new job and lets the running ones finish.
//
// No exception leaves a worker thread (std::terminate would kill the process): a job that
// throws is reported as failed with its message, the other jobs go on. onJobDone is called
// once per finished or failed job, serialised, in completion order; an exception it throws
// marks that job failed with the callback's message and stops the pool (no new job starts).
#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace ehss::experiment {

enum class JobState { NotRun, Done, Failed };

struct JobOutcome {
    JobState state = JobState::NotRun;
    std::string error;  // Failed: what() of the exception ("unknown exception" if not std::exception)
};

struct WorkerPoolOptions {
    int jobs = 1;                             // threads, clamped to [1, number of jobs]
    const std::atomic<bool>* stop = nullptr;  // set: no new job starts
    // Called with the job index, its outcome and the number of jobs ended so far.
    std::function<void(std::size_t index, const JobOutcome& outcome, std::size_t ended)> onJobDone;
};

// Runs job(0) ... job(count - 1); returns one outcome per job, in index order.
std::vector<JobOutcome> runJobs(std::size_t count, const std::function<void(std::size_t index)>& job,
                                const WorkerPoolOptions& options);

// The message of the exception being handled (call only inside a catch block).
std::string currentExceptionMessage();

}  // namespace ehss::experiment
