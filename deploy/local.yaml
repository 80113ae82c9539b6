# Everything on this machine: what `shipland launch` does without --deploy.
#   shipland launch configs/paper.yaml --deploy deploy/local.yaml
clocks: synchronised          # one machine, one clock
transport: shm+udp            # shared memory (and data-sharing) between the processes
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
