// Recordings: whatever the bytes of the file, the recording reader and the export return or
// throw RecordingError or ConfigError (a recorded scenario that is not valid), and the export
// writes nothing outside its output folder.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "shipland/config/scenario_config.hpp"
#include "shipland/recording/reader.hpp"
#include "shipland/recording/recording.hpp"

namespace fs = std::filesystem;
namespace recording = shipland::recording;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fs::path dir =
      fs::temp_directory_path() / ("shipland-fuzz-rec-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "box");
  const fs::path file = dir / "box" / "recording.sqlite";
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    const recording::RecordingReader rec(file.string());
    (void)rec.CountSamples();
    (void)rec.Coverage();
    (void)rec.NonFiniteSamples();
    (void)rec.ComponentStatuses();
    (void)rec.FaultEvents();
    recording::Export(file.string(), (dir / "box" / "out").string(), true);
  } catch (const recording::RecordingError&) {
  } catch (const shipland::config::ConfigError&) {
  }
  // Nothing but the recording (and SQLite's files beside it) and out/ in box, nothing beside box.
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename() != "box") std::abort();
  }
  for (const auto& e : fs::directory_iterator(dir / "box")) {
    const std::string name = e.path().filename().string();
    if (name != "out" && name.rfind("recording.sqlite", 0) != 0) std::abort();
  }
  return 0;
}
