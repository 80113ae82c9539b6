// Where shipland's data files are: the QoS profiles, the plot script, the example scenarios and
// manifests. An installed shipland finds them beside its executable (PREFIX/bin/shipland ->
// PREFIX/share/shipland); one run from its build tree finds them in the source tree it was built
// from. The environment ($SHIPLAND_QOS_FILE, $SHIPLAND_PLOT_SCRIPT) and the command line
// (--qos, --script) name other files and come first.
#pragma once

#include <string>

namespace shipland::resources {

struct Resources {
  std::string dir;          // PREFIX/share/shipland or the source tree; empty: none found
  std::string kind;         // "installed", "build tree" or "none"
  std::string qos_file;     // the project's QoS profiles
  std::string plot_script;  // the figures' script
  std::string configs_dir;  // example scenarios and the sample motion log
  std::string deploy_dir;   // example deployment manifests
};

// The running executable (/proc/self/exe), and its directory.
std::string ExecutablePath();
std::string ExecutableDir();

// Looked up once: PREFIX/share/shipland beside the executable, else the source tree.
const Resources& Find();

// Where it looked, for a message that says what is missing.
std::string SearchedPlaces();

// The Fast DDS library this process runs on ("2.9.1", from the loaded libfastrtps.so.X.Y.Z),
// and the one it was built against.
std::string FastDdsRuntimeVersion();
std::string FastDdsBuildVersion();

}  // namespace shipland::resources
