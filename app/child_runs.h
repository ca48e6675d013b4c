// Runs of this program as child processes (`caldem run`, `caldem generate`,
// `caldem analyze`), as `caldem batch` does: a crash or a failed run of one
// never stops the others. `caldem sweep`, `calibrate` and `validate` run
// their variants, evaluations and cases through it, N at a time.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace caldem::app {

// Starts `caldem ARGS...` (this program) with its stdout and stderr into
// `log`; returns its pid, or -1 when it could not start.
int spawn_caldem(const std::vector<std::string>& args, const std::string& log);

// Runs `caldem ARGS...` with its stdout and stderr into `log` and waits for
// it. Returns its exit code, 128 + the signal when it was killed, 127 when it
// could not start.
int run_caldem(const std::vector<std::string>& args, const std::string& log);

// Sends SIGINT to every child run_caldem is waiting for; safe in a signal
// handler (the pids sit in a fixed table of atomics).
void interrupt_children();

// The last line a log file ends with (a progress line's last state).
std::string last_log_line(const std::string& file);
// Why a run in `dir` did not finish: its summary.json's error (a stopped run's
// log ends with the files it wrote), else the last line of its log.
std::string stop_reason(const std::string& dir, const std::string& log);

// Calls task(k) for k in [0, n) on `jobs` threads, each taking the next
// index when it is free; `done(k)` is called under a lock as each ends.
void for_each_parallel(size_t n, int jobs, const std::function<void(size_t)>& task,
                       const std::function<void(size_t)>& done);

// OpenMP threads for each of `jobs` runs side by side: the cores shared out.
int threads_per_job(int jobs);

// "1m20s", "2h05m", "14s".
std::string clock_text(double seconds);

}  // namespace caldem::app
