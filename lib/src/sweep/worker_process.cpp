#include "sweep/worker_process.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>

#include "sweep/worker_protocol.hpp"
#include "tcbench/error.hpp"

extern char** environ;

namespace tcbench::detail {
namespace {

// The worker finds its socket here (sweep/worker.hpp).
constexpr int kWorkerFd = 3;

std::string describe(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = strsignal(sig);
    return fmt::format("was killed by signal {} ({})", sig, name != nullptr ? name : "unknown");
  }
  if (WIFEXITED(status)) return fmt::format("exited with code {}", WEXITSTATUS(status));
  return fmt::format("ended with wait status {}", status);
}

// Spawn attributes of a worker: a process group of its own, no blocked and no caught signals.
struct SpawnAttributes {
  posix_spawnattr_t attr{};
  posix_spawn_file_actions_t actions{};
  SpawnAttributes(int child_fd) {
    posix_spawnattr_init(&attr);
    posix_spawn_file_actions_init(&actions);
    sigset_t none, all;
    sigemptyset(&none);
    sigfillset(&all);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setsigdefault(&attr, &all);
    posix_spawnattr_setpgroup(&attr, 0);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    posix_spawn_file_actions_adddup2(&actions, child_fd, kWorkerFd);
  }
  ~SpawnAttributes() {
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
  }
  SpawnAttributes(const SpawnAttributes&) = delete;
  SpawnAttributes& operator=(const SpawnAttributes&) = delete;
};

}  // namespace

WorkerProcess::WorkerProcess(const std::vector<std::string>& command) {
  if (command.empty()) throw Error("worker process: no command");
  int sv[2];
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
    throw Error(fmt::format("cannot create a socket for a worker process: {}", std::strerror(errno)));
  fd_ = sv[0];
  // The child's end above the standard descriptors, so that dup2 onto 3 never meets itself (and
  // clears close-on-exec on the copy); the original stays close-on-exec.
  const int child_fd = fcntl(sv[1], F_DUPFD_CLOEXEC, 10);
  ::close(sv[1]);
  if (child_fd < 0) {
    ::close(fd_);
    throw Error(fmt::format("cannot create a socket for a worker process: {}", std::strerror(errno)));
  }
  std::vector<char*> argv;
  for (const auto& a : command) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  int rc = 0;
  {
    const SpawnAttributes spawn(child_fd);
    rc = posix_spawn(&pid_, command[0].c_str(), &spawn.actions, &spawn.attr, argv.data(), environ);
  }
  ::close(child_fd);
  if (rc != 0) {
    ::close(fd_);
    throw Error(fmt::format("cannot start a worker process ({}): {}", command[0], std::strerror(rc)));
  }
}

WorkerProcess::~WorkerProcess() {
  if (fd_ >= 0) ::close(fd_);
  if (!alive() || pid_ <= 0) return;
  int status = 0;
  for (int i = 0; i < 100; ++i) {
    if (waitpid(pid_, &status, WNOHANG) == pid_) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid_, SIGKILL);
  waitpid(pid_, &status, 0);
}

void WorkerProcess::reap(const std::string& how) {
  int status = 0;
  pid_t got = -1;
  do {
    got = waitpid(pid_, &status, 0);
  } while (got < 0 && errno == EINTR);
  failure_ = how.empty()
                 ? fmt::format("worker process {} {}", pid_, got == pid_ ? describe(status) : "vanished")
                 : how;
}

std::optional<std::string> WorkerProcess::call(const std::string& request, double timeout_s) {
  if (!alive()) return std::nullopt;
  if (!send_line(fd_, request)) {  // the worker is gone
    reap("");
    return std::nullopt;
  }
  return receive(timeout_s);
}

std::optional<std::string> WorkerProcess::receive(double timeout_s) {
  if (!alive()) return std::nullopt;
  using Clock = std::chrono::steady_clock;
  const bool limited = std::isfinite(timeout_s);
  const auto deadline = limited ? Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                     std::chrono::duration<double>(timeout_s))
                                : Clock::time_point::max();
  char chunk[65536];
  while (true) {
    if (const auto end = buffer_.find('\n'); end != std::string::npos) {
      std::string answer = buffer_.substr(0, end);
      buffer_.erase(0, end + 1);
      return answer;
    }
    int wait_ms = -1;
    if (limited) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      wait_ms = static_cast<int>(std::clamp<long long>(left, 0, 60'000));
    }
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, wait_ms);
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) {
      if (Clock::now() < deadline) continue;
      kill(pid_, SIGKILL);
      reap(
          fmt::format("worker process {} ran past its deadline of {:.0f} s and was killed", pid_, timeout_s));
      return std::nullopt;
    }
    const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      reap("");
      return std::nullopt;
    }
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

}  // namespace tcbench::detail
