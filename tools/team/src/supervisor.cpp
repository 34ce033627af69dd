#include "supervisor.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace slat::team {

namespace {

int shell_status(int raw) { return WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw); }

std::string describe(int status) {
  if (status > 128) return "killed by signal " + std::to_string(status - 128);
  return "exited with status " + std::to_string(status);
}

}  // namespace

Supervisor::Supervisor(std::filesystem::path log_dir, Backoff backoff)
    : log_dir_(std::move(log_dir)), backoff_(backoff) {
  std::filesystem::create_directories(log_dir_);
}

Supervisor::~Supervisor() { stop_all(2 * core::kNanosPerSecond); }

void Supervisor::say(const std::string& line) {
  if (on_event) on_event(line);
}

void Supervisor::start(ChildSpec spec) {
  Child c;
  c.spec = std::move(spec);
  c.backoff_ns = backoff_.first;
  children_.push_back(std::move(c));
  launch(children_.back());
}

void Supervisor::launch(Child& c) {
  const auto log = log_dir_ / (c.spec.name + ".log");
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + log.string() + ": " + std::strerror(errno));
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed: " + std::string(std::strerror(errno)));
  if (pid == 0) {
    // The team must not outlive its launcher, even when it is SIGKILLed.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(1);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    setpgid(0, 0);  // Ctrl-C on the terminal goes to slat-team, which stops the team in order
    std::vector<char*> args;
    for (auto& a : c.spec.argv) args.push_back(a.data());
    args.push_back(nullptr);
    execv(args[0], args.data());
    std::fprintf(stderr, "cannot start %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  ::close(fd);
  c.pid = pid;
  ++c.starts;
  c.started_ns = core::monotonic_ns();
  c.restart_at_ns = 0;
  say((c.starts == 1 ? "started " : "restarted ") + c.spec.name + " (pid " + std::to_string(pid) +
      ")");
}

void Supervisor::handle_exit(Child& c, int raw_status) {
  c.pid = -1;
  c.last_status = shell_status(raw_status);
  if (!c.spec.restart) {
    say(c.spec.name + " " + describe(c.last_status) + ": the run is over");
    final_status_ = c.last_status;
    over_ = true;
    return;
  }
  const core::Nanoseconds now = core::monotonic_ns();
  if (now - c.started_ns >= backoff_.healthy_after) c.backoff_ns = backoff_.first;
  c.restart_at_ns = now + c.backoff_ns;
  say(c.spec.name + " " + describe(c.last_status) + "; restarting in " +
      std::to_string(static_cast<double>(c.backoff_ns) * 1e-9).substr(0, 4) + " s");
  c.backoff_ns = std::min(c.backoff_ns * 2, backoff_.max);
}

bool Supervisor::poll() {
  while (true) {
    int raw = 0;
    const pid_t pid = waitpid(-1, &raw, WNOHANG);
    if (pid <= 0) break;
    for (auto& c : children_) {
      if (c.pid == pid) handle_exit(c, raw);
    }
  }
  const core::Nanoseconds now = core::monotonic_ns();
  for (auto& c : children_) {
    if (!over_ && c.pid < 0 && c.restart_at_ns != 0 && now >= c.restart_at_ns) launch(c);
  }
  return !over_;
}

void Supervisor::stop_all(core::Nanoseconds grace) {
  over_ = true;
  for (auto& c : children_) {
    if (c.pid > 0) kill(c.pid, SIGTERM);
  }
  const core::Nanoseconds deadline = core::monotonic_ns() + grace;
  auto running = [&] {
    return std::any_of(children_.begin(), children_.end(), [](const Child& c) { return c.pid > 0; });
  };
  while (running() && core::monotonic_ns() < deadline) {
    int raw = 0;
    const pid_t pid = waitpid(-1, &raw, WNOHANG);
    if (pid > 0) {
      for (auto& c : children_) {
        if (c.pid == pid) {
          c.pid = -1;
          c.last_status = shell_status(raw);
        }
      }
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  for (auto& c : children_) {
    if (c.pid <= 0) continue;
    say(c.spec.name + " did not stop in time: SIGKILL");
    kill(c.pid, SIGKILL);
    int raw = 0;
    waitpid(c.pid, &raw, 0);
    c.pid = -1;
    c.last_status = shell_status(raw);
  }
}

std::vector<Supervisor::Stats> Supervisor::stats() const {
  std::vector<Stats> out;
  for (const auto& c : children_) out.push_back({c.spec.name, c.starts, c.last_status});
  return out;
}

}  // namespace slat::team
