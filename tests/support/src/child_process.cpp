#include "slat/testing/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>

#ifndef SLAT_BINARY_DIR
#error "SLAT_BINARY_DIR must name the folder of the built programs"
#endif

namespace slat::test {

ChildProcess::ChildProcess(std::vector<std::string> argv) {
  int out[2];
  int err[2];
  if (pipe2(out, O_CLOEXEC) != 0 || pipe2(err, O_CLOEXEC) != 0) {
    throw std::runtime_error("pipe failed");
  }
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    dup2(out[1], STDOUT_FILENO);
    dup2(err[1], STDERR_FILENO);
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  close(out[1]);
  close(err[1]);
  out_fd_ = out[0];
  err_fd_ = err[0];
}

ChildProcess::~ChildProcess() {
  if (status_ < 0 && pid_ > 0) {
    ::kill(pid_, SIGKILL);
    wait();
  }
  if (out_fd_ >= 0) close(out_fd_);
  if (err_fd_ >= 0) close(err_fd_);
}

void ChildProcess::kill(int signal) {
  if (status_ < 0) ::kill(pid_, signal);
}

void ChildProcess::drain(bool until_eof) {
  pollfd fds[2] = {{out_fd_, POLLIN, 0}, {err_fd_, POLLIN, 0}};
  bool open[2] = {out_fd_ >= 0, err_fd_ >= 0};
  while (open[0] || open[1]) {
    const int ready = poll(fds, 2, until_eof ? 1000 : 0);
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) {
      if (until_eof) continue;
      return;
    }
    for (int i = 0; i < 2; ++i) {
      if (!open[i] || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[4096];
      const ssize_t n = read(fds[i].fd, buf, sizeof buf);
      if (n <= 0) {
        open[i] = false;
        fds[i].fd = -1;
        continue;
      }
      (i == 0 ? pending_ : err_).append(buf, static_cast<std::size_t>(n));
    }
    if (!until_eof) return;
  }
}

int ChildProcess::wait() {
  if (status_ >= 0) return status_;
  drain(true);
  out_ += pending_;
  pending_.clear();
  int raw = 0;
  while (waitpid(pid_, &raw, 0) < 0 && errno == EINTR) {
  }
  status_ = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  return status_;
}

bool ChildProcess::running() {
  if (status_ >= 0) return false;
  int raw = 0;
  const pid_t r = waitpid(pid_, &raw, WNOHANG);
  if (r == 0) return true;
  drain(true);
  out_ += pending_;
  pending_.clear();
  status_ = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  return false;
}

std::string ChildProcess::read_out_line(int timeout_ms) {
  for (int waited = 0; waited <= timeout_ms; waited += 10) {
    const auto nl = pending_.find('\n');
    if (nl != std::string::npos) {
      std::string line = pending_.substr(0, nl);
      out_ += pending_.substr(0, nl + 1);
      pending_.erase(0, nl + 1);
      return line;
    }
    pollfd fd{out_fd_, POLLIN, 0};
    if (poll(&fd, 1, 10) > 0) {
      char buf[4096];
      const ssize_t n = read(out_fd_, buf, sizeof buf);
      if (n > 0) pending_.append(buf, static_cast<std::size_t>(n));
      if (n == 0) break;
    }
  }
  return {};
}

RunResult run_program(std::vector<std::string> argv) {
  ChildProcess child(std::move(argv));
  const int status = child.wait();
  return {status, child.out(), child.err()};
}

std::string program(const std::string& name) { return std::string(SLAT_BINARY_DIR) + "/" + name; }

}  // namespace slat::test
