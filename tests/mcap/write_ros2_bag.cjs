// Writes a ROS 2 bag in MCAP form as `ros2 bag record` would (profile ros2, ros2msg schemas,
// cdr messages), with the libraries Foxglove uses (@mcap/core's writer, lz4 chunks; the ROS 2
// .msg parser and CDR writer): a ship's nav_msgs/msg/Odometry on /ship/odom at 20 Hz for
// DURATION seconds (ENU world, FLU body; heave, heading, surge, sway, roll and pitch moving),
// beside an unrelated std_msgs/msg/String on /ship/status. The ship's motion at each message
// goes to OUT.csv (t, x, y, z, psi, roll, pitch, level-frame surge u and sway v, heave rate w:
// heading rate r: what the replay must reproduce).
//
//   node write_ros2_bag.cjs OUT.mcap [DURATION] [--bad-message] [--pose-twist] [--from LOG.csv]
// --bad-message: the 10th Odometry message is cut to 40 bytes (it does not decode).
// --pose-twist: the motion as geometry_msgs/msg/PoseStamped on /ship/pose with
//               geometry_msgs/msg/TwistStamped on /ship/twist instead (the twist in the body
//               frame, 2 ms before each pose; a second, unrelated twist topic /other/twist).
// --from LOG.csv: the ship's motion is a CSV motion log's rows (tools/make_mru_log.py: t_s,
//               x_m, y_m, heave_m, heave_rate_mps, roll_deg, pitch_deg, their rates in degps,
//               heading_rad, yaw_rate_radps, surge_mps, sway_mps), one message per row, as
//               they are (noise and all); DURATION is then the log's.
"use strict";
const path = require("path");
const fs = require("fs");
const npm = require("module").createRequire(
  path.join(path.resolve(process.env.SHIPLAND_NPM || path.join(__dirname, "../../build/npm")), "noop.js"));
const { McapWriter } = npm("@mcap/core");
const { parse } = npm("@foxglove/rosmsg");
const { MessageWriter } = npm("@foxglove/rosmsg2-serialization");
const lz4js = npm("lz4js");

// nav_msgs/msg/Odometry with its dependencies, in the ros2msg schema form of a ROS 2 bag.
const kOdometry = `std_msgs/Header header
string child_frame_id
geometry_msgs/PoseWithCovariance pose
geometry_msgs/TwistWithCovariance twist
================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
================================================================================
MSG: geometry_msgs/PoseWithCovariance
geometry_msgs/Pose pose
float64[36] covariance
================================================================================
MSG: geometry_msgs/Pose
geometry_msgs/Point position
geometry_msgs/Quaternion orientation
================================================================================
MSG: geometry_msgs/Point
float64 x
float64 y
float64 z
================================================================================
MSG: geometry_msgs/Quaternion
float64 x 0
float64 y 0
float64 z 0
float64 w 1
================================================================================
MSG: geometry_msgs/TwistWithCovariance
geometry_msgs/Twist twist
float64[36] covariance
================================================================================
MSG: geometry_msgs/Twist
geometry_msgs/Vector3 linear
geometry_msgs/Vector3 angular
================================================================================
MSG: geometry_msgs/Vector3
float64 x
float64 y
float64 z
`;
const kString = "string data\n";
const kDeps = kOdometry.slice(kOdometry.indexOf("=".repeat(80)));
const kPoseStamped = "std_msgs/Header header\ngeometry_msgs/Pose pose\n" + kDeps;
const kTwistStamped = "std_msgs/Header header\ngeometry_msgs/Twist twist\n" + kDeps;

// The ship: heading, heave, roll and pitch as sines; 4 m/s surge, 0.3 m/s sway (level frame).
function ship(t) {
  const psi = 0.4 + 0.05 * Math.sin(0.2 * t), dpsi = 0.01 * Math.cos(0.2 * t);
  const roll = 0.03 * Math.sin(0.7 * t), droll = 0.021 * Math.cos(0.7 * t);
  const pitch = 0.015 * Math.sin(0.5 * t + 1), dpitch = 0.0075 * Math.cos(0.5 * t + 1);
  const z = 0.6 * Math.sin(0.8 * t), dz = 0.48 * Math.cos(0.8 * t);
  return { psi, dpsi, roll, droll, pitch, dpitch, z, dz, u: 4.0, v: 0.3 };
}

