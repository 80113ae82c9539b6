// Realtime: a trigger input's samples in order, each joined with the sample of another input
// computed for the same step (the controller's DisturbanceEstimate with the QuadrotorState it
// was computed from). Each reader has its own delivery, so a sample can arrive before its
// partner: it waits for it, and every later one behind it.
#pragma once

#include <cstdint>
#include <deque>

#include "shipland/components/input.hpp"

namespace shipland::components {

template <typename TriggerType, typename PartnerType>
class StepJoin {
 public:
  using Trigger = typename Input<TriggerType>::Received;
  using Partner = typename Input<PartnerType>::Received;
  StepJoin(Input<TriggerType>& trigger, Input<PartnerType>& partner)
      : trigger_(trigger), partner_(partner) {}

  // Takes the trigger's new samples and calls use(t, p) for each in order whose step is past
  // done (re-read before each: use may move it on), with p the partner of t's step, or the
  // newest partner where that one is no longer held and the newest is of a later step. A
  // trigger sample whose partner has not come yet stays, with all after it, for a later call.
  template <typename Use>
  void Drain(const std::int64_t& done, Use&& use) {
    trigger_.TakeBacklog(batch_);
    pending_.insert(pending_.end(), batch_.begin(), batch_.end());
    while (!pending_.empty()) {
      const Trigger& t = pending_.front();
      const auto seq = static_cast<std::int64_t>(t.sample.stamp().seq());
      if (seq <= done) {
        pending_.pop_front();
        continue;
      }
      auto p = partner_.AtSeq(t.sample.stamp().seq());
      if (!p) p = partner_.Latest();
      if (!p || static_cast<std::int64_t>(p->sample.stamp().seq()) < seq) return;
      use(t, *p);
      pending_.pop_front();
    }
  }

 private:
  Input<TriggerType>& trigger_;
  Input<PartnerType>& partner_;
  std::deque<Trigger> batch_, pending_;
};

}  // namespace shipland::components
