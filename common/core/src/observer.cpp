#include "shipland/core/observer.hpp"

#include <cmath>

#include "shipland/core/checks.hpp"

namespace shipland::core {

DisturbanceObserver::DisturbanceObserver(const ObserverParams& params) : params_(params) {
  RequirePositive("ObserverParams.L", params.L);
}

void DisturbanceObserver::Reset(const RelativeState& rel0) {
  z_ = -params_.L.cwiseProduct(rel0.e2);
  Dhat_ = z_ + params_.L.cwiseProduct(rel0.e2);  // (13): zero
  e2_prev_ = rel0.e2;
  f_prev_ = rel0.f;
}

const Vec4& DisturbanceObserver::Update(const RelativeState& rel, const Vec4& U0_prev, double dt) {
  return Complete(rel, Predict(U0_prev, dt));
}

ObserverPrediction DisturbanceObserver::Predict(const Vec4& U0, double dt) const {
  const Vec4& L = params_.L;
  const Vec4 a = (-L * dt).array().exp().matrix();
  const Vec4 one_minus_a = Vec4::Ones() - a;
  ObserverPrediction p;
  p.gain = one_minus_a / dt;
  p.base = a.cwiseProduct(Dhat_) - one_minus_a.cwiseProduct(e2_prev_ / dt + f_prev_ + U0);
  return p;
}

const Vec4& DisturbanceObserver::Complete(const RelativeState& rel, const ObserverPrediction& p) {
  Dhat_ = p.Complete(rel.e2);
  z_ = Dhat_ - params_.L.cwiseProduct(rel.e2);  // (13): D_hat = z + L e2
  e2_prev_ = rel.e2;
  f_prev_ = rel.f;
  return Dhat_;
}

void DisturbanceObserver::Save(StateWriter& w) const {
  w.Tag("observer");
  w.Put(z_);
  w.Put(Dhat_);
  w.Put(e2_prev_);
  w.Put(f_prev_);
}

void DisturbanceObserver::Restore(StateReader& r) {
  r.Expect("observer");
  r.Get(z_, "observer z");
  r.Get(Dhat_, "observer D_hat");
  r.Get(e2_prev_, "observer e2_prev");
  r.Get(f_prev_, "observer f_prev");
}

}  // namespace shipland::core
