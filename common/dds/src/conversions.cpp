#include "shipland/dds/conversions.hpp"

#include "shipland/dds/clock.hpp"

namespace shipland::dds {

namespace {
template <std::size_t N, typename V>
std::array<double, N> Arr(const V& v) {
  std::array<double, N> a{};
  for (std::size_t i = 0; i < N; ++i) a[i] = v[static_cast<int>(i)];
  return a;
}
core::Vec3 V3(const std::array<double, 3>& a) {
  return core::Vec3(a[0], a[1], a[2]);
}
core::Vec4 V4(const std::array<double, 4>& a) {
  return core::Vec4(a[0], a[1], a[2], a[3]);
}
}  // namespace

const char* ComponentStateName(msg::ComponentState state) {
  switch (state) {
    case msg::STARTING:
      return "starting";
    case msg::RUNNING:
      return "running";
    case msg::DEGRADED:
      return "degraded";
    case msg::STOPPED:
      return "stopped";
  }
  return "unknown";
}

void StampNow(msg::StepStamp& stamp, std::uint64_t seq, double sim_time_s) {
  stamp.seq(seq);
  stamp.sim_time_s(sim_time_s);
  stamp.publish_system_ns(SystemNowNs());
  stamp.publish_steady_ns(SteadyNowNs());
}

msg::VesselState ToMsg(const core::VesselState& s, const core::VesselKinematics& k) {
  msg::VesselState m;
  m.x2_m(s.x2_m);
  m.y2_m(s.y2_m);
  m.z2_m(s.z2_m);
  m.psi2_rad(s.psi2_rad);
  m.u2_mps(s.u2_mps);
  m.v2_mps(s.v2_mps);
  m.w2_mps(s.w2_mps);
  m.r2_radps(s.r2_radps);
  m.heave_acc_mps2(k.heave_acc_mps2);
  m.yaw_acc_radps2(k.yaw_acc_radps2);
  return m;
}

core::VesselState VesselStateFromMsg(const msg::VesselState& m) {
  core::VesselState s;
  s.x2_m = m.x2_m();
  s.y2_m = m.y2_m();
  s.z2_m = m.z2_m();
  s.psi2_rad = m.psi2_rad();
  s.u2_mps = m.u2_mps();
  s.v2_mps = m.v2_mps();
  s.w2_mps = m.w2_mps();
  s.r2_radps = m.r2_radps();
  return s;
}

core::VesselKinematics VesselKinematicsFromMsg(const msg::VesselState& m) {
  core::VesselNominalAccel a;
  a.heave_mps2 = m.heave_acc_mps2();
  a.yaw_radps2 = m.yaw_acc_radps2();
  return core::KinematicsOf(VesselStateFromMsg(m), a);
}

msg::QuadrotorState ToMsg(const core::QuadrotorState& s) {
  msg::QuadrotorState m;
  m.p_E_m(Arr<3>(s.p_E_m));
  m.eta_rad(Arr<3>(s.eta_rad));
  m.V_B_mps(Arr<3>(s.V_B_mps));
  m.Omega_B_radps(Arr<3>(s.Omega_B_radps));
  return m;
}

core::QuadrotorState QuadrotorStateFromMsg(const msg::QuadrotorState& m) {
  core::QuadrotorState s;
  s.p_E_m = V3(m.p_E_m());
  s.eta_rad = V3(m.eta_rad());
  s.V_B_mps = V3(m.V_B_mps());
  s.Omega_B_radps = V3(m.Omega_B_radps());
  return s;
}

msg::ControlCommand ToMsg(const core::ControlOutput& c, const core::QuadrotorInput& in) {
  msg::ControlCommand m;
  m.U0(Arr<4>(c.U0));
  m.U(Arr<4>(c.U));
  std::array<bool, 4> sat{};
  for (int i = 0; i < 4; ++i) sat[i] = (c.saturated_mask & (1u << i)) != 0;
  m.saturated(sat);
  m.F_total_N(in.F_total_N);
  m.M_B_Nm(Arr<3>(in.M_B_Nm));
  return m;
}

core::ControlOutput ControlOutputFromMsg(const msg::ControlCommand& m) {
  core::ControlOutput c;
  c.U0 = V4(m.U0());
  c.U = V4(m.U());
  c.saturated_mask = 0;
  for (int i = 0; i < 4; ++i) {
    if (m.saturated()[i]) c.saturated_mask |= static_cast<std::uint8_t>(1u << i);
  }
  return c;
}

core::QuadrotorInput QuadrotorInputFromMsg(const msg::ControlCommand& m) {
  core::QuadrotorInput in;
  in.F_total_N = m.F_total_N();
  in.M_B_Nm = V3(m.M_B_Nm());
  return in;
}

msg::DisturbanceEstimate ToMsg(const core::Vec4& Dhat, const core::Vec4& z) {
  msg::DisturbanceEstimate m;
  m.Dhat(Arr<4>(Dhat));
  m.z(Arr<4>(z));
  return m;
}

core::Vec4 DhatFromMsg(const msg::DisturbanceEstimate& m) {
  return V4(m.Dhat());
}
core::Vec4 DhatFromMsg(const msg::LandingStatus& m) {
  return V4(m.Dhat());
}

msg::VesselTruth ToMsg(const core::VesselDisturbanceTerms& d) {
  msg::VesselTruth m;
  m.d_tf_N(Arr<3>(d.d_tf));
  m.d_t4_Nm(d.d_t4);
  return m;
}

core::VesselDisturbanceTerms VesselTruthFromMsg(const msg::VesselTruth& m) {
  core::VesselDisturbanceTerms d;
  d.d_tf = V3(m.d_tf_N());
  d.d_t4 = m.d_t4_Nm();
  return d;
}

msg::QuadrotorTruth ToMsg(const core::QuadrotorDisturbanceTerms& d) {
  msg::QuadrotorTruth m;
  m.d_f_N(Arr<3>(d.d_f_N));
  m.d_m_Nm(Arr<3>(d.d_m_Nm));
  return m;
}

core::QuadrotorDisturbanceTerms QuadrotorTruthFromMsg(const msg::QuadrotorTruth& m) {
  core::QuadrotorDisturbanceTerms d;
  d.d_f_N = V3(m.d_f_N());
  d.d_m_Nm = V3(m.d_m_Nm());
  return d;
}

namespace {
template <typename M>
M Stamped(M m, std::int64_t k, double t_s) {
  StampNow(m.stamp(), static_cast<std::uint64_t>(k), t_s);
  return m;
}
}  // namespace

msg::VesselState StateMsgOf(const sim::VesselSample& v) {
  msg::VesselState m = ToMsg(v.state, v.kinematics);
  const msg::VesselTruth t = ToMsg(v.truth);
  m.truth_d_tf_N(t.d_tf_N());
  m.truth_d_t4_Nm(t.d_t4_Nm());
  const core::DeckSensorError& e = v.sensor_error;
  m.truth_sensor_error({e.z2_m, e.w2_mps, e.heave_acc_mps2, e.roll_rad, e.pitch_rad,
                        e.roll_rate_radps, e.pitch_rate_radps});
  m.deck_roll_rad(v.deck.roll_rad);
  m.deck_pitch_rad(v.deck.pitch_rad);
  m.deck_roll_rate_radps(v.deck.roll_rate_radps);
  m.deck_pitch_rate_radps(v.deck.pitch_rate_radps);
  return Stamped(m, v.k, v.t_s);
}
msg::VesselTruth TruthOf(const msg::VesselState& m) {
  msg::VesselTruth t;
  t.stamp(m.stamp());
  t.d_tf_N(m.truth_d_tf_N());
  t.d_t4_Nm(m.truth_d_t4_Nm());
  t.sensor_error(m.truth_sensor_error());
  return t;
}
core::DeckSensorError SensorErrorFromMsg(const msg::VesselTruth& m) {
  const auto& a = m.sensor_error();
  return {a[0], a[1], a[2], a[3], a[4], a[5], a[6]};
}
msg::QuadrotorState StateMsgOf(const sim::QuadrotorSample& q) {
  msg::QuadrotorState m = ToMsg(q.state);
  m.command_seq(q.command_k == sim::kNoCommand ? kNoCommandSeq
                                               : static_cast<std::uint64_t>(q.command_k));
  m.autopilot_hold(q.autopilot_hold);
  m.on_deck(q.on_deck);
  const msg::QuadrotorTruth t = ToMsg(q.truth);
  m.truth_d_f_N(t.d_f_N());
  m.truth_d_m_Nm(t.d_m_Nm());
  return Stamped(m, q.k, q.t_s);
}
msg::QuadrotorTruth TruthOf(const msg::QuadrotorState& m) {
  msg::QuadrotorTruth t;
  t.stamp(m.stamp());
  t.d_f_N(m.truth_d_f_N());
  t.d_m_Nm(m.truth_d_m_Nm());
  return t;
}
msg::DisturbanceEstimate EstimateMsgOf(const sim::EstimateSample& e) {
  msg::DisturbanceEstimate m = ToMsg(e.Dhat, e.z);
  m.next_base(Arr<4>(e.next.base));
  m.next_gain(Arr<4>(e.next.gain));
  m.next_command_seq(e.next_command_k == sim::kNoCommand
                         ? kNoCommandSeq
                         : static_cast<std::uint64_t>(e.next_command_k));
  return Stamped(m, e.k, e.t_s);
}
msg::ControlCommand CommandMsgOf(const sim::CommandSample& c) {
  return Stamped(ToMsg(c.control, c.input), c.k, c.t_s);
}
msg::LandingStatus StatusMsgOf(const sim::CommandSample& c) {
  msg::LandingStatus m;
  m.e1(Arr<4>(c.e1));
  m.e2(Arr<4>(c.e2));
  m.within_touchdown_band(c.within_touchdown_band);
  m.flight_mode(static_cast<std::uint8_t>(c.mode));
  m.landing_phase(static_cast<std::uint8_t>(c.phase));
  m.Dhat(Arr<4>(c.Dhat));
  m.forecast_valid(c.forecast.valid);
  m.forecast_horizon_s(c.forecast.horizon_s);
  m.forecast_heave_m(c.forecast.heave_m);
  m.forecast_heave_rate_mps(c.forecast.heave_rate_mps);
  m.forecast_deck_roll_rad(c.forecast.roll_rad);
  m.forecast_deck_pitch_rad(c.forecast.pitch_rad);
  m.horizontal_dhat(c.horizontal_dhat);
  m.deck_estimated(c.deck_estimate.has_value());
  if (c.deck_estimate) {
    m.deck_estimate(c.deck_estimate->value);
    m.deck_estimate_sd(c.deck_estimate->sd);
  }
  m.estimate_seq(c.estimate_k == sim::kNoCommand ? kNoCommandSeq
                                                 : static_cast<std::uint64_t>(c.estimate_k));
  return Stamped(m, c.k, c.t_s);
}
msg::Touchdown TouchdownMsgOf(const sim::TouchdownSample& t) {
  msg::Touchdown m;
  m.seq(static_cast<std::uint64_t>(t.k));
  m.sim_time_s(t.t_s);
  m.sink_speed_mps(t.sink_speed_mps);
  m.miss_distance_m(t.miss_distance_m);
  m.deck_roll_rad(t.deck_roll_rad);
  m.deck_pitch_rad(t.deck_pitch_rad);
  m.deck_heave_rate_mps(t.deck_heave_rate_mps);
  m.roll_rad(t.roll_rad);
  m.pitch_rad(t.pitch_rad);
  m.within_limits(t.within_limits());
  m.outside(t.outside.substr(0, 96));
  return m;
}
sim::QuadrotorSample QuadrotorSampleFromMsg(const msg::QuadrotorState& m) {
  sim::QuadrotorSample q;
  q.k = static_cast<std::int64_t>(m.stamp().seq());
  q.t_s = m.stamp().sim_time_s();
  q.state = QuadrotorStateFromMsg(m);
  q.command_k = m.command_seq() == kNoCommandSeq ? sim::kNoCommand
                                                 : static_cast<std::int64_t>(m.command_seq());
  q.autopilot_hold = m.autopilot_hold();
  q.on_deck = m.on_deck();
  q.truth = QuadrotorTruthFromMsg(TruthOf(m));
  return q;
}
sim::VesselSample VesselSampleFromMsg(const msg::VesselState& m) {
  sim::VesselSample v;
  v.k = static_cast<std::int64_t>(m.stamp().seq());
  v.t_s = m.stamp().sim_time_s();
  v.state = VesselStateFromMsg(m);
  v.kinematics = VesselKinematicsFromMsg(m);
  v.deck = {m.deck_roll_rad(), m.deck_pitch_rad(), m.deck_roll_rate_radps(),
            m.deck_pitch_rate_radps()};
  const msg::VesselTruth t = TruthOf(m);
  v.truth = VesselTruthFromMsg(t);
  v.sensor_error = SensorErrorFromMsg(t);
  return v;
}
sim::EstimateSample EstimateSampleFromMsg(const msg::DisturbanceEstimate& m) {
  sim::EstimateSample e;
  e.k = static_cast<std::int64_t>(m.stamp().seq());
  e.t_s = m.stamp().sim_time_s();
  e.Dhat = V4(m.Dhat());
  e.z = V4(m.z());
  e.next.base = V4(m.next_base());
  e.next.gain = V4(m.next_gain());
  e.next_command_k = m.next_command_seq() == kNoCommandSeq
                         ? sim::kNoCommand
                         : static_cast<std::int64_t>(m.next_command_seq());
  return e;
}
sim::CommandSample CommandSampleFromMsg(const msg::ControlCommand& m) {
  sim::CommandSample c;
  c.k = static_cast<std::int64_t>(m.stamp().seq());
  c.t_s = m.stamp().sim_time_s();
  c.control = ControlOutputFromMsg(m);
  c.input = QuadrotorInputFromMsg(m);
  return c;
}

bool FromStep(const sim::StepSamples& s, msg::VesselState& m) {
  if (!s.vessel) return false;
  m = StateMsgOf(*s.vessel);
  return true;
}
bool FromStep(const sim::StepSamples& s, msg::QuadrotorState& m) {
  if (!s.quadrotor) return false;
  m = StateMsgOf(*s.quadrotor);
  return true;
}
bool FromStep(const sim::StepSamples& s, msg::DisturbanceEstimate& m) {
  if (!s.estimate) return false;
  m = EstimateMsgOf(*s.estimate);
  return true;
}
bool FromStep(const sim::StepSamples& s, msg::ControlCommand& m) {
  if (!s.command || !s.command->finite()) return false;
  m = CommandMsgOf(*s.command);
  return true;
}
bool FromStep(const sim::StepSamples& s, msg::LandingStatus& m) {
  if (!s.command || !s.command->finite() || !s.status_due) return false;
  m = StatusMsgOf(*s.command);
  return true;
}
bool FromStep(const sim::StepSamples& s, msg::Touchdown& m) {
  if (!s.quadrotor || !s.quadrotor->touchdown) return false;
  m = TouchdownMsgOf(*s.quadrotor->touchdown);
  m.publish_system_ns(SystemNowNs());
  return true;
}

}  // namespace shipland::dds
