// The state transfer of a rejoining standby (sim/roles.hpp Save and Restore): roles composed as
// the simulator composes them, where one role is replaced at a step by a new one restored
// from the old one's state, give every sample of every later step bit for bit as the roles
// that ran through; a state that does not parse is refused with where and why.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "shipland/config/scenario_config.hpp"
#include "shipland/core/state_io.hpp"
#include "shipland/sim/roles.hpp"
#include "shipland/sim/topology.hpp"
#include "text_fixture.hpp"

namespace core = shipland::core;
namespace sim = shipland::sim;
namespace topo = shipland::sim::topology;

namespace {

// The four roles in the simulator's order, each of which can be handed over to a new one.
class Composition {
 public:
  explicit Composition(const sim::Scenario& s) : s_(s) {
    for (const std::string& name : topo::StepOrder()) {
      Block b{name, Make(name), {}};
      for (const auto& spec : topo::InputsOf(name, topo::Mode::kLockstep, &s_)) {
        if (spec.lag > 1) continue;
        b.inputs.emplace_back(sim::SlotOf(spec.topic), spec.lag == 0);
      }
      blocks_.push_back(std::move(b));
    }
  }

  // Step k of every role; the bytes of every sample it gave, by topic slot.
  std::vector<std::uint8_t> Step(std::int64_t k) {
    prev_ = now_;
    for (Block& b : blocks_) {
      sim::StepSamples in;
      for (const auto& [slot, this_step] : b.inputs)
        sim::CopySlot(slot, this_step ? now_ : prev_, in);
      EXPECT_TRUE(b.role->Step(k, in, now_)) << b.name << " at step " << k;
    }
    return Bytes();
  }

  // name's role replaced by a new one restored from its state (through bytes, as the sample).
  std::size_t HandOver(const std::string& name) {
    for (Block& b : blocks_) {
      if (b.name != name) continue;
      core::StateWriter w;
      b.role->Save(w);
      const std::vector<std::uint8_t> bytes = w.bytes();
      b.role = Make(name);
      core::StateReader r(bytes);
      b.role->Restore(r, 0.0);
      r.End();
      return bytes.size();
    }
    ADD_FAILURE() << "no role " << name;
    return 0;
  }

  // name's role replaced by a new one that has not run (a restart without the state).
  void Blank(const std::string& name) {
    for (Block& b : blocks_) {
      if (b.name == name) b.role = Make(name);
    }
  }

  const sim::ControllerRole& controller() const {
    for (const Block& b : blocks_) {
      if (b.name == topo::kLandingController) return static_cast<sim::ControllerRole&>(*b.role);
    }
    throw std::logic_error("no controller");
  }

 private:
  std::unique_ptr<sim::Role> Make(const std::string& name) const {
    if (name == topo::kVesselMotion) return std::make_unique<sim::VesselMotionRole>(s_);
    if (name == topo::kQuadrotorPlant) return std::make_unique<sim::QuadrotorPlantRole>(s_);
    if (name == topo::kDisturbanceObserver) return std::make_unique<sim::ObserverRole>(s_);
    return std::make_unique<sim::ControllerRole>(s_);
  }

  template <typename T>
  static void Append(std::vector<std::uint8_t>& out, const T& v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    out.insert(out.end(), p, p + sizeof(T));
  }

  // The numbers the next step and the recording depend on.
  std::vector<std::uint8_t> Bytes() const {
    std::vector<std::uint8_t> out;
    const auto& q = now_.quadrotor->state;
    Append(out, q.p_E_m);
    Append(out, q.V_B_mps);
    Append(out, q.eta_rad);
    Append(out, q.Omega_B_radps);
    Append(out, now_.vessel->state);
    Append(out, now_.vessel->deck);
    Append(out, now_.estimate->Dhat);
    Append(out, now_.estimate->z);
    Append(out, now_.estimate->next.base);
    Append(out, now_.estimate->next.gain);
    const sim::CommandSample& c = *now_.command;
    Append(out, c.control.U);
    Append(out, c.control.U0);
    Append(out, c.mode);
    Append(out, c.phase);
    Append(out, c.forecast.valid);
    Append(out, c.forecast.heave_m);
    Append(out, c.forecast.pitch_rad);
    return out;
  }

