#pragma once
// Runs engine work on a worker thread with the GIL released, while the calling (Python) thread
// polls PyErr_CheckSignals every 50 ms: Ctrl-C (KeyboardInterrupt) sets the stop flag the
// engine watches (runSimulation's stop, SweepOptions::stop), waits for the worker to end
// cleanly and re-raises. An exception from the work is rethrown on the calling thread, so
// std::invalid_argument reaches Python as ValueError with its message.
#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <future>
#include <thread>

#include <pybind11/pybind11.h>

namespace ehss::python {

// Call with the GIL held. work must not touch Python objects.
inline void runInterruptible(const std::function<void(const std::atomic<bool>& stop)>& work) {
    namespace py = pybind11;
    std::atomic<bool> stop{false};
    std::promise<void> done;
    std::future<void> finished = done.get_future();
    std::thread worker([&] {
        try {
            work(stop);
            done.set_value();
        } catch (...) {
            done.set_exception(std::current_exception());
        }
    });
    bool interrupted = false;
    {
        py::gil_scoped_release release;
        while (finished.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
            if (interrupted) continue;
            py::gil_scoped_acquire acquire;
            if (PyErr_CheckSignals() != 0) {
                interrupted = true;  // the Python error stays set until we raise it below
                stop.store(true);
            }
        }
        worker.join();
    }
    if (interrupted) throw py::error_already_set();
    finished.get();  // rethrows the work's exception
}

}  // namespace ehss::python
