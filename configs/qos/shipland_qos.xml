<?xml version="1.0" encoding="UTF-8" ?>
<!-- QoS profiles of shipland, loaded by name (a user changes QoS here, without recompiling).
     Per-step topics are reliable and keep their whole history in lockstep, so nothing is lost;
     the deadline bounds the gap between two samples of a topic. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="shipland.participant">
      <rtps>
        <name>shipland</name>
      </rtps>
    </participant>

    <!-- Per-step samples (VesselState, QuadrotorState, DisturbanceEstimate, ControlCommand,
         LandingStatus and the truth topics). Deadline 100 ms: a hundred steps of the default
         1 kHz plant. -->
    <data_writer profile_name="shipland.step.writer">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>100000000</nanosec></period></deadline>
      </qos>
    </data_writer>
    <data_reader profile_name="shipland.step.reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>100000000</nanosec></period></deadline>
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
  </profiles>
</dds>
