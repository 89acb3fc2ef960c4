<?xml version="1.0" encoding="UTF-8"?>
<!--
  The one file of Fast DDS profiles for the fleet (Fast DDS 2.9).

  Participant profiles (choose with ‑‑profile NAME on every executable):
    loopback          one host: shared memory + UDPv4 on 127.0.0.1 only (the default; tests and
                      local deploys). Nothing leaves the machine.
    loopback_udp      one host, UDPv4 on 127.0.0.1 only, no shared memory: for processes that are
                      killed with SIGKILL on purpose (tests of crashes). In Fast DDS 2.9 a process
                      killed while it used a shared memory port can leave that port's lock taken,
                      and a survivor crashed deleting its participant afterwards (server_test).
    udp               several hosts or containers on a LAN: UDPv4 on every interface, multicast
                      discovery, no shared memory (containers with separate IPC namespaces).
    discovery_client  beyond a LAN: discovery through a Fast DDS discovery server (started by the
                      launcher) at 127.0.0.1:11811 by default; change the address for real hosts.
    secure            loopback with DDS Security: every participant authenticated by a certificate of
                      the fleet's CA, every topic access-controlled by its signed permissions,
                      samples encrypted (keys from deploy/cobot-keys; --keys DIR --identity NAME)
    secure_udp        udp with DDS Security, for several hosts
    discovery_server  that server (cobot-discovery, deploy/dds/discovery_server.cc): server id 0
                      (the prefix below) listening on 127.0.0.1:11811, where discovery_client looks.
  All of them announce every 500 ms with a 2 s lease, so a killed robot is noticed in seconds.

  Endpoint QoS profiles (one per kind of topic, used by common/dds/qos.h):
    request           reliable, keep-all: requests, dialog (nothing dropped)
    reply             reliable, transient-local, the last 64 kept: the server's replies to one client
                      identity, each on its own topic; the server makes that writer when the
                      identity's first request comes, and the reply it writes at once still reaches
                      the reader that matches a moment later
    events            reliable, transient-local, keep-last 64 per writer: task events; each robot's
                      writer keeps its recent ones, so a server that (re)starts hears them (and
                      applies each once)
    schedule          reliable, transient-local, keep-last 1 per robot: a robot that (re)starts
                      gets its latest schedule at once
    status            reliable keep-last 1 per robot, writer liveliness 1 s
    stream            reliable keep-last 4 per key: scans, odometry, velocity, people (newest wins)
    clock             reliable, transient-local, keep-last 1
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>cobot_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>cobot_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>cobot_udp_lan</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="loopback" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>cobot_shm</transport_id>
          <transport_id>cobot_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period><sec>0</sec><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="loopback_udp">
      <rtps>
        <userTransports>
          <transport_id>cobot_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period><sec>0</sec><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="udp">
      <rtps>
        <userTransports>
          <transport_id>cobot_udp_lan</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="secure">
      <rtps>
        <propertiesPolicy>
          <properties>
            <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>
            <property><name>dds.sec.access.plugin</name><value>builtin.Access-Permissions</value></property>
            <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>
          </properties>
        </propertiesPolicy>
        <userTransports>
          <transport_id>cobot_shm</transport_id>
          <transport_id>cobot_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period><sec>0</sec><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="secure_udp">
      <rtps>
        <propertiesPolicy>
          <properties>
            <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>
            <property><name>dds.sec.access.plugin</name><value>builtin.Access-Permissions</value></property>
            <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>
          </properties>
        </propertiesPolicy>
        <userTransports>
          <transport_id>cobot_udp_lan</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="discovery_client">
      <rtps>
        <userTransports>
          <transport_id>cobot_udp_lan</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>127.0.0.1</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="discovery_server">
      <rtps>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <userTransports>
          <transport_id>cobot_udp_lan</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
                <port>11811</port>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>

    <data_writer profile_name="request">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>0</max_samples_per_instance></resourceLimitsQos>
      </topic>
    </data_writer>
    <data_reader profile_name="request">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>0</max_samples_per_instance></resourceLimitsQos>
      </topic>
    </data_reader>

    <data_writer profile_name="reply">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>0</max_samples_per_instance></resourceLimitsQos>
      </topic>
    </data_writer>
    <data_reader profile_name="reply">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>0</max_samples_per_instance></resourceLimitsQos>
      </topic>
    </data_reader>

    <data_writer profile_name="events">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>64</max_samples_per_instance></resourceLimitsQos>
      </topic>
    </data_writer>
    <data_reader profile_name="events">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>0</max_samples_per_instance></resourceLimitsQos>
      </topic>
    </data_reader>

    <data_writer profile_name="schedule">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos>
      </topic>
    </data_writer>
    <data_reader profile_name="schedule">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos>
      </topic>
    </data_reader>

    <data_writer profile_name="status">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos>
      </topic>
    </data_writer>
    <data_reader profile_name="status">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos>
      </topic>
    </data_reader>

    <data_writer profile_name="stream">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>4</max_samples_per_instance></resourceLimitsQos>
      </topic>
    </data_writer>
    <data_reader profile_name="stream">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos><max_samples>0</max_samples><max_instances>0</max_instances><max_samples_per_instance>4</max_samples_per_instance></resourceLimitsQos>
      </topic>
    </data_reader>

    <data_writer profile_name="clock">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
    </data_writer>
    <data_reader profile_name="clock">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
    </data_reader>
  </profiles>
</dds>
