<?xml version="1.0" encoding="UTF-8" ?>
<!-- QoS profiles of shipland, loaded by name (a user changes QoS here, without recompiling).
     Per-step topics are reliable and keep their whole history in lockstep, so nothing is lost;
     the deadline bounds the gap between two samples of a topic. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!-- Shared memory between processes of one host, UDP to others. The shared-memory segment
         is 16 MiB instead of Fast DDS's 512 KiB: with the default, a lockstep start (many
         endpoints announcing themselves while transient-local histories are served) was seen
         to overflow the segment and lose samples that reliability did not recover. -->
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>shipland_shm</transport_id>
        <type>SHM</type>
        <segment_size>16777216</segment_size>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>shipland_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="shipland.participant">
      <rtps>
        <name>shipland</name>
        <userTransports>
          <transport_id>shipland_shm</transport_id>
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
        <!-- a late-joining reader is served its history within a heartbeat, not 3 s -->
        <heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod>
      </times>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>1</sec><nanosec>0</nanosec></period></deadline>
      </qos>
    </data_writer>
    <data_reader profile_name="shipland.lockstep.step.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>1</sec><nanosec>0</nanosec></period></deadline>
      </qos>
    </data_reader>

    <!-- realtime: the default plant and control rate is 1 kHz (simulation.plant_dt_s and
         control_dt_s of 1 ms); the deadline is ten periods, 10 ms. Reliable with a short
         history, so a late sample is still delivered but a slow reader cannot stall the
         writer for long. A scenario with another rate needs its own deadline here. -->
    <data_writer profile_name="shipland.realtime.step.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>10000000</nanosec></period></deadline>
      </qos>
    </data_writer>
    <data_reader profile_name="shipland.realtime.step.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>10000000</nanosec></period></deadline>
      </qos>
    </data_reader>

    <!-- ComponentStatus, once a second: deadline two periods. -->
    <data_writer profile_name="shipland.status.writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>2</sec><nanosec>0</nanosec></period></deadline>
      </qos>
    </data_writer>
    <data_reader profile_name="shipland.status.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>2</sec><nanosec>0</nanosec></period></deadline>
      </qos>
    </data_reader>

    <!-- `shipland monitor`: best effort, volatile, no deadline, so that it matches every
         writer's QoS, is never served a history and never slows a writer down. -->
    <data_reader profile_name="shipland.monitor.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
