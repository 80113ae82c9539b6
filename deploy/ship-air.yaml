# The vessel's computer (ship) runs vessel_motion; the quadrotor's companion computer (air) runs
# the plant, the observer, the controller and the recorder. One command per host:
#   ship$ shipland launch configs/paper.yaml --deploy deploy/ship-air.yaml --host ship --out out/ship
#   air$  shipland launch configs/paper.yaml --deploy deploy/ship-air.yaml --host air --out out/air
# in either order. Replace the addresses with your hosts' (or name an interface: instead).
domain: 42                    # both hosts must agree; `--domain N` overrides
clocks: synchronised          # NTP or PTP keeps the hosts' clocks together (else: unsynchronised)
peer_timeout_s: 60            # how long a host waits for the components of the others
# UDP only, data-sharing off: right for separate machines, and necessary when the "hosts" are
# network namespaces or containers of one machine (shared memory would bypass the network).
# `transport: shm+udp` under a host opts into shared memory among its processes (not the
# default: a process dying while it holds a segment's lock can abort a peer). Data-sharing is
# never used (configs/qos/shipland_qos.xml has the measurements).
transport: udp
discovery:
  kind: multicast             # multicast on a LAN; server where multicast is not carried
  server_host: ship           # kind server: the discovery server listens on ship's address
  server_port: 11811
  start_server: true          # ship's launch runs the discovery server itself
hosts:
  ship:
    address: 10.77.0.1
  air:
    address: 10.77.0.2
components:
  vessel_motion: ship
  quadrotor_plant: air
  disturbance_observer: air
  landing_controller: air
  recorder: air
