// The vessel's motion from an MCAP file: a ROS 2 bag's nav_msgs/msg/Odometry (the ship's INS
// or motion reference unit) or shipland's own export (shipland::msg::VesselState). Frames
// (docs/interfaces.md, "The vessel from ROS 2"): ROS's ENU world and FLU body (REP 103/105)
// are shipland's E (z up) and B2, so position and attitude map one to one; the body twist is
// turned into shipland's level-frame surge and sway, the earth-frame heave rate and the Euler
// rates of heading, deck roll and pitch.
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>

#include "ShiplandTypesPubSubTypes.h"
#include "shipland/dds/conversions.hpp"
#include "shipland/mcap/mcap.hpp"
#include "shipland/vessels/vessel_replay.hpp"

namespace shipland::vessels {

namespace {

constexpr const char* kOdometry = "nav_msgs/msg/Odometry";
constexpr const char* kVesselState = "shipland::msg::VesselState";
constexpr const char* kPoseStamped = "geometry_msgs/msg/PoseStamped";
constexpr const char* kTwistStamped = "geometry_msgs/msg/TwistStamped";

// XCDR1 little-endian reading of a ROS 2 message body (after the 4-byte encapsulation header):
// each primitive aligned to its size from the body's start.
class CdrIn {
 public:
  CdrIn(const std::vector<std::uint8_t>& d, std::string where, const char* type)
      : d_(d), where_(std::move(where)), type_(type) {
    if (d_.size() < 4 || d_[0] != 0x00 || d_[1] != 0x01) {
      throw vessels::StreamError(
          where_ + ": not a little-endian CDR message (encapsulation " +
          (d_.size() < 2 ? std::string("missing") : fmt::format("{:02x}{:02x}", d_[0], d_[1])) +
          ")");
    }
  }
  template <typename T>
  T Get() {
    at_ = (at_ + sizeof(T) - 1) / sizeof(T) * sizeof(T);
    Need(sizeof(T));
    T v;
    std::memcpy(&v, d_.data() + 4 + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  void String() {
    const auto n = Get<std::uint32_t>();
    Need(n);
    at_ += n;
  }
  void Doubles(double* out, int n) {
    for (int i = 0; i < n; ++i) out[i] = Get<double>();
  }

 private:
  void Need(std::size_t n) const {
    if (4 + at_ + n > d_.size()) {
      throw vessels::StreamError(
          fmt::format("{}: the message ends at byte {} of a field of {} (it does not decode as {})",
                      where_, d_.size(), n, type_));
    }
  }
  const std::vector<std::uint8_t>& d_;
  std::string where_;
  const char* type_;
  std::size_t at_ = 0;
};

struct Odometry : OdometryFields {
  std::int64_t sec = 0, nanosec = 0;  // header.stamp
};

Odometry DecodeOdometry(const mcap::Message& m, const std::string& where) {
  CdrIn in(m.data, where, kOdometry);
  Odometry o;
  o.sec = in.Get<std::int32_t>();
  o.nanosec = in.Get<std::uint32_t>();
  in.String();  // header.frame_id
  in.String();  // child_frame_id
  double covariance[36];
  in.Doubles(o.position, 3);
  in.Doubles(o.orientation, 4);  // x, y, z, w
  in.Doubles(covariance, 36);
  in.Doubles(o.linear, 3);
  in.Doubles(o.angular, 3);
  in.Doubles(covariance, 36);
  return o;
}

// geometry_msgs/msg/PoseStamped (pose into o) or TwistStamped (twist into o), with the stamp.
void DecodeStamped(const mcap::Message& m, const std::string& where, bool pose, Odometry& o) {
  CdrIn in(m.data, where, pose ? kPoseStamped : kTwistStamped);
  o.sec = in.Get<std::int32_t>();
  o.nanosec = in.Get<std::uint32_t>();
  in.String();  // header.frame_id
  if (pose) {
    in.Doubles(o.position, 3);
    in.Doubles(o.orientation, 4);
  } else {
    in.Doubles(o.linear, 3);
    in.Doubles(o.angular, 3);
  }
}

}  // namespace

vessels::MotionSample MotionOfOdometry(const OdometryFields& o, const std::string& where) {
  Eigen::Quaterniond q(o.orientation[3], o.orientation[0], o.orientation[1], o.orientation[2]);
  if (!(std::abs(q.norm() - 1.0) < 1e-3)) {
    throw vessels::StreamError(
        fmt::format("{}: pose.orientation is not a unit quaternion (norm {})", where, q.norm()));
  }
  q.normalize();
  const Eigen::Matrix3d R = q.toRotationMatrix();  // FLU body to ENU
  vessels::MotionSample s;
  // Z-Y-X Euler angles: R = Rz(psi) Ry(theta) Rx(phi), as shipland's deck attitude (L4).
  s.psi2_rad = std::atan2(R(1, 0), R(0, 0));
  s.pitch_rad = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  s.roll_rad = std::atan2(R(2, 1), R(2, 2));
  s.x2_m = o.position[0];
  s.y2_m = o.position[1];
  s.z2_m = o.position[2];
  const Eigen::Vector3d v_e = R * Eigen::Vector3d(o.linear[0], o.linear[1], o.linear[2]);
  const double c = std::cos(s.psi2_rad), sn = std::sin(s.psi2_rad);
  s.u2_mps = c * v_e.x() + sn * v_e.y();  // along the heading, level
  s.v2_mps = -sn * v_e.x() + c * v_e.y();
  s.w2_mps = v_e.z();  // heave rate, up
  const double p = o.angular[0], qb = o.angular[1], r = o.angular[2];
  const double cp = std::cos(s.roll_rad), sp = std::sin(s.roll_rad);
  const double ct = std::cos(s.pitch_rad), tt = std::tan(s.pitch_rad);
  s.roll_rate_radps = p + (qb * sp + r * cp) * tt;
  s.pitch_rate_radps = qb * cp - r * sp;
  s.r2_radps = (qb * sp + r * cp) / ct;
  return s;
}

namespace {

// Odometry carries no accelerations: the heave's and the yaw's by central differences of
// the rates (one-sided at the ends), as the CSV reader derives them (without its average).
void DifferentiateRates(std::vector<vessels::MotionSample>& v) {
  std::vector<double> t, w, r;
  for (const auto& m : v) {
    t.push_back(m.t_s);
    w.push_back(m.w2_mps);
    r.push_back(m.r2_radps);
  }
  const auto heave_acc = vessels::Derivative(t, w, 0.0), yaw_acc = vessels::Derivative(t, r, 0.0);
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i].heave_acc_mps2 = heave_acc[i];
    v[i].yaw_acc_radps2 = yaw_acc[i];
  }
}

std::string Listing(const mcap::ReadResult& r) {
  std::string out;
  for (const auto& [id, c] : r.channels) {
    const auto s = r.schemas.find(c.schema_id);
    out += fmt::format("\n  {} ({}, {} message(s))", c.topic,
                       s == r.schemas.end() ? "no schema" : s->second.name,
                       r.counts.count(id) ? r.counts.at(id) : 0);
  }
  return out.empty() ? " none" : out;
}

bool Replayable(const mcap::ReadResult& r, const mcap::Channel& c, std::string* type) {
  const auto s = r.schemas.find(c.schema_id);
  *type = s == r.schemas.end() ? "" : s->second.name;
  return c.message_encoding == "cdr" &&
         (*type == kOdometry || *type == kVesselState || *type == kPoseStamped);
}

// The channel to replay: the one named, or the only one of a type shipland replays.
const mcap::Channel& ChooseChannel(const std::string& file, const mcap::ReadResult& r,
                                   const std::string& topic, std::string* type) {
  const std::string kinds = fmt::format("{}, {} (with {}) or {} (cdr)", kOdometry, kPoseStamped,
                                        kTwistStamped, kVesselState);
  const mcap::Channel* chosen = nullptr;
  for (const auto& [id, c] : r.channels) {
    std::string t;
    if (!topic.empty() && c.topic == topic) {
      if (!Replayable(r, c, &t)) {
        throw vessels::StreamError(fmt::format(
            "{}: topic {} is {} ({}); shipland replays {}. The file's topics:{}", file, topic,
            t.empty() ? "without a schema" : t, c.message_encoding, kinds, Listing(r)));
      }
      chosen = &c;
    } else if (topic.empty() && Replayable(r, c, &t)) {
      if (chosen != nullptr) {
        throw vessels::StreamError(fmt::format(
            "{}: more than one topic is {}; name one (vessel.source.topic, --replay-topic). "
            "The file's topics:{}",
            file, kinds, Listing(r)));
      }
      chosen = &c;
    }
  }
  if (chosen == nullptr) {
    throw vessels::StreamError(
        topic.empty()
            ? fmt::format("{}: no topic is {}. The file's topics:{}", file, kinds, Listing(r))
            : fmt::format("{}: no topic {}. The file's topics:{}", file, topic, Listing(r)));
  }
  Replayable(r, *chosen, type);
  return *chosen;
}

// The messages of a channel in log-time order, each with where it is for messages.
std::vector<std::pair<const mcap::Message*, std::string>> MessagesOf(const mcap::ReadResult& r,
                                                                     const mcap::Channel& c,
                                                                     const std::string& file) {
  std::vector<std::pair<const mcap::Message*, std::string>> out;
  for (const auto& m : r.messages) {
    if (m.channel == c.id) {
      out.emplace_back(&m, fmt::format("{}: {} message {}", file, c.topic, out.size()));
    }
  }
  return out;
}

// The TwistStamped topic beside a PoseStamped one: the file's only one, or the one in the
// pose's namespace (/ship/pose with /ship/twist).
const mcap::Channel& TwistBeside(const mcap::ReadResult& r, const mcap::Channel& pose,
                                 const std::string& file) {
  std::vector<const mcap::Channel*> twists;
  for (const auto& [id, c] : r.channels) {
    const auto s = r.schemas.find(c.schema_id);
    if (s != r.schemas.end() && s->second.name == kTwistStamped && c.message_encoding == "cdr")
      twists.push_back(&c);
  }
  const std::string ns = pose.topic.substr(0, pose.topic.rfind('/') + 1);
  if (twists.size() > 1) {
    std::vector<const mcap::Channel*> near;
    for (const auto* c : twists) {
      if (c->topic.rfind(ns, 0) == 0 && c->topic.find('/', ns.size()) == std::string::npos)
        near.push_back(c);
    }
    twists = near;
  }
  if (twists.size() != 1) {
    throw vessels::StreamError(fmt::format(
        "{}: {} is {}: its motion needs the one {} topic beside it ({} found{}). The file's "
        "topics:{}",
        file, pose.topic, kPoseStamped, kTwistStamped, twists.size(),
        twists.empty() ? "" : fmt::format(" in {}", ns), Listing(r)));
  }
  return *twists.front();
}

// Odometry, or PoseStamped with the TwistStamped at or before each pose: motion samples by
// header.stamp (a bag without stamps: the log time), in seconds from the first.
std::vector<std::pair<double, vessels::MotionSample>> RosMotion(const mcap::ReadResult& r,
                                                                const mcap::Channel& channel,
                                                                const std::string& file,
                                                                const std::string& type) {
  std::vector<std::pair<Odometry, std::string>> decoded;
  for (const auto& [m, where] : MessagesOf(r, channel, file)) {
    Odometry o = type == kOdometry ? DecodeOdometry(*m, where) : Odometry{};
    if (type == kPoseStamped) DecodeStamped(*m, where, true, o);
    if (o.sec == 0 && o.nanosec == 0) {
      o.sec = static_cast<std::int64_t>(m->log_time / 1000000000U);
      o.nanosec = static_cast<std::int64_t>(m->log_time % 1000000000U);
    }
    decoded.emplace_back(o, where);
  }
  if (type == kPoseStamped) {
    std::vector<Odometry> twists;
    for (const auto& [m, where] : MessagesOf(r, TwistBeside(r, channel, file), file)) {
      twists.emplace_back();
      DecodeStamped(*m, where, false, twists.back());
    }
    std::size_t k = 0;
    for (auto& entry : decoded) {
      Odometry& o = entry.first;  // not a structured binding: the lambda captures it
      auto before = [&](const Odometry& t) {
        return t.sec < o.sec || (t.sec == o.sec && t.nanosec <= o.nanosec);
      };
      while (k + 1 < twists.size() && before(twists[k + 1])) ++k;
      if (twists.empty()) throw vessels::StreamError(file + ": the twist topic has no message");
      std::copy(twists[k].linear, twists[k].linear + 3, o.linear);
      std::copy(twists[k].angular, twists[k].angular + 3, o.angular);
    }
  }
  std::vector<std::pair<double, vessels::MotionSample>> out;
  for (const auto& [o, where] : decoded) {
    // In integers first: a 1.7e9 s stamp as a double is 0.2 us coarse.
    const Odometry& first = decoded.front().first;
    const double t = static_cast<double>(o.sec - first.sec) +
                     static_cast<double>(o.nanosec - first.nanosec) * 1e-9;
    out.emplace_back(t, MotionOfOdometry(o, where));
  }
  return out;
}

// shipland's own export: VesselState with the truth it carried (into out).
std::vector<std::pair<double, vessels::MotionSample>> VesselStates(const mcap::ReadResult& r,
                                                                   const mcap::Channel& channel,
                                                                   const std::string& file,
                                                                   McapVessel& out) {
  std::vector<std::pair<double, vessels::MotionSample>> samples;
  for (const auto& [m, where] : MessagesOf(r, channel, file)) {
    msg::VesselStatePubSubType pst;
    msg::VesselState v;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(
        static_cast<std::uint32_t>(m->data.size()));
    std::memcpy(payload.data, m->data.data(), m->data.size());
    payload.length = static_cast<std::uint32_t>(m->data.size());
    bool ok = false;
    try {
      ok = pst.deserialize(&payload, &v);
    } catch (const std::exception&) {
    }
    if (!ok) throw vessels::StreamError(where + ": does not decode as " + kVesselState);
    const vessels::MotionSample s = MotionOf(v);
    out.truth.emplace_back(s.t_s, dds::VesselTruthFromMsg(dds::TruthOf(v)));
    out.sensor_error.emplace_back(s.t_s, dds::SensorErrorFromMsg(dds::TruthOf(v)));
    samples.emplace_back(s.t_s, s);
  }
  return samples;
}

}  // namespace

McapVessel LoadMcapVessel(const std::string& file, const std::string& topic) {
  mcap::ReadResult r;
  try {
    r = mcap::Read(file);
  } catch (const mcap::McapError& e) {
    throw vessels::StreamError(e.what());
  }
  return McapVesselOf(r, file, topic);
}

McapVessel McapVesselOf(const mcap::ReadResult& r, const std::string& file,
                        const std::string& topic) {
  if (!r.complete) {
    throw vessels::StreamError(file +
                               ": the MCAP file is cut short (no data end and footer: a "
                               "writer that did not close it, or a truncated copy)");
  }
  std::string type;
  const mcap::Channel& channel = ChooseChannel(file, r, topic, &type);
  McapVessel out;
  out.stream.source = file + " " + channel.topic;
  out.topic = channel.topic;
  out.type = type;
  const std::vector<std::pair<double, vessels::MotionSample>> samples =
      type == kVesselState ? VesselStates(r, channel, file, out)
                           : RosMotion(r, channel, file, type);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    vessels::MotionSample s = samples[i].second;
    s.t_s = samples[i].first;
    const std::string where = fmt::format("{}: {} message {}", file, channel.topic, i);
    for (const double x : {s.t_s, s.x2_m, s.y2_m, s.z2_m, s.psi2_rad, s.u2_mps, s.v2_mps, s.w2_mps,
                           s.r2_radps, s.heave_acc_mps2, s.yaw_acc_radps2, s.roll_rad, s.pitch_rad,
                           s.roll_rate_radps, s.pitch_rate_radps}) {
      if (!std::isfinite(x)) throw vessels::StreamError(where + ": a value is not finite");
    }
    if (!out.stream.samples.empty() && s.t_s <= out.stream.samples.back().t_s) {
      if (s.t_s == out.stream.samples.back().t_s) continue;  // a repeated sample
      throw vessels::StreamError(fmt::format("{}: time {} s goes back from {} s", where, s.t_s,
                                             out.stream.samples.back().t_s));
    }
    out.stream.samples.push_back(s);
  }
  if (out.stream.samples.size() < 2) {
    throw vessels::StreamError(fmt::format("{}: topic {} has {} message(s); a replay needs two",
                                           file, channel.topic, out.stream.samples.size()));
  }
  if (type != kVesselState) {
    // atan2's heading jumps at +-pi; the ship's does not.
    if (const int wraps = vessels::UnwrapHeading(out.stream.samples, out.stream.source)) {
      out.stream.notes.push_back(
          fmt::format("heading unwrapped across +-pi at {} sample(s)", wraps));
    }
    DifferentiateRates(out.stream.samples);
  }
  for (std::size_t i = 0; i < out.stream.samples.size(); ++i) {
    const std::string outside = vessels::OutsideEnvelope(out.stream.samples[i]);
    if (!outside.empty()) {
      throw vessels::StreamError(
          fmt::format("{}: {} sample {}: {}", file, channel.topic, i, outside));
    }
  }
  return out;
}

}  // namespace shipland::vessels