// R = Rz(psi) Ry(pitch) Rx(roll) as rows, and its quaternion.
function rotation(psi, th, ph) {
  const [cy, sy, cp, sp, cr, sr] = [Math.cos(psi), Math.sin(psi), Math.cos(th), Math.sin(th), Math.cos(ph), Math.sin(ph)];
  return [
    [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
    [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
    [-sp, cp * sr, cp * cr],
  ];
}
function quaternion(psi, th, ph) {
  const [cy, sy, cp, sp, cr, sr] = [Math.cos(psi / 2), Math.sin(psi / 2), Math.cos(th / 2), Math.sin(th / 2), Math.cos(ph / 2), Math.sin(ph / 2)];
  return { w: cr * cp * cy + sr * sp * sy, x: sr * cp * cy - cr * sp * sy, y: cr * sp * cy + sr * cp * sy, z: cr * cp * sy - sr * sp * cy };
}

// A motion log's rows as ship() samples, with their times and positions.
function fromLog(file) {
  const lines = fs.readFileSync(file, "utf8").trim().split(/\r?\n/);
  const names = lines[0].split(",");
  const deg = Math.PI / 180;
  return lines.slice(1).map((line) => {
    const c = Object.fromEntries(line.split(",").map((v, i) => [names[i], Number(v)]));
    return {
      t: c.t_s, x: c.x_m, y: c.y_m, psi: c.heading_rad, dpsi: c.yaw_rate_radps,
      roll: c.roll_deg * deg, droll: c.roll_rate_degps * deg,
      pitch: c.pitch_deg * deg, dpitch: c.pitch_rate_degps * deg,
      z: c.heave_m, dz: c.heave_rate_mps, u: c.surge_mps, v: c.sway_mps,
    };
  });
}

async function main() {
  const args = process.argv.slice(2);
  const bad = args.includes("--bad-message");
  const poseTwist = args.includes("--pose-twist");
  const fromAt = args.indexOf("--from");
  const log = fromAt >= 0 ? fromLog(args[fromAt + 1]) : null;
  const [out, durationText] = args.filter((a, i) => !a.startsWith("--") && (fromAt < 0 || i !== fromAt + 1));
  const duration = log ? log[log.length - 1].t : Number(durationText || 20);
  const chunks = [];
  let position = 0n;
  const writable = {
    position: () => position,
    write: async (b) => { chunks.push(Buffer.from(b)); position += BigInt(b.byteLength); },
  };
  const writer = new McapWriter({
    writable, chunkSize: 16384,
    compressChunk: (data) => ({ compression: "lz4", compressedData: Uint8Array.from(lz4js.compress(data)) }),
  });
  await writer.start({ profile: "ros2", library: "shipland test bag writer" });
  const odomSchema = await writer.registerSchema({ name: "nav_msgs/msg/Odometry", encoding: "ros2msg", data: Buffer.from(kOdometry) });
  const stringSchema = await writer.registerSchema({ name: "std_msgs/msg/String", encoding: "ros2msg", data: Buffer.from(kString) });
  const odom = await writer.registerChannel({ topic: "/ship/odom", schemaId: odomSchema, messageEncoding: "cdr", metadata: new Map() });
  const status = await writer.registerChannel({ topic: "/ship/status", schemaId: stringSchema, messageEncoding: "cdr", metadata: new Map() });
  const odomWriter = new MessageWriter(parse(kOdometry, { ros2: true }));
  let pose, twist, other, poseWriter, twistWriter;
  if (poseTwist) {
    const ps = await writer.registerSchema({ name: "geometry_msgs/msg/PoseStamped", encoding: "ros2msg", data: Buffer.from(kPoseStamped) });
    const ts = await writer.registerSchema({ name: "geometry_msgs/msg/TwistStamped", encoding: "ros2msg", data: Buffer.from(kTwistStamped) });
    pose = await writer.registerChannel({ topic: "/ship/pose", schemaId: ps, messageEncoding: "cdr", metadata: new Map() });
    twist = await writer.registerChannel({ topic: "/ship/twist", schemaId: ts, messageEncoding: "cdr", metadata: new Map() });
    other = await writer.registerChannel({ topic: "/other/twist", schemaId: ts, messageEncoding: "cdr", metadata: new Map() });
    poseWriter = new MessageWriter(parse(kPoseStamped, { ros2: true }));
    twistWriter = new MessageWriter(parse(kTwistStamped, { ros2: true }));
  }
  const stringWriter = new MessageWriter(parse(kString, { ros2: true }));
  const t0 = 1766000000;  // header.stamp of the first message, s
  const truth = ["t,x,y,z,psi,roll,pitch,u,v,w,r"];
  let x = 0, y = 0;
  const dt = 0.05;
  for (let k = 0; log ? k < log.length : k * dt <= duration + 1e-9; ++k) {
    const t = log ? log[k].t : k * dt;
    const s = log ? log[k] : ship(t);
    if (log) {
      x = s.x;
      y = s.y;
    } else if (k > 0) {  // the level-frame velocity, integrated exactly enough for a position
      x += (s.u * Math.cos(s.psi) - s.v * Math.sin(s.psi)) * dt;
      y += (s.u * Math.sin(s.psi) + s.v * Math.cos(s.psi)) * dt;
    }
    const R = rotation(s.psi, s.pitch, s.roll);
    // Earth-frame velocity, into the body frame (R^T v).
    const vE = [s.u * Math.cos(s.psi) - s.v * Math.sin(s.psi), s.u * Math.sin(s.psi) + s.v * Math.cos(s.psi), s.dz];
    const vB = [0, 1, 2].map((j) => R[0][j] * vE[0] + R[1][j] * vE[1] + R[2][j] * vE[2]);
    // Body rates of the Euler rates (Z-Y-X).
    const p = s.droll - Math.sin(s.pitch) * s.dpsi;
    const q = Math.cos(s.roll) * s.dpitch + Math.sin(s.roll) * Math.cos(s.pitch) * s.dpsi;
    const r = -Math.sin(s.roll) * s.dpitch + Math.cos(s.roll) * Math.cos(s.pitch) * s.dpsi;
    const stampNs = BigInt(t0) * 1000000000n + BigInt(Math.round(t * 1e9));
    const message = {
      header: { stamp: { sec: t0 + Math.floor(t + 1e-9), nanosec: Number(stampNs % 1000000000n) }, frame_id: "odom" },
      child_frame_id: "base_link",
      pose: { pose: { position: { x, y, z: s.z }, orientation: quaternion(s.psi, s.pitch, s.roll) }, covariance: new Array(36).fill(0) },
      twist: { twist: { linear: { x: vB[0], y: vB[1], z: vB[2] }, angular: { x: p, y: q, z: r } }, covariance: new Array(36).fill(0) },
    };
    const logTime = stampNs + 2000000n;  // received 2 ms after the measurement
    if (poseTwist) {
      const twistStamp = stampNs - 2000000n;  // the twist 2 ms before its pose
      const tw = { header: { stamp: { sec: Number(twistStamp / 1000000000n), nanosec: Number(twistStamp % 1000000000n) }, frame_id: "base_link" }, twist: message.twist.twist };
      const noise = { header: tw.header, twist: { linear: { x: 99, y: 99, z: 99 }, angular: { x: 9, y: 9, z: 9 } } };
      await writer.addMessage({ channelId: twist, sequence: k, logTime: logTime - 4000000n, publishTime: logTime - 4000000n, data: twistWriter.writeMessage(tw) });
      await writer.addMessage({ channelId: other, sequence: k, logTime: logTime - 3000000n, publishTime: logTime - 3000000n, data: twistWriter.writeMessage(noise) });
      await writer.addMessage({ channelId: pose, sequence: k, logTime, publishTime: logTime, data: poseWriter.writeMessage({ header: message.header, pose: message.pose.pose }) });
    } else {
      let data = odomWriter.writeMessage(message);
      if (bad && k === 9) data = data.slice(0, 40);
      await writer.addMessage({ channelId: odom, sequence: k, logTime, publishTime: logTime, data });
    }
    if (k % 20 === 0) {
      await writer.addMessage({ channelId: status, sequence: k / 20, logTime, publishTime: logTime, data: stringWriter.writeMessage({ data: `ok at ${t.toFixed(1)} s` }) });
    }
    truth.push([t, x, y, s.z, s.psi, s.roll, s.pitch, s.u, s.v, s.dz, s.dpsi].map((v) => String(v)).join(","));
  }
  await writer.end();
  fs.writeFileSync(out, Buffer.concat(chunks));
  fs.writeFileSync(out.replace(/\.mcap$/, "") + ".csv", truth.join("\n") + "\n");
}

main().catch((e) => {
  console.error(e.stack || String(e));
  process.exit(1);
});
