// One job at a time on a thread of its own: start() hands a job over, wait() returns once it is
// done and rethrows what it threw. The correlator sums a batch on it while the caller samples the
// next one (correlator.hpp); the job alone decides what is computed, so a result never depends on
// which thread ran it.
//
// Deferred (for tests): no thread; a job runs on the caller's thread only when the next one is
// handed over or wait() is called. That is the latest a helper thread could finish it, so whatever
// the caller wrote meanwhile is in memory before the job reads: the worst case of a real thread,
// made deterministic.
#pragma once

#include <pthread.h>

#include <condition_variable>
#include <csignal>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>

namespace edmd {

class BackgroundTask {
public:
    explicit BackgroundTask(bool deferred = false) : deferred_(deferred) {
        if (deferred_) return;
        // The thread starts with the signals that ask a run to save and stop blocked (it inherits the
        // mask it is made under), so that their handler always runs on the caller's thread, the one
        // that reads the flag it sets.
        sigset_t stop_signals, before;
        sigemptyset(&stop_signals);
        for (int signal : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2}) sigaddset(&stop_signals, signal);
        pthread_sigmask(SIG_BLOCK, &stop_signals, &before);
        thread_ = std::thread([this] { serve(); });
        pthread_sigmask(SIG_SETMASK, &before, nullptr);
    }
    BackgroundTask(const BackgroundTask&) = delete;
    BackgroundTask& operator=(const BackgroundTask&) = delete;
    // Finishes the job in hand, then ends the thread.
    ~BackgroundTask() {
        if (deferred_) return;  // a job never asked for is dropped with its owner
        {
            const std::lock_guard<std::mutex> lock(mutex_);
            stopping_ = true;
        }
        changed_.notify_all();
        thread_.join();
    }

    // Waits for the job before, then hands this one over.
    void start(std::function<void()> job) {
        wait();
        if (deferred_) {
            job_ = std::move(job);
            return;
        }
        {
            const std::lock_guard<std::mutex> lock(mutex_);
            job_ = std::move(job);
            busy_ = true;
        }
        changed_.notify_all();
    }

    void wait() {
        if (deferred_) {
            if (job_) std::exchange(job_, nullptr)();
            return;
        }
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [this] { return !busy_; });
        if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    }

private:
    void serve() {
        std::unique_lock<std::mutex> lock(mutex_);
        for (;;) {
            changed_.wait(lock, [this] { return busy_ || stopping_; });
            if (!busy_) return;  // stopping, and nothing left to do
            std::function<void()> job = std::move(job_);
            lock.unlock();
            std::exception_ptr error;
            try {
                job();
            } catch (...) {
                error = std::current_exception();
            }
            lock.lock();
            error_ = error;
            busy_ = false;
            changed_.notify_all();
        }
    }

    std::mutex mutex_;
    std::condition_variable changed_;
    std::function<void()> job_;
    bool busy_ = false, stopping_ = false;
    std::exception_ptr error_;
    bool deferred_;
    std::thread thread_;  // started in the constructor's body, once every member above is built
};

}  // namespace edmd
