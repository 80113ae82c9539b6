<?xml version="1.0" encoding="UTF-8" ?>
<!-- QoS profiles of shipland, loaded by name (a user changes QoS here, without recompiling).
     Per-step topics are reliable and keep their whole history in lockstep, so nothing is lost;
     the deadline bounds the gap between two samples of a topic. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!-- UDP only, on one host as between hosts. Measured with Debian's Fast DDS 2.9.1 on a
         2-core machine (bare ping-pong, RTT p50): UDP best effort 44 us, shared memory 56 us,
         data-sharing 81 us. Shared memory is not faster here, and it couples the processes'
         fates: a process killed or stopped while it holds a segment's lock made a peer abort
         (boost::interprocess "mutex timeout ... owner died": after SIGKILL of the plant in 2 of
         3 runs, after a 1.5 s SIGSTOP of the controller in 1 of 4). Data-sharing has a teardown
         infinite loop (fixed upstream after 2.9) and loses samples when a writer overtakes a
         slow reader. One death must stay one death, so neither is used.

         The recorder's socket receive buffer is 4 MiB. With the system's default (208 KiB), a
         realtime run of configs/paper.yaml (1 kHz, 20 s) with two busy processes beside it lost
         samples between writer and recorder: the kernel dropped datagrams while the recorder
         waited for a CPU (UDP RcvbufErrors), and a KEEP_LAST 100 writer had overwritten them
         before the 3 s heartbeat asked for them again. Recorded of published QuadrotorState:
         17625 of 19868 (11 % lost) and 18922 of 19852 (4.7 %); with a 20 ms heartbeat and depth
         1000 it was worse, 12278 of 18635 (the repair traffic is load too). With 4 MiB: none
         lost in 6 of 6 runs (depth 100 or 1000 alike); what is missing there is steps the
         writers themselves skipped after a stall (OutputStatus.published says which). With the
         recorder also stopped for 0.2 s a dozen times in a 15 s run (the load of
         tests/integration/recorder_load.sh): 208 KiB lost 2709 of 14885 published
         QuadrotorState (18 %), 4 MiB none of 15001. The components keep the default: a
         consumer that holds a second of backlog answers it all before what is new (with 4 MiB,
         after the observer's 1 s freeze in tests/integration/failsafe_freeze.sh, the plant
         fell back on its autopilot hold for 45 ms); for them the newest sample is what counts.
         The kernel caps the size at net.core.rmem_max (`shipland launch` warns when it is
         lower, tools/setup.sh raises it). The realtime profiles below give the rest of what
         keeps the recording whole. -->
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>shipland_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>shipland_udp_recorder</transport_id>
        <type>UDPv4</type>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="shipland.participant">
      <rtps>
        <name>shipland</name>
        <userTransports>
          <transport_id>shipland_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <!-- Announce every second (Fast DDS: 3 s), so that a late joiner such as
             `shipland monitor` finds every participant within one status period. -->
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- The recorder: the same, with the 4 MiB receive buffer. -->
    <participant profile_name="shipland.recorder.participant">
      <rtps>
        <name>shipland_recorder</name>
        <userTransports>
          <transport_id>shipland_udp_recorder</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- Per-step samples (VesselState, QuadrotorState, DisturbanceEstimate, ControlCommand,
         LandingStatus and the truth topics).

         lockstep: reliable, whole history kept and offered to late joiners (transient local),
         so that nothing is lost whatever the order the processes start in. A lockstep run has no
         rate of its own (it runs as fast as the machine allows); the 1 s deadline flags a loop
         that has stalled. -->
    <data_writer profile_name="shipland.lockstep.step.writer">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
      </topic>
      <times>
        <!-- A late-joining reader is served its history within a heartbeat, not 3 s. A lockstep
             step waits for its inputs, so a datagram lost on a lossy link is found missing at
             the writer's next heartbeat and repaired at once (no NACK or heartbeat response
             delay). Measured with tools/lossy_link.sh (deploy/ship-air.yaml, two namespaces,
             nftables dropping a share of the UDP datagrams each way, 5 s of configs/paper.yaml,
             steps/s at 0 / 5 / 20 % loss): 50 ms heartbeat, default delays 898 / 498 / 206;
             50 ms, delays 0: 912 / 462 / 211; 5 ms, default delays: 787 / 740 / 439;
             10 ms, delays 0: 693 / 619 / 456; 5 ms, delays 0 (this): 831 / 783 / 646, exact
             every time. On one host (no loss) 1 300 / 1 239 against 1 287 / 1 327 steps/s with
             the 50 ms heartbeat (two 10 s launches each): no cost seen within the noise. -->
        <heartbeatPeriod><sec>0</sec><nanosec>5000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>1</sec><nanosec>0</nanosec></period></deadline>
      </qos>
    </data_writer>

    <!-- lockstep, in a run with a standby (docs/standby.md): the same, with room in the history
         for the steps a killed process's readers never acknowledge. Not the default: a late
         joiner is served the whole history, and a writer that outruns its readers (tests of a
         flood) fills 100 000 samples before it waits. -->
    <data_writer profile_name="shipland.lockstep.standby.step.writer">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <!-- A reader whose process was killed stays matched until its participant's lease
             ends (10 s) and never acknowledges: with the default 5 000 samples the writer's history was full 5 000 steps after
             the kill, its write timed out and the run stalled there (a 12 s run of
             configs/paper.yaml with the controller killed at 4 s stopped at step 9 044).
             100 000 is 53 s of steps at 1 870 steps/s, 20 s at 5 000 (at 100 000 as the
             default, a test flooding a reader slowed so that it timed out). -->
        <resourceLimitsQos>
          <max_samples>100000</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>100000</max_samples_per_instance>
          <allocated_samples>100</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <times>
        <!-- as shipland.lockstep.step.writer -->
        <heartbeatPeriod><sec>0</sec><nanosec>5000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>1</sec><nanosec>0</nanosec></period></deadline>
      </qos>
    </data_writer>
    <data_reader profile_name="shipland.lockstep.step.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
      </topic>
      <times>
        <!-- a heartbeat that finds a gap is answered at once (see the writer) -->
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>1</sec><nanosec>0</nanosec></period></deadline>
      </qos>
    </data_reader>

    <!-- A restarted process rejoining a lockstep run (docs/standby.md): the same, volatile. As
         transient local it was served each writer's history from step 1 first, thousands of
         steps that it does not need (it goes on from the state it takes), and in a 12 s run
         that history stopped coming at step 3 866 of 4 200 for good; volatile, it waits for a
         state whose next step every input has received live. -->
    <data_reader profile_name="shipland.lockstep.rejoin.step.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
      </topic>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>1</sec><nanosec>0</nanosec></period></deadline>
      </qos>
    </data_reader>

    <!-- realtime: the writer is reliable and keeps the last second (1000 samples at 1 kHz) for
         a reader that asks for it again, announcing what it has every 50 ms; the components
         read best effort (for them the newest sample is what counts: a lost one is never
         waited for, and a stalled consumer is not served a backlog), the recorder reliably
         (shipland.recorder.realtime.step.reader). Two busy processes beside a 15 s run at
         1 kHz (the load of tests/integration/recorder_load.sh) and the recorder also stopped
         0.2 s every second: runs with a loss of a published sample in the recording, on this
         2-core machine:
           KEEP_LAST 100, 3 s heartbeat, every reader reliable, same priority   4 of 11
           the same, the launch's processes at nice -5                          2 of 6
           KEEP_LAST 1000, 50 ms heartbeat, components best effort, nice -5     1 of 14
           and transient local writers for the recorder's late start           1 of 12
         (that one, in a fresh-clone CI run, a 2.1 s gap in every topic at once, not explained
         yet). Without the stops (the test as it gates): 0 of 6.
         With a 3 s heartbeat one dropped datagram held every later sample back in a reliable
         reader until the next heartbeat (gaps of 5 s were seen), with a 100-sample history a
         recorder more than 0.1 s behind could not be repaired; what was left are the first
         samples, written before the recorder's reader had matched the writer. The deadline
         written here is replaced by the components with the scenario's:
         failsafe.deadline_periods control periods, at least failsafe.min_deadline_s
         (sim/failsafe.hpp). As written (1 s) it applies to a reader that does not know the
         scenario, and matches every writer's shorter one. -->
    <data_writer profile_name="shipland.realtime.step.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
      </topic>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod>
      </times>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>1</sec><nanosec>0</nanosec></period></deadline>
      </qos>
    </data_writer>
    <data_reader profile_name="shipland.realtime.step.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos>
      </topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>1</sec><nanosec>0</nanosec></period></deadline>
      </qos>
    </data_reader>

    <!-- The recorder's realtime per-step reader: reliable, served the writer's history from
         its start, and room for 2 s of what arrives after a sample it still waits for. -->
    <data_reader profile_name="shipland.recorder.realtime.step.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2000</depth></historyQos>
      </topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>1</sec><nanosec>0</nanosec></period></deadline>
      </qos>
    </data_reader>

    <!-- ComponentStatus, once a second: deadline two periods. -->
    <!-- A status lost on the way (the launch's socket overflows while it waits for a CPU: it
         also reads LandingStatus at the step rate) held every later one back in the reliable
         reader until the writer's next heartbeat, 3 s by default, and the launch took the
         component for frozen ("stopped publishing ComponentStatus (4.2 s since the last)"). It
         failed integration.replay once in a CI run. A lockstep launch stopped (SIGSTOP) for
         1.2 s three times in a 10 s run (tests/integration/launch_stalled.sh) failed 4 of 8
         runs so; with a 200 ms heartbeat 0 of 6: a loss is repaired, or passed over once the
         next status replaces it, within 0.2 s. -->
    <data_writer profile_name="shipland.status.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>200000000</nanosec></heartbeatPeriod>
      </times>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>2</sec><nanosec>0</nanosec></period></deadline>
      </qos>
    </data_writer>
    <!-- The reader's history is shared by every writer (the topic has no key): with depth 1 a
         burst of statuses (a repair after a loss on a loaded link) kept only the last writer's,
         and in the two-host test one component's status went unheard for 30 s while its
         samples flowed. 64 holds every process's status many times over. -->
    <data_reader profile_name="shipland.status.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
      </topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>2</sec><nanosec>0</nanosec></period></deadline>
      </qos>
    </data_reader>

    <!-- RoleState (a role's state for a restarted process that rejoins as the standby,
         docs/standby.md): reliable and transient local, so that the rejoining reader is served
         each instance's newest state at once; no deadline (it comes every
         standby.state_period_s). A state of sea state 4's controller is about 20 KB: fragments,
         which the reliable protocol repairs. -->
    <data_writer profile_name="shipland.role_state.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod>
      </times>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="shipland.role_state.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
      </topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- `shipland monitor`: best effort, volatile, no deadline, so that it matches every
         writer's QoS, is never served a history and never slows a writer down. -->
    <data_reader profile_name="shipland.monitor.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos>
      </topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
