// Child processes of `shipland launch`: started in their own process groups with output to a
// log file, watched without blocking, and stopped with SIGTERM then SIGKILL.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <deque>
#include <optional>
#include <string>
#include <vector>

namespace shipland::launch {

struct Child {
  std::string name;
  pid_t pid = -1;
  std::string log_path;
  bool exited = false;
  int status = 0;  // as waitpid gives it, once exited
};

// "exited with status 2", "killed by signal 9 (SIGKILL)".
std::string DescribeExit(int status);

class ProcessSet {
 public:
  ~ProcessSet();  // stops whatever is still running
  // Starts argv[0] with the given arguments; stdout and stderr go to log_path. Throws
  // std::runtime_error if it cannot be started.
  Child& Start(const std::string& name, const std::vector<std::string>& argv,
               const std::string& log_path);
  // Reaps whatever exited since the last call; returns those children.
  std::vector<Child*> Poll();
  // Whether a child has ended, without reaping it: the next Poll() still reports it.
  static bool HasEnded(const Child& c);
  // SIGTERM to every running child, SIGKILL after grace; reaps them all.
  void StopAll(std::chrono::milliseconds grace);
  void Stop(Child& c, std::chrono::milliseconds grace);
  std::deque<Child>& children() { return children_; }
  // Every child started from now on runs with this added to the launcher's niceness (negative:
  // a higher priority; a child that may not logs why in its log and runs at the launcher's).
  void SetNiceIncrement(int increment) { nice_increment_ = increment; }

 private:
  std::deque<Child> children_;  // a deque: references to its elements stay valid
  int nice_increment_ = 0;
};

// Whether this process may give its children the niceness increment (a negative one needs
// root, CAP_SYS_NICE or RLIMIT_NICE): tried on a thread of its own, which Linux schedules
// apart, so the caller's priority stays as it was. "" when it may, else the reason.
std::string CheckNiceIncrement(int increment);

// A DDS domain no other shipland launch or bench on this machine holds: the first of 1..100
// (their ports lie below the ephemeral range) whose lock file (/tmp/shipland-domains/N.lock)
// can be taken. The lock lasts as long as the descriptor stored in *fd_out. Throws
// std::runtime_error when all are taken.
int ClaimFreeDomain(int* fd_out);

// What a running launch tells the other shipland commands of this machine (`shipland monitor`
// without --domain): a file /tmp/shipland-domains/launch-PID.json, there while it runs.
struct LaunchRecord {
  long pid = 0;
  int domain = -1;
  std::string scenario, out, host, qos_file;  // qos_file: the host's profiles, or ""
  std::string Describe() const;  // "configs/paper.yaml (pid 123, host local, out out/launch)"
};

class LaunchRegistration {
 public:
  explicit LaunchRegistration(LaunchRecord r);  // writes the file (a failure is only logged)
  ~LaunchRegistration();                        // removes it
  LaunchRegistration(const LaunchRegistration&) = delete;
  LaunchRegistration& operator=(const LaunchRegistration&) = delete;

 private:
  std::string path_;
};

// The launches running on this machine, oldest first; files of launches that are gone (killed
// before they could remove theirs) are skipped and removed.
std::vector<LaunchRecord> RunningLaunches();

// The last error a child logged, as ": <message>" (its log's last "[error]" line without the
// time and name in front), or "" when it logged none: what `shipland launch` prints when the
// child fails, so that the user sees why without opening the log.
std::string LastErrorOf(const Child& c);

}  // namespace shipland::launch
