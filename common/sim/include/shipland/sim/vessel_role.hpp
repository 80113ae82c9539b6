// vessel_motion's role (sim/role.hpp): the vessel model with its deck in waves and the deck
// as its sensor measures it, or a recorded or live stream in its place.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "shipland/core/plant.hpp"
#include "shipland/core/waves.hpp"
#include "shipland/sim/role.hpp"

namespace shipland::sim {

// vessel_motion: the vessel model (5)-(6) with its Section IV disturbances, or a stream.
class VesselMotionRole final : public Role {
 public:
  // stream, where given, must outlive the role; the model is then not run.
  explicit VesselMotionRole(const Scenario& s, const VesselStream* stream = nullptr);
  explicit VesselMotionRole(VesselRoleParams params, const VesselStream* stream = nullptr);
  void Reset() override;
  // Step k: t_k-1 -> t_k, then the vessel at step k.
  bool Step(std::int64_t k, const StepSamples& in, StepSamples& out) override;
  // Realtime: the vessel of step in.k published (where in.publish), then t_k -> t_k+1.
  bool StepLive(const LiveSamples& in, LiveOut& out) override;
  bool Paced() const override;
  std::string Describe() const override;
  // A stream's gap at step k.
  std::string NoOutput(std::int64_t k) const override;
  // The vessel at step k, or nothing where a stream has no sample for it.
  std::optional<VesselSample> Output(std::int64_t k) const;
  // t_k -> t_k+1 (the model's RK4 sub-steps; nothing for a stream).
  void Advance(std::int64_t k);
  // A vessel has no inputs: its state is the step it is at (the stream's position, the
  // model's step); Restore runs the steps up to it again.
  void Save(core::StateWriter& w) const override;
  void Restore(core::StateReader& r, double clock_shift_s) override;

 private:
  // The model's vessel at step k (the plant holding step k's state), as it is.
  VesselSample TrueOutput(std::int64_t k) const;
  // vessel.sensor: truth at step k as the air side receives it, the deck from the sensor's
  // newest sample delivered by then (taken at step m, a multiple of its period, latency
  // steps before), held from history_ (m < k) or truth itself (m == k).
  VesselSample Measured(const VesselSample& truth) const;

  VesselRoleParams p_;
  const VesselStream* stream_;
  core::VesselPlant plant_;
  std::optional<core::WaveDeck> waves_;  // vessel.waves: the deck's heave and attitude
  bool sensor_ = false;
  std::int64_t sensor_period_ = 1, sensor_latency_ = 0;  // in control steps
  double heave_noise_rms_m_ = 0.0;
  std::vector<VesselSample> history_;  // the true samples of the last steps, by step
  std::int64_t last_k_ = -1;           // the last Step
  mutable VesselSample last_truth_;    // TrueOutput of step last_truth_.k (-1: none yet)
};

}  // namespace shipland::sim
