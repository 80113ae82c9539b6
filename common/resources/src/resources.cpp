#include "shipland/resources/resources.hpp"

#include <fastrtps/config.h>
#include <link.h>

#include <filesystem>
#include <string>

namespace shipland::resources {

namespace fs = std::filesystem;

namespace {

bool IsFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

// PREFIX/share/shipland for an executable in PREFIX/bin.
fs::path InstalledDir() {
  return fs::path(ExecutableDir()).parent_path() / "share" / "shipland";
}

Resources Look() {
  Resources r;
  const fs::path installed = InstalledDir();
  if (IsFile(installed / "qos" / "shipland_qos.xml")) {
    r.dir = installed.string();
    r.kind = "installed";
    r.qos_file = (installed / "qos" / "shipland_qos.xml").string();
    r.plot_script = (installed / "plot" / "plot_run.py").string();
    r.configs_dir = (installed / "configs").string();
    r.deploy_dir = (installed / "deploy").string();
    return r;
  }
  const fs::path source(SHIPLAND_SOURCE_DIR);
  if (IsFile(source / "configs" / "qos" / "shipland_qos.xml")) {
    r.dir = source.string();
    r.kind = "build tree";
    r.qos_file = (source / "configs" / "qos" / "shipland_qos.xml").string();
    r.plot_script = (source / "tools" / "plot" / "plot_run.py").string();
    r.configs_dir = (source / "configs").string();
    r.deploy_dir = (source / "deploy").string();
    return r;
  }
  r.kind = "none";
  return r;
}

int FindFastRtps(dl_phdr_info* info, size_t, void* data) {
  const std::string name = info->dlpi_name != nullptr ? info->dlpi_name : "";
  if (name.find("libfastrtps.so") == std::string::npos) return 0;
  *static_cast<std::string*>(data) = name;
  return 1;
}

}  // namespace

std::string ExecutablePath() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : p.string();
}

std::string ExecutableDir() {
  const std::string exe = ExecutablePath();
  return exe.empty() ? std::string(".") : fs::path(exe).parent_path().string();
}

const Resources& Find() {
  static const Resources r = Look();
  return r;
}

std::string SearchedPlaces() {
  return (InstalledDir() / "qos" / "shipland_qos.xml").string() + " (installed) and " +
         (fs::path(SHIPLAND_SOURCE_DIR) / "configs" / "qos" / "shipland_qos.xml").string() +
         " (build tree)";
}

std::string FastDdsRuntimeVersion() {
  std::string path;
  dl_iterate_phdr(FindFastRtps, &path);
  if (path.empty()) return "unknown";
  std::error_code ec;
  const fs::path real = fs::canonical(path, ec);
  const std::string file = (ec ? fs::path(path) : real).filename().string();
  const auto at = file.find(".so.");
  return at == std::string::npos ? file : file.substr(at + 4);
}

std::string FastDdsBuildVersion() {
  return FASTRTPS_VERSION_STR;
}

}  // namespace shipland::resources
