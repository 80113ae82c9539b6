#include "shipland/dds/teardown.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <mutex>
#include <new>
#include <thread>

namespace shipland::dds {

namespace {

struct Done {
  std::mutex mutex;
  std::condition_variable cv;
  bool done = false;
};

bool HangRequested(const std::string& what) {
  const char* v = std::getenv("SHIPLAND_TEST_HANG_TEARDOWN");
  if (v == nullptr) return false;
  const std::string names = std::string(",") + v + ",";
  return names.find("," + what + ",") != std::string::npos;
}

}  // namespace

bool TearDownWithin(const std::string& what, double bound_s, std::function<void()> teardown) {
  auto done = std::make_shared<Done>();
  const bool hang = HangRequested(what);
  std::thread t([done, hang, teardown = std::move(teardown)]() mutable {
    if (hang) {
      std::mutex m;
      std::condition_variable never;
      std::unique_lock<std::mutex> lock(m);
      never.wait(lock, [] { return false; });
    }
    teardown();
    teardown = nullptr;  // what it owned goes on this thread too
    std::lock_guard<std::mutex> lock(done->mutex);
    done->done = true;
    done->cv.notify_all();
  });
  std::unique_lock<std::mutex> lock(done->mutex);
  const bool finished =
      done->cv.wait_for(lock, std::chrono::duration<double>(bound_s), [&] { return done->done; });
  lock.unlock();
  if (finished) {
    t.join();
    return true;
  }
  t.detach();
  spdlog::error(
      "{}: the DDS teardown did not finish within {} s: ending without it (what was to be kept "
      "is already written)",
      what, bound_s);
  return false;
}

namespace {
std::string g_program = "shipland";

[[noreturn]] void LastResort() {
  std::string what = "an unknown exception";
  if (const std::exception_ptr e = std::current_exception()) {
    try {
      std::rethrow_exception(e);
    } catch (const std::bad_alloc&) {
      what = "out of memory (std::bad_alloc)";
    } catch (const std::exception& x) {
      what = x.what();
    } catch (...) {
    }
  } else {
    what = "std::terminate without an exception";
  }
  std::fprintf(stderr, "%s: internal error: %s (uncaught; please report it)\n", g_program.c_str(),
               what.c_str());
  ExitNow(1);
}
}  // namespace

void InstallLastResort(const std::string& program) {
  g_program = program;
  std::set_terminate(LastResort);
}

void ExitNow(int code) {
  spdlog::default_logger()->flush();
  std::fflush(stdout);
  std::fflush(stderr);
  std::_Exit(code);
}

}  // namespace shipland::dds
