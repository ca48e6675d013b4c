#include "app/child_runs.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

extern char** environ;

namespace caldem::app {

namespace fs = std::filesystem;

namespace {
std::atomic<pid_t> running_children[256];

void remember(pid_t pid, bool add) {
  for (std::atomic<pid_t>& slot : running_children) {
    pid_t expected = add ? 0 : pid;
    if (slot.compare_exchange_strong(expected, add ? pid : 0)) return;
  }
}
}  // namespace

void interrupt_children() {
  for (std::atomic<pid_t>& slot : running_children) {
    const pid_t pid = slot.load();
    if (pid > 0) kill(pid, SIGINT);
  }
}

int spawn_caldem(const std::vector<std::string>& args, const std::string& log) {
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  std::vector<std::string> argv_s = {self};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, self.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

int run_caldem(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = spawn_caldem(args, log);
  if (pid < 0) return 127;
  remember(pid, true);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) {
      remember(pid, false);
      return 127;
    }
  remember(pid, false);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string last_log_line(const std::string& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line)) {
    const size_t cr = line.rfind('\r');
    if (cr != std::string::npos) line = line.substr(cr + 1);
    if (line.find_first_not_of(" \t") != std::string::npos) last = line;
  }
  return last;
}

std::string stop_reason(const std::string& dir, const std::string& log) {
  std::ifstream in(fs::path(dir) / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
  if (summary.is_object() && summary.contains("error") && summary["error"].is_string())
    return summary["error"].get<std::string>();
  return last_log_line(log);
}

void for_each_parallel(size_t n, int jobs, const std::function<void(size_t)>& task,
                       const std::function<void(size_t)>& done) {
  std::atomic<size_t> next{0};
  std::mutex lock;
  auto worker = [&]() {
    for (size_t k = next++; k < n; k = next++) {
      task(k);
      std::lock_guard<std::mutex> guard(lock);
      done(k);
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::max(1, jobs) && static_cast<size_t>(j) < n; ++j) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
}

int threads_per_job(int jobs) {
  return std::max(1, static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)) / std::max(1, jobs));
}

std::string clock_text(double seconds) {
  char buf[32];
  const long s = static_cast<long>(seconds + 0.5);
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else if (s >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%lds", s);
  return buf;
}

}  // namespace caldem::app
