// Ending a process whatever the middleware does. A participant's teardown runs on threads of
// Fast DDS's own (listeners, receive threads); a bug there (Fast DDS 2.9's data-sharing
// listener spun for 11 minutes in one reader's destructor) must not keep a finished component
// or a recorder whose file is already closed from ending.
#pragma once

#include <functional>
#include <string>

namespace shipland::dds {

// How long a process gives its DDS entities to go once its work is done and its data safe.
inline constexpr double kTeardownBoundS = 5.0;

// Runs teardown on a thread of its own and waits up to bound_s for it. True when it finished.
// False when it did not, logged as an error naming what: the thread is left behind, and the
// caller ends the process with ExitNow (returning from main would run static destructors
// beside a thread still inside the middleware).
//
// Test hook: when the environment variable SHIPLAND_TEST_HANG_TEARDOWN names what (a comma
// separated list: "recorder,vessel_motion"), the teardown thread blocks forever before it
// starts, as a hung middleware would.
bool TearDownWithin(const std::string& what, double bound_s, std::function<void()> teardown);

// Flushes the logs and ends the process with code, without destructors or atexit handlers.
[[noreturn]] void ExitNow(int code);

// The last resort of every shipland process: an exception that escapes everything (on a thread
// of the middleware, in a destructor) ends it with one line naming program and what was thrown,
// and exit code 1, instead of "terminate called ..." and an abort.
void InstallLastResort(const std::string& program);

}  // namespace shipland::dds
