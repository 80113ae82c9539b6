// Realtime: each trigger sample paired with the sample of another input that it names by seq
// (the observer's command and the state it answers), in the order the triggers came. A trigger
// that overtook its partner waits for it (the partner's input wakes the loop, InputSpec::wakes);
// one whose partner this reader lost (a later partner came first) is passed over.
#pragma once

#include <cstdint>

#include "shipland/components/input.hpp"

namespace shipland::components {

template <typename TriggerIn, typename PartnerIn>
class SeqJoin {
 public:
  using TriggerRx = typename TriggerIn::Received;
  using PartnerRx = typename PartnerIn::Received;

  // partner_seq(trigger sample) is the seq of the partner the trigger names.
  SeqJoin(TriggerIn& trigger, PartnerIn& partner)
      : trigger_(trigger),
        partner_(partner),
        batch_(TriggerIn::BacklogRing()),
        pending_(2 * TriggerIn::kBacklogCapacity) {}

  // Takes the trigger's backlog and calls on(trigger, partner) for every trigger whose partner
  // has come, oldest first; stops at the first trigger still waiting (it is kept for the next
  // call). Triggers passed over and paired are marked used; the partner is on()'s to mark.
  // Over two backlogs waiting, the oldest is passed over.
  template <typename PartnerSeqOf, typename On>
  void Drain(PartnerSeqOf&& partner_seq, On&& on) {
    trigger_.TakeBacklog(batch_);
    for (std::size_t i = 0; i < batch_.size(); ++i) {
      if (!pending_.push_back(batch_[i])) ++passed_over_;
    }
    for (; !pending_.empty(); pending_.pop_front()) {
      const TriggerRx& t = pending_.front();
      const std::uint64_t want = partner_seq(t.sample);
      const auto p = partner_.AtSeq(want);
      if (!p && partner_.LatestSeq() < static_cast<std::int64_t>(want)) {
        ++waited_;
        return;  // overtaken: the partner's arrival wakes the loop again
      }
      trigger_.MarkUsed(t);
      if (!p) {
        ++passed_over_;
        continue;  // lost, or older than the partner's history
      }
      on(t, *p);
    }
  }

  std::size_t waiting() const { return pending_.size(); }
  // Times a call found its oldest trigger ahead of its partner; triggers whose partner was lost.
  std::uint64_t waited() const { return waited_; }
  std::uint64_t passed_over() const { return passed_over_; }

 private:
  TriggerIn& trigger_;
  PartnerIn& partner_;
  core::Ring<TriggerRx> batch_, pending_;
  std::uint64_t waited_ = 0, passed_over_ = 0;
};

}  // namespace shipland::components
