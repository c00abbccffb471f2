<?xml version="1.0" encoding="UTF-8" ?>
<!--
  passiflight Fast DDS 2.9 profiles. Loaded once per process by pf::dds::ensure_profiles_loaded()
  (path baked in at build time, override with PF_DDS_PROFILES). Never set useBuiltinTransports to
  true here: the builtin UDPv4 transport binds every interface and joins SPDP multicast.

  Participants: loopback UDPv4 for discovery (unicast only, initial peer 127.0.0.1) and SHM for
  user data. defaultUnicastLocatorList stays empty on pf_shm because 2.9 XML has no SHM locator
  element; Fast DDS then announces one SHM locator and the whitelisted 127.0.0.1 locator.

  Endpoints: one data_writer and one data_reader profile per topic, named exactly like the topic.
  Every endpoint states data_sharing OFF (all passiflight types are keyed, which 2.9 never shares,
  but saying so keeps the choice visible) and SYNCHRONOUS publish mode (write() returns after the
  sample reached the transport; no extra thread per writer).

  Reliable writers suppress NACKs for 5 ms after a send (nackSupressionDuration; Fast DDS's default
  is 0). With 0, every sample re-arms a timer per matched reader that fires at once, and the
  writer's event thread wakes for each sample it sends: measured here, that was a third of the
  lockstep stack's CPU (paper square 30 -> 20 CPU-s, lab 2.7 -> 1.9). A timer already armed is not
  re-armed, so with 5 ms it runs at most every 5 ms. The cost: a NACK for a sample sent less than
  5 ms ago waits for the next heartbeat (100 ms) to be answered; on shared memory a sample is lost
  only when a reader's port overflows.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">

  <transport_descriptors>
    <transport_descriptor>
      <transport_id>pf_udp_lo</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
      <!-- default 4: the 5th participant on the host would never receive SPDP; services + tools exceed 4 -->
      <maxInitialPeersRange>32</maxInitialPeersRange>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>pf_shm</transport_id>
      <type>SHM</type>
      <segment_size>8388608</segment_size>
      <!-- messages a reader's port holds before new ones are dropped (and repaired later): the
           recorder window lets ~7 messages x 128 steps queue up, and a flood of tens of
           thousands of samples per second must ride out a scheduling hiccup of the recorder -->
      <port_queue_capacity>8192</port_queue_capacity>
    </transport_descriptor>
  </transport_descriptors>

  <!-- Default for every passiflight participant: discovery on 127.0.0.1, user data over SHM.
       Marked default so even a participant created with PARTICIPANT_QOS_DEFAULT stays on loopback. -->
  <participant profile_name="pf_shm" is_default_profile="true">
    <rtps>
      <useBuiltinTransports>false</useBuiltinTransports>
      <userTransports>
        <transport_id>pf_shm</transport_id>
        <transport_id>pf_udp_lo</transport_id>
      </userTransports>
      <builtin>
        <discovery_config>
          <discoveryProtocol>SIMPLE</discoveryProtocol>
          <leaseDuration><sec>5</sec></leaseDuration>
          <!-- a missed first SPDP reply otherwise delays matching by a full period (3 s default) -->
          <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
        </discovery_config>
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </initialPeersList>
      </builtin>
    </rtps>
  </participant>

  <!-- Same discovery, user data over UDPv4 127.0.0.1 only: every realtime process uses it (a killed
       or stopped SHM reader blocks its writers ~1 s, see participant_profile_for), and captures on lo. -->
  <participant profile_name="pf_udp">
    <rtps>
      <useBuiltinTransports>false</useBuiltinTransports>
      <userTransports>
        <transport_id>pf_udp_lo</transport_id>
      </userTransports>
      <builtin>
        <discovery_config>
          <discoveryProtocol>SIMPLE</discoveryProtocol>
          <leaseDuration><sec>5</sec></leaseDuration>
          <!-- a missed first SPDP reply otherwise delays matching by a full period (3 s default) -->
          <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
        </discovery_config>
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </initialPeersList>
      </builtin>
      <defaultUnicastLocatorList>
        <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
      </defaultUnicastLocatorList>
    </rtps>
  </participant>

  <!-- pf/mocap/pose: reliable, transient_local, KEEP_LAST 4096; transient_local so a logger that matches slightly late still gets early samples -->
  <!-- State and command topics keep 4096 samples per vehicle on both sides: a recorder that falls
       behind under load (a loaded 2-core CI machine) then still receives every sample instead of
       having the oldest overwritten (KEEP_LAST); at the lockstep rate that is seconds of slack. -->
  <data_writer profile_name="pf/mocap/pose">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>131072</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>4096</max_samples_per_instance>
        <allocated_samples>64</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>0</sec><nanosec>5000000</nanosec></nackSupressionDuration>
      </times>
  </data_writer>
  <data_reader profile_name="pf/mocap/pose">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>131072</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>4096</max_samples_per_instance>
        <allocated_samples>64</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>

  <!-- pf/vehicle/imu: reliable, transient_local, KEEP_LAST 4096 -->
  <data_writer profile_name="pf/vehicle/imu">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>131072</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>4096</max_samples_per_instance>
        <allocated_samples>64</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>0</sec><nanosec>5000000</nanosec></nackSupressionDuration>
      </times>
  </data_writer>
  <data_reader profile_name="pf/vehicle/imu">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>131072</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>4096</max_samples_per_instance>
        <allocated_samples>64</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>

  <!-- pf/vehicle/command: reliable, transient_local, KEEP_LAST 4096 -->
  <data_writer profile_name="pf/vehicle/command">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>131072</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>4096</max_samples_per_instance>
        <allocated_samples>64</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>0</sec><nanosec>5000000</nanosec></nackSupressionDuration>
      </times>
  </data_writer>
  <data_reader profile_name="pf/vehicle/command">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>131072</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>4096</max_samples_per_instance>
        <allocated_samples>64</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>

  <!-- pf/controller/status: reliable, transient_local, KEEP_LAST 4096 -->
  <data_writer profile_name="pf/controller/status">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>131072</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>4096</max_samples_per_instance>
        <allocated_samples>64</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>0</sec><nanosec>5000000</nanosec></nackSupressionDuration>
      </times>
  </data_writer>
  <data_reader profile_name="pf/controller/status">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>131072</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>4096</max_samples_per_instance>
        <allocated_samples>64</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>

  <!-- pf/sim/truth: reliable, transient_local, KEEP_LAST 4096 -->
  <data_writer profile_name="pf/sim/truth">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>131072</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>4096</max_samples_per_instance>
        <allocated_samples>64</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>0</sec><nanosec>5000000</nanosec></nackSupressionDuration>
      </times>
  </data_writer>
  <data_reader profile_name="pf/sim/truth">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>131072</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>4096</max_samples_per_instance>
        <allocated_samples>64</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>

  <!-- pf/lockstep/truth: as pf/sim/truth, whose sensing steps it copies (lockstep only) -->
  <data_writer profile_name="pf/lockstep/truth">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>131072</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>4096</max_samples_per_instance>
        <allocated_samples>64</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>0</sec><nanosec>5000000</nanosec></nackSupressionDuration>
      </times>
  </data_writer>
  <data_reader profile_name="pf/lockstep/truth">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>131072</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>4096</max_samples_per_instance>
        <allocated_samples>64</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>

  <!-- pf/setpoint: reliable, transient_local, KEEP_LAST 16 -->
  <data_writer profile_name="pf/setpoint">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>512</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>16</max_samples_per_instance>
        <allocated_samples>16</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>0</sec><nanosec>5000000</nanosec></nackSupressionDuration>
      </times>
  </data_writer>
  <data_reader profile_name="pf/setpoint">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>512</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>16</max_samples_per_instance>
        <allocated_samples>16</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>

  <!-- pf/joystick/raw: best effort, volatile, KEEP_LAST 1; only the newest stick state matters; a late sample is worse than none -->
  <data_writer profile_name="pf/joystick/raw">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>32</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>1</max_samples_per_instance>
        <allocated_samples>1</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_writer>
  <data_reader profile_name="pf/joystick/raw">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>32</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>1</max_samples_per_instance>
        <allocated_samples>1</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>

  <!-- pf/health: reliable, transient_local, KEEP_LAST 1; latest state per (vehicle, node) key; many nodes per vehicle -->
  <data_writer profile_name="pf/health">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>256</max_samples>
        <max_instances>256</max_instances>
        <max_samples_per_instance>1</max_samples_per_instance>
        <allocated_samples>1</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>0</sec><nanosec>5000000</nanosec></nackSupressionDuration>
      </times>
  </data_writer>
  <data_reader profile_name="pf/health">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>256</max_samples>
        <max_instances>256</max_instances>
        <max_samples_per_instance>1</max_samples_per_instance>
        <allocated_samples>1</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>

  <!-- pf/lockstep/clock: reliable, transient_local, KEEP_LAST 1024: the recorder may trail the
       plant by up to the plant's recorder window (128 steps, 2-3 clocks each) and must still get
       every clock sample -->
  <data_writer profile_name="pf/lockstep/clock">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1024</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>32768</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>1024</max_samples_per_instance>
        <allocated_samples>16</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>0</sec><nanosec>5000000</nanosec></nackSupressionDuration>
      </times>
  </data_writer>
  <data_reader profile_name="pf/lockstep/clock">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1024</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>32768</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>1024</max_samples_per_instance>
        <allocated_samples>16</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>

  <!-- pf/lockstep/ack: reliable, transient_local, KEEP_LAST 1024 per (vehicle, node), for the same
       reason as the clock: one ack per sensor and step -->
  <data_writer profile_name="pf/lockstep/ack">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1024</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>65536</max_samples>
        <max_instances>64</max_instances>
        <max_samples_per_instance>1024</max_samples_per_instance>
        <allocated_samples>16</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>0</sec><nanosec>5000000</nanosec></nackSupressionDuration>
      </times>
  </data_writer>
  <data_reader profile_name="pf/lockstep/ack">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1024</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>65536</max_samples>
        <max_instances>64</max_instances>
        <max_samples_per_instance>1024</max_samples_per_instance>
        <allocated_samples>16</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>

  <!-- pf/vehicle/control (ARM, DISARM, KILL): reliable, VOLATILE, KEEP_LAST 16, in every clock
       mode: a vehicle or controller that joins late must never be handed an old ARM or KILL -->
  <data_writer profile_name="pf/vehicle/control">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>512</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>16</max_samples_per_instance>
        <allocated_samples>16</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>0</sec><nanosec>5000000</nanosec></nackSupressionDuration>
      </times>
  </data_writer>
  <data_reader profile_name="pf/vehicle/control">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>512</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>16</max_samples_per_instance>
        <allocated_samples>16</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>

  <!-- pf/vehicle/status: reliable, transient_local, KEEP_LAST 4096 (lockstep: the recorder loses nothing) -->
  <data_writer profile_name="pf/vehicle/status">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>131072</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>4096</max_samples_per_instance>
        <allocated_samples>64</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>0</sec><nanosec>5000000</nanosec></nackSupressionDuration>
      </times>
  </data_writer>
  <data_reader profile_name="pf/vehicle/status">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>131072</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>4096</max_samples_per_instance>
        <allocated_samples>64</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>

  <!-- ===================== realtime: what a vehicle expects =====================
       Sensor streams best effort, keep-last 1, volatile: only the newest sample matters and a
       late joiner gets nothing old. Commands reliable, keep-last 1, volatile, with a deadline of
       5 periods at 500 Hz (10 ms): a missed deadline feeds the vehicle's staleness check.
       Set-points and the vehicle status are state: reliable, transient-local, keep-last 1, so a
       late joiner gets the one in force. Topics without a realtime profile use the lockstep one. -->
  <data_writer profile_name="realtime:pf/mocap/pose">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>32</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>1</max_samples_per_instance>
        <allocated_samples>1</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_writer>
  <data_reader profile_name="realtime:pf/mocap/pose">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>32</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>1</max_samples_per_instance>
        <allocated_samples>1</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>
  <data_writer profile_name="realtime:pf/vehicle/imu">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>32</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>1</max_samples_per_instance>
        <allocated_samples>1</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_writer>
  <data_reader profile_name="realtime:pf/vehicle/imu">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>32</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>1</max_samples_per_instance>
        <allocated_samples>1</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>
  <data_writer profile_name="realtime:pf/sim/truth">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>32</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>1</max_samples_per_instance>
        <allocated_samples>1</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_writer>
  <data_reader profile_name="realtime:pf/sim/truth">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>32</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>1</max_samples_per_instance>
        <allocated_samples>1</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>
  <data_writer profile_name="realtime:pf/controller/status">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>32</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>1</max_samples_per_instance>
        <allocated_samples>1</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_writer>
  <data_reader profile_name="realtime:pf/controller/status">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>32</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>1</max_samples_per_instance>
        <allocated_samples>1</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>
  <data_writer profile_name="realtime:pf/vehicle/command">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>32</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>1</max_samples_per_instance>
        <allocated_samples>1</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <deadline><period><sec>0</sec><nanosec>10000000</nanosec></period></deadline>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>0</sec><nanosec>5000000</nanosec></nackSupressionDuration>
      </times>
  </data_writer>
  <data_reader profile_name="realtime:pf/vehicle/command">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>32</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>1</max_samples_per_instance>
        <allocated_samples>1</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <deadline><period><sec>0</sec><nanosec>10000000</nanosec></period></deadline>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>
  <data_writer profile_name="realtime:pf/setpoint">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>32</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>1</max_samples_per_instance>
        <allocated_samples>1</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>0</sec><nanosec>5000000</nanosec></nackSupressionDuration>
      </times>
  </data_writer>
  <data_reader profile_name="realtime:pf/setpoint">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>32</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>1</max_samples_per_instance>
        <allocated_samples>1</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>
  <data_writer profile_name="realtime:pf/vehicle/status">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>32</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>1</max_samples_per_instance>
        <allocated_samples>1</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>0</sec><nanosec>5000000</nanosec></nackSupressionDuration>
      </times>
  </data_writer>
  <data_reader profile_name="realtime:pf/vehicle/status">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>32</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>1</max_samples_per_instance>
        <allocated_samples>1</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>

  <!-- realtime-recorder: readers that match the realtime writers (best effort where they are,
       volatile) with a deep history, so a recorder records what arrives; gaps are counted from
       the writers' sequence numbers instead of being repaired. -->
  <data_reader profile_name="realtime-recorder:pf/mocap/pose">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>131072</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>4096</max_samples_per_instance>
        <allocated_samples>64</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>
  <data_reader profile_name="realtime-recorder:pf/vehicle/imu">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>131072</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>4096</max_samples_per_instance>
        <allocated_samples>64</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>
  <data_reader profile_name="realtime-recorder:pf/sim/truth">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>131072</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>4096</max_samples_per_instance>
        <allocated_samples>64</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>
  <data_reader profile_name="realtime-recorder:pf/controller/status">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>131072</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>4096</max_samples_per_instance>
        <allocated_samples>64</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>
  <data_reader profile_name="realtime-recorder:pf/vehicle/command">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>131072</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>4096</max_samples_per_instance>
        <allocated_samples>64</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>
  <data_reader profile_name="realtime-recorder:pf/setpoint">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>131072</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>4096</max_samples_per_instance>
        <allocated_samples>64</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>
  <data_reader profile_name="realtime-recorder:pf/vehicle/status">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>4096</depth></historyQos>
      <resourceLimitsQos>
        <max_samples>131072</max_samples>
        <max_instances>32</max_instances>
        <max_samples_per_instance>4096</max_samples_per_instance>
        <allocated_samples>64</allocated_samples>
      </resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>

  <!-- PX4 over the Micro XRCE-DDS Agent (shared/protocols/BRIDGES.md 1.3). Named by role, not by
       topic, because PX4's topic names carry the vehicle's namespace. -->
  <!-- pf-px4-bridge writing rt/fmu/in/*: PX4's readers are best effort, volatile -->
  <data_writer profile_name="px4:fmu-in">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_writer>
  <!-- pf-px4-bridge reading rt/fmu/out/*: PX4's writers are best effort, so a reliable reader would never match -->
  <data_reader profile_name="px4:fmu-out">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>
  <!-- pf-px4-emulator as PX4's client writes rt/fmu/out/*: best effort, transient local, keep last -->
  <data_writer profile_name="px4-fmu:out">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_writer>
  <!-- pf-px4-emulator as PX4's client reads rt/fmu/in/*: best effort, volatile, depth 2 x uORB queue (1) -->
  <data_reader profile_name="px4-fmu:in">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <data_sharing><kind>OFF</kind></data_sharing>
    </qos>
  </data_reader>

</profiles>
