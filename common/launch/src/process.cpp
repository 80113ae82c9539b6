#include "shipland/launch/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

namespace shipland::launch {

std::string DescribeExit(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = sigabbrev_np(sig);
    return "killed by signal " + std::to_string(sig) +
           (name ? std::string(" (SIG") + name + ")" : "");
  }
  return "ended with wait status " + std::to_string(status);
}

std::string CheckNiceIncrement(int increment) {
  if (increment == 0) return "";
  std::string why;
  std::thread probe([&] {
    errno = 0;
    if (nice(increment) == -1 && errno != 0) why = std::strerror(errno);
  });
  probe.join();
  return why;
}

ProcessSet::~ProcessSet() {
  StopAll(std::chrono::milliseconds(2000));
}

Child& ProcessSet::Start(const std::string& name, const std::vector<std::string>& argv,
                         const std::string& log_path) {
  const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(log_path + ": cannot create: " + std::strerror(errno));
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    close(fd);
    throw std::runtime_error("cannot start " + name + ": fork failed");
  }
  if (pid == 0) {
    setpgid(0, 0);  // its own group: a Ctrl-C reaches the launcher, which stops it in order
    // A launcher that dies (even by SIGKILL) stops its processes as a Ctrl-C would: the
    // recorder closes its file, nothing is left running without the one that watched it.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(1);  // it died before the line above
    if (nice_increment_ != 0) {
      errno = 0;
      if (nice(nice_increment_) == -1 && errno != 0) {
        dprintf(fd, "cannot change the niceness by %d (%s): running at the launcher's\n",
                nice_increment_, std::strerror(errno));
      }
    }
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    execv(args[0], args.data());
    dprintf(fd, "cannot execute %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  close(fd);
  setpgid(pid, pid);
  children_.push_back(Child{name, pid, log_path, false, 0});
  return children_.back();
}

std::vector<Child*> ProcessSet::Poll() {
  std::vector<Child*> ended;
  for (auto& c : children_) {
    if (c.exited) continue;
    int status = 0;
    if (waitpid(c.pid, &status, WNOHANG) == c.pid) {
      c.exited = true;
      c.status = status;
      ended.push_back(&c);
    }
  }
  return ended;
}

bool ProcessSet::HasEnded(const Child& c) {
  if (c.exited) return true;
  siginfo_t info{};
  info.si_pid = 0;
  return waitid(P_PID, static_cast<id_t>(c.pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
         info.si_pid == c.pid;
}

void ProcessSet::Stop(Child& c, std::chrono::milliseconds grace) {
  // Its process group: whatever the child started goes too (each child leads its own group).
  if (c.exited) {
    kill(-c.pid, SIGTERM);
    return;
  }
  kill(-c.pid, SIGCONT);  // a stopped process cannot act on SIGTERM
  kill(-c.pid, SIGTERM);
  const auto end = std::chrono::steady_clock::now() + grace;
  while (std::chrono::steady_clock::now() < end) {
    int status = 0;
    if (waitpid(c.pid, &status, WNOHANG) == c.pid) {
      c.exited = true;
      c.status = status;
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(-c.pid, SIGKILL);
  waitpid(c.pid, &c.status, 0);
  c.exited = true;
}

void ProcessSet::StopAll(std::chrono::milliseconds grace) {
  for (auto& c : children_) {
    if (!c.exited) {
      kill(-c.pid, SIGCONT);
      kill(-c.pid, SIGTERM);
    }
  }
  for (auto& c : children_) Stop(c, grace);
}

int ClaimFreeDomain(int* fd_out) {
  std::filesystem::create_directories("/tmp/shipland-domains");
  // Domains 1..100 only: domain d's discovery ports start at 7400 + 250 d, which for d <= 100
  // stays below 32768, where Linux's default ephemeral range (32768..60999) starts. A domain
  // above can find its multicast port held by some outgoing socket, and then discovers
  // nothing (a fresh-clone CI run lost a launch on domain 200 so).
  for (int d = 1; d <= 100; ++d) {
    const std::string path = "/tmp/shipland-domains/" + std::to_string(d) + ".lock";
    const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) {
      *fd_out = fd;
      return d;
    }
    close(fd);
  }
  throw std::runtime_error("no free DDS domain among 1..100 (/tmp/shipland-domains)");
}

namespace {
constexpr const char* kRegistry = "/tmp/shipland-domains";
}  // namespace

std::string LaunchRecord::Describe() const {
  return scenario + " (pid " + std::to_string(pid) + ", host " + host + ", out " + out + ")";
}

LaunchRegistration::LaunchRegistration(LaunchRecord r) {
  std::error_code ec;
  std::filesystem::create_directories(kRegistry, ec);
  path_ = std::string(kRegistry) + "/launch-" + std::to_string(r.pid) + ".json";
  const nlohmann::json j = {{"pid", r.pid}, {"domain", r.domain}, {"scenario", r.scenario},
                            {"out", r.out}, {"host", r.host},     {"qos_file", r.qos_file}};
  // Written whole, then renamed: a reader never sees half of it.
  const std::string tmp = path_ + ".tmp";
  {
    std::ofstream f(tmp);
    f << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    if (!f) {
      spdlog::warn("{}: cannot write (shipland monitor will need --domain {})", tmp, r.domain);
      path_.clear();
      return;
    }
  }
  std::filesystem::rename(tmp, path_, ec);
  if (ec) path_.clear();
}

LaunchRegistration::~LaunchRegistration() {
  if (path_.empty()) return;
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

std::vector<LaunchRecord> RunningLaunches() {
  std::vector<std::pair<std::filesystem::file_time_type, LaunchRecord>> found;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(kRegistry, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("launch-", 0) != 0 || e.path().extension() != ".json") continue;
    LaunchRecord r;
    try {
      std::ifstream in(e.path());
      const nlohmann::json j = nlohmann::json::parse(in);
      r.pid = j.at("pid").get<long>();
      r.domain = j.at("domain").get<int>();
      r.scenario = j.at("scenario").get<std::string>();
      r.out = j.at("out").get<std::string>();
      r.host = j.at("host").get<std::string>();
      r.qos_file = j.at("qos_file").get<std::string>();
    } catch (const std::exception&) {
      continue;  // being written, or not ours
    }
    // A launch that is gone (SIGKILL) left its file: kill(pid, 0) fails with ESRCH.
    if (r.pid <= 0 || (kill(static_cast<pid_t>(r.pid), 0) != 0 && errno == ESRCH)) {
      std::filesystem::remove(e.path(), ec);
      continue;
    }
    found.emplace_back(std::filesystem::last_write_time(e.path(), ec), r);
  }
  std::sort(found.begin(), found.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<LaunchRecord> out;
  for (auto& f : found) out.push_back(std::move(f.second));
  return out;
}

namespace {
// A line without its terminal colour codes (ESC [ ... m), as Fast DDS's own log writes them.
std::string WithoutColours(const std::string& line) {
  std::string out;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '\033' && i + 1 < line.size() && line[i + 1] == '[') {
      while (i < line.size() && line[i] != 'm') ++i;
      continue;
    }
    out += line[i];
  }
  return out;
}
}  // namespace

std::string LastErrorOf(const Child& c) {
  std::ifstream in(c.log_path);
  std::string raw, last, native;
  while (std::getline(in, raw)) {
    const std::string line = WithoutColours(raw);
    // Fast DDS's own log (the discovery server has no other): "[CATEGORY Error] message ->
    // Function f"; the first says why, what follows are its consequences.
    if (const auto e = line.find(" Error] "); e != std::string::npos && native.empty()) {
      native = line.substr(e + 8, line.find(" -> Function") - (e + 8));
    }
    const auto at = line.find("[error] ");
    if (at != std::string::npos) last = line.substr(at + 8);
    // The child's own line when execv failed (ProcessSet::Start).
    if (line.rfind("cannot execute ", 0) == 0) last = line;
    // An exception that escaped: the C++ runtime's own two lines.
    if (line.rfind("terminate called", 0) == 0) last = line;
    if (line.rfind("  what():", 0) == 0 && !last.empty()) last += ":" + line.substr(9);
  }
  if (last.empty()) last = native;
  if (last.empty()) return "";
  // A component names itself at the start of its message; the launch names it already.
  if (last.rfind(c.name + ": ", 0) == 0) last = last.substr(c.name.size() + 2);
  return ": " + last;
}

}  // namespace shipland::launch
