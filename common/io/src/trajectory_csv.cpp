#include "shipland/io/trajectory_csv.hpp"

#include <fmt/compile.h>
#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <iterator>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace shipland::io {

const std::array<const char*, TrajectoryRow::kColumns>& TrajectoryColumns() {
  // A plain array first, so that a name too few or too many does not compile.
  static constexpr const char* kNames[] = {
      "t", "z_e", "phi_e", "theta_e", "psi_e", "dz_e", "p_e", "q_e", "r_e", "U0_1", "U0_2", "U0_3",
      "U0_4", "U_1", "U_2", "U_3", "U_4", "Dhat_1", "Dhat_2", "Dhat_3", "Dhat_4", "D_1", "D_2",
      "D_3", "D_4", "z1", "phi1", "theta1", "psi1", "u1", "v1", "w1", "p1", "q1", "r1", "z2",
      "psi2", "u2", "v2", "w2", "r2", "sat_mask", "F_total", "M_x", "M_y", "M_z", "heave_acc2",
      "yaw_acc2", "k",
      // After today's columns, as the format promises (docs/recording.md):
      "phi2", "theta2",
      // What the air side received of the deck (vessel.sensor; without one, the same).
      "z2_meas", "w2_meas", "phi2_meas", "theta2_meas",
      // Horizontal positions in E of the quadrotor and of the landing point (landing.point_m);
      // the landing's phase (LandingStatus.landing_phase) and whether the gear is on the deck.
      "x1", "y1", "xl", "yl", "phase", "on_deck",
      // landing.window: the deck forecast at t + fc_horizon (the final descent's touchdown
      // time), as the step made it; nan without one.
      "fc_horizon", "fc_z2", "fc_w2", "fc_phi2", "fc_theta2",
      // vessel.estimator: the deck the law used (the estimate at t) and the estimator's standard
      // deviation of heave, roll and pitch; nan without the estimator.
      "est_z2", "est_w2", "est_heave_acc2", "est_phi2", "est_theta2", "est_z2_sd", "est_phi2_sd",
      "est_theta2_sd",
      // landing.horizontal: the horizontal disturbance acceleration in E, true and as the loop's
      // observer had it (zero without the loop).
      "dh_x", "dh_y", "dhat_h_x", "dhat_h_y"};
  static_assert(std::size(kNames) == TrajectoryRow::kColumns);
  static const std::array<const char*, TrajectoryRow::kColumns> names = [] {
    std::array<const char*, TrajectoryRow::kColumns> a{};
    std::copy(std::begin(kNames), std::end(kNames), a.begin());
    return a;
  }();
  return names;
}

TrajectoryRow RowFromRecord(const sim::StepRecord& r) {
  TrajectoryRow row;
  auto* p = row.v.data();
  auto put4 = [&p](const core::Vec4& x) {
    for (int i = 0; i < 4; ++i) *p++ = x[i];
  };
  auto put3 = [&p](const core::Vec3& x) {
    for (int i = 0; i < 3; ++i) *p++ = x[i];
  };
  *p++ = r.t_s;
  put4(r.rel.e1);
  put4(r.rel.e2);
  put4(r.control.U0);
  put4(r.control.U);
  put4(r.Dhat);
  put4(r.D);
  *p++ = r.quadrotor.p_E_m.z();
  put3(r.quadrotor.eta_rad);
  put3(r.quadrotor.V_B_mps);
  put3(r.quadrotor.Omega_B_radps);
  *p++ = r.vessel.z2_m;
  *p++ = r.vessel.psi2_rad;
  *p++ = r.vessel.u2_mps;
  *p++ = r.vessel.v2_mps;
  *p++ = r.vessel.w2_mps;
  *p++ = r.vessel.r2_radps;
  *p++ = static_cast<double>(r.control.saturated_mask);
  *p++ = r.input.F_total_N;
  put3(r.input.M_B_Nm);
  *p++ = r.vessel_kinematics.heave_acc_mps2;
  *p++ = r.vessel_kinematics.yaw_acc_radps2;
  *p++ = static_cast<double>(r.k);
  *p++ = r.deck.roll_rad;
  *p++ = r.deck.pitch_rad;
  *p++ = r.vessel.z2_m + r.sensor_error.z2_m;
  *p++ = r.vessel.w2_mps + r.sensor_error.w2_mps;
  *p++ = r.deck.roll_rad + r.sensor_error.roll_rad;
  *p++ = r.deck.pitch_rad + r.sensor_error.pitch_rad;
  *p++ = r.quadrotor.p_E_m.x();
  *p++ = r.quadrotor.p_E_m.y();
  *p++ = r.landing_point_E.x();
  *p++ = r.landing_point_E.y();
  *p++ = static_cast<double>(r.phase);
  *p++ = r.on_deck ? 1.0 : 0.0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const sim::DeckForecast& f = r.forecast;
  *p++ = f.valid ? f.horizon_s : nan;
  *p++ = f.valid ? f.heave_m : nan;
  *p++ = f.valid ? f.heave_rate_mps : nan;
  *p++ = f.valid ? f.roll_rad : nan;
  *p++ = f.valid ? f.pitch_rad : nan;
  const core::DeckEstimate* e = r.deck_estimate ? &*r.deck_estimate : nullptr;
  for (int q : {core::kHeave, core::kHeaveRate, core::kHeaveAcc, core::kRoll, core::kPitch}) {
    *p++ = e != nullptr ? e->value[q] : nan;
  }
  for (int q : {core::kHeave, core::kRoll, core::kPitch}) *p++ = e != nullptr ? e->sd[q] : nan;
  for (const double d : r.horizontal_D) *p++ = d;
  for (const double d : r.horizontal_Dhat) *p++ = d;
  return row;
}

