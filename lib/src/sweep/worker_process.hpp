#pragma once
// A worker process of a sweep, seen from the parent: started from a command line (this executable
// in worker mode), given one job at a time over a socket, its answer awaited with a deadline.
// Private (docs/architecture.md, "Worker processes").
//
// Why a process: sequential MUMPS, the linear solver under Ipopt, keeps global state and is not
// thread-safe, so in one process every Ipopt solve takes one lock; a process has its own MUMPS.
// The worker runs in a process group of its own, so that the terminal's Ctrl-C reaches only the
// parent (which lets running scenarios finish, docs/robustness.md); it dies with its socket, so
// that it outlives no parent, also one killed by SIGKILL.

#include <sys/types.h>

#include <optional>
#include <set>
#include <string>
#include <vector>

namespace tcbench::detail {

class WorkerProcess {
 public:
  /// Starts `command` (argv; command[0] a path) with its end of a socket pair as file descriptor 3.
  /// Throws tcbench::Error when no process can be started.
  explicit WorkerProcess(const std::vector<std::string>& command);
  /// Closes the socket (an idle worker exits on that) and reaps the process, killing one that does
  /// not exit within a second.
  ~WorkerProcess();
  WorkerProcess(const WorkerProcess&) = delete;
  WorkerProcess& operator=(const WorkerProcess&) = delete;

  /// Sends one line and waits for the answer line, at most `timeout_s` seconds (infinity: no limit).
  /// Nothing when the worker died, or ran out of time and was killed: failure() says which.
  std::optional<std::string> call(const std::string& request, double timeout_s);
  /// Waits for the next line the worker sends unasked (its first, sweep/worker_handshake.hpp), as call().
  std::optional<std::string> receive(double timeout_s);
  /// How the worker ended, e.g. "worker process 123 was killed by signal 6 (Aborted)".
  [[nodiscard]] const std::string& failure() const { return failure_; }
  [[nodiscard]] bool alive() const { return failure_.empty(); }
  [[nodiscard]] pid_t pid() const { return pid_; }

  /// The trainings (by training id) this worker holds already: their costs are sent once.
  std::set<std::string> trainings;

 private:
  void reap(const std::string& how);

  pid_t pid_ = -1;
  int fd_ = -1;
  std::string buffer_;  // what arrived after the last answer line
  std::string failure_;
};

}  // namespace tcbench::detail
