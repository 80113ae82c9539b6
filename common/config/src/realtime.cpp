// The scenario's `realtime:` section: opt-in real-time scheduling per component.
#include <sched.h>

#include "sections.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::config {

namespace {

RealtimeSchedConfig ReadOne(MapReader m) {
  RealtimeSchedConfig c;
  if (m.Has("priority")) {
    c.priority = static_cast<int>(m.Number("priority", [](double v) {
      return v >= 1 && v <= 99 && v == static_cast<int>(v)
                 ? std::string()
                 : std::string("must be a whole number from 1 to 99 (SCHED_FIFO)");
    }));
  }
  if (m.Has("cpus")) {
    const YAML::Node list = m.node()["cpus"];
    if (!list.IsSequence() || list.size() == 0) {
      m.Fail(list, "cpus", "expected a list of CPU numbers, such as [1] or [2, 3]");
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      int cpu = -1;
      if (!list[i].IsScalar() || !YAML::convert<int>::decode(list[i], cpu) || cpu < 0 ||
          cpu >= CPU_SETSIZE) {
        m.Fail(list[i], "cpus[" + std::to_string(i) + "]",
               "'" + YAML::Dump(list[i]) + "' is not allowed: must be a CPU number from 0 to " +
                   std::to_string(CPU_SETSIZE - 1));
      }
      c.cpus.push_back(cpu);
    }
  }
  if (m.Has("lock_memory")) c.lock_memory = m.Bool("lock_memory");
  if (m.Has("prefault_kib")) {
    c.prefault_kib = static_cast<int>(m.Number("prefault_kib", [](double v) {
      return v >= 0 && v <= 1 << 20 && v == static_cast<int>(v)
                 ? std::string()
                 : std::string("must be a whole number of KiB from 0 to 1048576");
    }));
  }
  m.Finish();
  return c;
}

}  // namespace

void ReadRealtime(MapReader m, RealtimeConfig& r) {
  if (m.Has("on_refusal"))
    r.best_effort = m.OneOf("on_refusal", {"fail", "continue"}) == "continue";
  if (m.Has("components")) {
    const YAML::Node list = m.node()["components"];
    if (!list.IsSequence()) {
      m.Fail(list, "components",
             "expected a list such as [{name: quadrotor_plant, priority: 80, cpus: [1]}]");
    }
    const auto roles = sim::topology::RoleNames();
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string item = "components[" + std::to_string(i) + "]";
      if (!list[i].IsMap()) m.Fail(list[i], item, "expected a mapping with a name");
      MapReader one(list[i], m.KeyPath(item), m.file());
      const std::string name = one.OneOf("name", roles);
      if (r.components.count(name) > 0) {
        one.Fail(list[i]["name"], "name", name + " is listed twice");
      }
      r.components[name] = ReadOne(one);
    }
  }
  m.Finish();
}

}  // namespace shipland::config
