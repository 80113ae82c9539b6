// The seam between a role's binding and the transport: what an output publishes through and
// what an input reads from. dds::Writer and dds::Reader (endpoints.hpp) implement them over
// Fast DDS; the loopback (loopback.hpp) implements them in one process, for tests of the
// runtime, the monitor and the recorder without processes or a network.
#pragma once

#include <functional>
#include <string>

#include "shipland/dds/endpoints_common.hpp"

namespace shipland::dds {

template <typename Sample>
class SampleWriter {
 public:
  virtual ~SampleWriter() = default;
  // Writes the sample as it is (the caller stamps it, see StampNow).
  virtual bool Publish(Sample& sample) = 0;
  // Blocks until every matched reliable reader acknowledged what was written, or the timeout.
  virtual bool WaitForAcknowledgments(double timeout_s) = 0;
  virtual const WriterCounters& counters() const = 0;
  virtual const std::string& topic() const = 0;
};

template <typename Sample>
class SampleReader {
 public:
  // Called for every sample, in order, after the mailbox is filled (on the middleware's
  // thread, or the writer's for the loopback): it must only hand the sample off.
  using Tap = std::function<void(const Received<Sample>&)>;
  virtual ~SampleReader() = default;
  virtual Mailbox<Sample>& mailbox() = 0;
  virtual const ReaderCounters& counters() const = 0;
  virtual const std::string& topic() const = 0;
  // The component used r (a sample of this reader) now: records how old it was.
  virtual void MarkUsed(const Received<Sample>& r) = 0;
  // How old r is now: on the steady clock for a writer on this host, else on the system clock
  // (as good as the hosts' clock synchronisation), as the monitor measures it.
  virtual std::int64_t AgeNs(const Received<Sample>& r) const = 0;
  // Takes whatever the transport holds for this reader from the calling thread; returns how
  // many samples it found.
  virtual std::size_t Poll() = 0;
  virtual LatencyHistogram& receive_latency() = 0;
  virtual LatencyHistogram& use_age() = 0;
  bool heard() const { return counters().received.load() > 0; }
};

}  // namespace shipland::dds
