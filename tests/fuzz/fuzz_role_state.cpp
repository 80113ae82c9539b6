// A role's state as a rejoining process receives it (RoleState.state, core/state_io.hpp): the
// first byte picks the role and the scenario (the paper's, or with the landing, its loop over
// the deck and its deck window), the rest is the state. Whatever the bytes, Restore either
// refuses them with a core::StateError or gives a role that then steps without a fault.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "shipland/core/state_io.hpp"
#include "shipland/sim/roles.hpp"
#include "shipland/sim/topology.hpp"

namespace core = shipland::core;
namespace sim = shipland::sim;
namespace topo = shipland::sim::topology;

namespace {

const sim::Scenario& ScenarioOf(bool landing) {
  static const sim::Scenario paper;
  static const sim::Scenario with_landing = [] {
    sim::Scenario s;
    s.landing.on = true;
    s.landing.horizontal.on = true;
    s.landing.window.on = true;
    return s;
  }();
  return landing ? with_landing : paper;
}

std::unique_ptr<sim::Role> Make(const std::string& name, const sim::Scenario& s) {
  if (name == topo::kVesselMotion) return std::make_unique<sim::VesselMotionRole>(s);
  if (name == topo::kQuadrotorPlant) return std::make_unique<sim::QuadrotorPlantRole>(s);
  if (name == topo::kDisturbanceObserver) return std::make_unique<sim::ObserverRole>(s);
  return std::make_unique<sim::ControllerRole>(s);
}

// Steps 0 and 1 of the four roles in the simulator's order, with `restored` in place of its
// role from step 1 on.
void Run(const sim::Scenario& s, const std::string& name, std::unique_ptr<sim::Role> restored) {
  struct Block {
    std::string name;
    std::unique_ptr<sim::Role> role;
    std::vector<std::pair<sim::StepSlot, bool>> inputs;
  };
  std::vector<Block> blocks;
  for (const std::string& n : topo::StepOrder()) {
    Block b{n, Make(n, s), {}};
    for (const auto& spec : topo::InputsOf(n, topo::Mode::kLockstep, &s)) {
      if (spec.lag <= 1) b.inputs.emplace_back(sim::SlotOf(spec.topic), spec.lag == 0);
    }
    blocks.push_back(std::move(b));
  }
  sim::StepSamples now, prev;
  for (std::int64_t k = 0; k <= 2; ++k) {
    prev = now;
    for (Block& b : blocks) {
      if (k == 1 && b.name == name) b.role = std::move(restored);
      sim::StepSamples in;
      for (const auto& [slot, this_step] : b.inputs)
        sim::CopySlot(slot, this_step ? now : prev, in);
      if (!b.role->Step(k, in, now)) return;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const std::string names[] = {topo::kVesselMotion, topo::kDisturbanceObserver,
                                      topo::kLandingController};
  const std::string& name = names[data[0] % 3];
  const sim::Scenario& s = ScenarioOf((data[0] / 3) % 2 == 1);
  std::unique_ptr<sim::Role> role;
  try {
    role = Make(name, s);
  } catch (const std::exception&) {
    return 0;  // a scenario the role refuses (not the fuzzer's business)
  }
  try {
    core::StateReader r(data + 1, size - 1);
    role->Restore(r, static_cast<double>(data[0] >> 6));
    r.End();
  } catch (const core::StateError&) {
    return 0;
  }
  Run(s, name, std::move(role));
  return 0;
}