namespace {
constexpr std::size_t kBufferBytes = 4u << 20;
// The longest a row can be: 24 characters a double ("-2.2250738585072014e-308") and a comma.
constexpr std::size_t kRowBytes = 25 * TrajectoryRow::kColumns + 1;
// Rows handed to the formatting thread at once; two batches in flight at most.
constexpr std::size_t kBatchRows = 2048;
}  // namespace

// The formatting thread: takes batches in order, formats them into its buffer, writes the
// buffer out whenever a row might not fit. The first failure ends it and is kept.
struct TrajectoryCsvWriter::Worker {
  std::FILE* file = nullptr;
  std::string path;
  std::vector<char> buffer = std::vector<char>(kBufferBytes);
  std::size_t used = 0;
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<std::vector<TrajectoryRow>> queue;
  bool closing = false;
  std::string error;  // under mutex
  std::thread thread;

  void Flush() {
    if (used > 0 && std::fwrite(buffer.data(), 1, used, file) != used) {
      used = 0;
      throw std::runtime_error(path + ": write failed: " + std::strerror(errno));
    }
    used = 0;
  }
  void Format(const std::vector<TrajectoryRow>& rows) {
    for (const auto& row : rows) {
      if (buffer.size() - used < kRowBytes) Flush();
      char* p = buffer.data() + used;
      for (int i = 0; i < TrajectoryRow::kColumns; ++i) {
        if (i > 0) *p++ = ',';
        p = fmt::format_to(p, FMT_COMPILE("{}"), row.v[i]);
      }
      *p++ = '\n';
      used = static_cast<std::size_t>(p - buffer.data());
    }
  }
  void Run() {
    try {
      for (;;) {
        std::vector<TrajectoryRow> rows;
        {
          std::unique_lock<std::mutex> lock(mutex);
          changed.wait(lock, [&] { return !queue.empty() || closing; });
          if (queue.empty()) break;
          rows = std::move(queue.front());
          queue.pop_front();
        }
        changed.notify_all();  // room for the next batch
        Format(rows);
      }
      Flush();
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mutex);
      error = e.what();
      queue.clear();
      changed.notify_all();
    }
  }
  // Queues a batch, waiting while two are queued; false once the thread has failed.
  bool Push(std::vector<TrajectoryRow>&& rows) {
    std::unique_lock<std::mutex> lock(mutex);
    changed.wait(lock, [&] { return queue.size() < 2 || !error.empty(); });
    if (!error.empty()) return false;
    queue.push_back(std::move(rows));
    changed.notify_all();
    return true;
  }
  // Ends the thread after the queued batches; the failure, if any.
  std::string Join() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      closing = true;
    }
    changed.notify_all();
    if (thread.joinable()) thread.join();
    return error;
  }
};

TrajectoryCsvWriter::TrajectoryCsvWriter(const std::string& path)
    : path_(path), worker_(std::make_unique<Worker>()) {
  worker_->file = std::fopen(path.c_str(), "wb");
  if (worker_->file == nullptr) {
    throw std::runtime_error(path + ": cannot create: " + std::strerror(errno));
  }
  worker_->path = path;
  const auto& names = TrajectoryColumns();
  std::string head;
  for (int i = 0; i < TrajectoryRow::kColumns; ++i) {
    if (i > 0) head += ',';
    head += names[i];
  }
  head += '\n';
  std::copy(head.begin(), head.end(), worker_->buffer.begin());
  worker_->used = head.size();
  batch_.reserve(kBatchRows);
  Worker* w = worker_.get();
  w->thread = std::thread([w] { w->Run(); });
}

TrajectoryCsvWriter::~TrajectoryCsvWriter() {
  if (worker_ == nullptr || worker_->file == nullptr) return;
  try {
    Close();
  } catch (const std::exception&) {
    // a destructor does not throw: Close() is where a caller learns of the failure
  }
}

void TrajectoryCsvWriter::Write(const TrajectoryRow& row) {
  batch_.push_back(row);
  if (batch_.size() >= kBatchRows) Hand();
}

void TrajectoryCsvWriter::Hand() {
  if (batch_.empty()) return;
  std::vector<TrajectoryRow> rows;
  rows.reserve(kBatchRows);
  rows.swap(batch_);
  if (!worker_->Push(std::move(rows))) {
    std::lock_guard<std::mutex> lock(worker_->mutex);
    throw std::runtime_error(worker_->error);
  }
}

void TrajectoryCsvWriter::Close() {
  if (worker_->file == nullptr) return;
  std::vector<TrajectoryRow> rest;
  rest.swap(batch_);
  worker_->Push(std::move(rest));  // false once the thread failed: Join says why
  const std::string error = worker_->Join();
  const bool closed = std::fclose(worker_->file) == 0;
  worker_->file = nullptr;
  if (!error.empty()) throw std::runtime_error(error);
  if (!closed) throw std::runtime_error(path_ + ": close failed: " + std::strerror(errno));
}

}  // namespace shipland::io