  struct Block {
    std::string name;
    std::unique_ptr<sim::Role> role;
    std::vector<std::pair<sim::StepSlot, bool>> inputs;
  };
  const sim::Scenario& s_;
  std::vector<Block> blocks_;
  sim::StepSamples now_, prev_;
};

// Runs s to the horizon, handing each role of `at` over after its step; the first step whose
// samples differ from a run without hand-overs, or -1.
std::int64_t FirstDifference(const sim::Scenario& s, const std::map<std::int64_t, std::string>& at,
                             std::map<std::string, std::size_t>* sizes = nullptr) {
  Composition through(s), handed(s);
  for (std::int64_t k = 0; k <= s.ControlSteps(); ++k) {
    const auto a = through.Step(k);
    const auto b = handed.Step(k);
    if (a != b) return k;
    if (auto it = at.find(k); it != at.end()) {
      const std::size_t n = handed.HandOver(it->second);
      if (sizes != nullptr) (*sizes)[it->second] = n;
    }
  }
  const auto& x = through.controller().stats();
  const auto& y = handed.controller().stats();
  EXPECT_EQ(x.transitions, y.transitions);
  EXPECT_EQ(x.descents, y.descents);
  EXPECT_EQ(x.wave_offs, y.wave_offs);
  for (int m = 0; m < 4; ++m) EXPECT_EQ(x.time_in_mode_s[m], y.time_in_mode_s[m]);
  return -1;
}

shipland::config::ScenarioConfig Load(const std::string& file, double horizon_s) {
  std::string text = shipland::testing::ReadText(std::string(SHIPLAND_SOURCE_DIR) + "/" + file);
  auto c = shipland::config::LoadScenarioText(text, file);
  c.scenario.sim.horizon_s = horizon_s;
  return c;
}

TEST(RoleState, ThePapersRolesHandedOverGoOnBitForBit) {
  const auto c = Load("configs/paper.yaml", 6.0);
  std::map<std::string, std::size_t> sizes;
  EXPECT_EQ(FirstDifference(c.scenario,
                            {{1000, topo::kLandingController},
                             {2500, topo::kDisturbanceObserver},
                             {4000, topo::kVesselMotion},
                             {4001, topo::kLandingController}},
                            &sizes),
            -1);
  EXPECT_GT(sizes[topo::kLandingController], 0u);
}

// Sea state 4 with the landing: the phase machine in its descent, the deck window's predictors
// fitted, the loop over the deck, the sensor's history, all handed over after the first fit.
TEST(RoleState, ALandingAtSeaState4HandedOverInItsDescentGoesOnBitForBit) {
  const auto c = Load("configs/sea_state_4.yaml", 75.0);
  ASSERT_TRUE(c.scenario.landing.on);
  std::map<std::string, std::size_t> sizes;
  EXPECT_EQ(FirstDifference(c.scenario,
                            {{62000, topo::kLandingController},
                             {63000, topo::kDisturbanceObserver},
                             {64000, topo::kVesselMotion},
                             {66500, topo::kLandingController}},
                            &sizes),
            -1);
  // The predictors' history is in it (a minute of four channels at their sample step).
  EXPECT_GT(sizes[topo::kLandingController], 4000u);
}

// The check above can fail: an observer that starts afresh at a step (a restart without the
// state) gives other samples from the next step on.
TEST(RoleState, ARoleRestartedWithoutItsStateDiffers) {
  const auto c = Load("configs/paper.yaml", 3.0);
  Composition through(c.scenario), fresh(c.scenario);
  std::int64_t first = -1;
  for (std::int64_t k = 0; k <= c.scenario.ControlSteps() && first < 0; ++k) {
    if (through.Step(k) != fresh.Step(k)) first = k;
    if (k == 1000) fresh.Blank(topo::kDisturbanceObserver);
  }
  EXPECT_EQ(first, 1001);
}

std::string RestoreError(const std::vector<std::uint8_t>& bytes, const sim::Scenario& s) {
  sim::ControllerRole role(s);
  try {
    core::StateReader r(bytes);
    role.Restore(r, 0.0);
    r.End();
  } catch (const core::StateError& e) {
    return e.what();
  }
  return "";
}

TEST(RoleState, AStateThatDoesNotParseIsRefusedWithWhereAndWhy) {
  const auto c = Load("configs/sea_state_4.yaml", 10.0);
  sim::ControllerRole role(c.scenario);
  core::StateWriter w;
  role.Save(w);
  std::vector<std::uint8_t> bytes = w.bytes();
  ASSERT_EQ(RestoreError(bytes, c.scenario), "");
  auto cut = bytes;
  cut.resize(bytes.size() / 2);
  EXPECT_NE(RestoreError(cut, c.scenario).find("the state ends at byte"), std::string::npos)
      << RestoreError(cut, c.scenario);
  auto longer = bytes;
  longer.push_back(0);
  EXPECT_NE(RestoreError(longer, c.scenario).find("1 bytes more than this build reads"),
            std::string::npos);
  // Another role's state: the first tag differs.
  core::StateWriter ow;
  sim::ObserverRole(c.scenario).Save(ow);
  EXPECT_NE(RestoreError(ow.bytes(), c.scenario).find("where landing_controller belongs"),
            std::string::npos)
      << RestoreError(ow.bytes(), c.scenario);
  // A mode out of range.
  core::StateWriter mw;
  sim::ControllerRole(c.scenario).Save(mw);
  auto modes = mw.bytes();
  // The ladder's mode follows the tags and three input healths; find it by flipping each byte
  // and keeping the first refusal that names the mode.
  bool named = false;
  for (std::size_t i = 0; i < modes.size() && !named; ++i) {
    auto m = modes;
    m[i] = 0xff;
    named = RestoreError(m, c.scenario).find("ladder mode = 255 (at most 3)") != std::string::npos;
  }
  EXPECT_TRUE(named);
  // A scenario without the landing cannot take a landing's state.
  const auto paper = Load("configs/paper.yaml", 10.0);
  EXPECT_NE(RestoreError(bytes, paper.scenario).find("differ in landing.on"), std::string::npos)
      << RestoreError(bytes, paper.scenario);
}

TEST(RoleState, ThePlantHasNoStateToHandOver) {
  const auto c = Load("configs/paper.yaml", 1.0);
  sim::QuadrotorPlantRole plant(c.scenario);
  core::StateWriter w;
  EXPECT_THROW(plant.Save(w), std::logic_error);
}

}  // namespace
