# Everything on this machine: what `shipland launch` does without --deploy.
#   shipland launch configs/paper.yaml --deploy deploy/local.yaml
clocks: synchronised          # one machine, one clock
transport: udp                # UDP only: one death stays one death (configs/qos/shipland_qos.xml)
discovery:
  kind: multicast
hosts:
  local: {}
components:
  vessel_motion: local
  quadrotor_plant: local
  disturbance_observer: local
  landing_controller: local
  recorder: local
