#pragma once
// Starting the real programs from a test: fork + exec with the output captured.
#include <sys/types.h>

#include <string>
#include <vector>

namespace slat::test {

class ChildProcess {
 public:
  /// Starts argv[0] (a path) with its stdout and stderr going to pipes.
  explicit ChildProcess(std::vector<std::string> argv);
  ~ChildProcess();  // kills and reaps a child that is still running
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  void kill(int signal);
  /// Waits for the exit and returns the status as the shell shows it
  /// (128 + signal for a killed child). Reads the rest of the output.
  int wait();
  bool running();
  const std::string& out() const { return out_; }
  const std::string& err() const { return err_; }
  /// Reads what is available on stdout without blocking longer than timeout_ms.
  std::string read_out_line(int timeout_ms);

 private:
  void drain(bool until_eof);
  pid_t pid_ = -1;
  int out_fd_ = -1;
  int err_fd_ = -1;
  int status_ = -1;
  std::string out_;
  std::string err_;
  std::string pending_;
};

/// Runs a program to its end: {exit status, stdout, stderr}.
struct RunResult {
  int status;
  std::string out;
  std::string err;
};
RunResult run_program(std::vector<std::string> argv);

/// Path of a program built into the bin folder.
std::string program(const std::string& name);

}  // namespace slat::test
