#pragma once
// Starts programs, restarts the ones that die (with backoff), and stops them
// all: the process part of slat-team, apart from what a team is.
#include <sys/types.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "slat/core/time.hpp"

namespace slat::team {

struct ChildSpec {
  std::string name;               // e.g. "motion-1-2", also its log file's name
  std::vector<std::string> argv;  // argv[0] is the program's path
  bool restart = true;            // false: its exit ends the run (the sim)
};

struct Backoff {
  core::Nanoseconds first = 500 * core::kNanosPerMilli;
  core::Nanoseconds max = 8 * core::kNanosPerSecond;
  /// A child that ran this long before dying starts again from `first`.
  core::Nanoseconds healthy_after = 10 * core::kNanosPerSecond;
};

class Supervisor {
 public:
  Supervisor(std::filesystem::path log_dir, Backoff backoff = {});
  ~Supervisor();  // stops whatever still runs

  void start(ChildSpec spec);
  /// Reaps exits, restarts what is due. Returns false once a child with
  /// restart = false has exited (the run is over).
  bool poll();
  /// SIGTERM to all, SIGKILL to those still running after grace.
  void stop_all(core::Nanoseconds grace = 5 * core::kNanosPerSecond);

  struct Stats {
    std::string name;
    int starts = 0;
    int last_status = -1;  // as the shell shows it: 128 + signal if killed
  };
  std::vector<Stats> stats() const;
  /// The exit status of the child that ended the run (-1 if none did).
  int final_status() const { return final_status_; }
  /// Called for every event worth a line in the log ("motion-1-1 died ...").
  std::function<void(const std::string&)> on_event;

 private:
  struct Child {
    ChildSpec spec;
    pid_t pid = -1;
    int starts = 0;
    int last_status = -1;
    core::Nanoseconds started_ns = 0;
    core::Nanoseconds restart_at_ns = 0;  // 0: running or not due
    core::Nanoseconds backoff_ns = 0;
  };
  void launch(Child& c);
  void handle_exit(Child& c, int raw_status);
  void say(const std::string& line);

  std::filesystem::path log_dir_;
  Backoff backoff_;
  std::vector<Child> children_;
  int final_status_ = -1;
  bool over_ = false;
};

}  // namespace slat::team
