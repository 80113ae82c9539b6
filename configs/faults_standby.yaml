# A fault schedule for a run with a standby controller and observer (docs/standby.md):
#   shipland launch configs/paper.yaml --mode realtime \
#     --standby landing_controller,disturbance_observer --faults configs/faults_standby.yaml
# (in lockstep too: there the kills apply at the steps of their times). The controller's flight
# mode stays TRACKING throughout; summary.json's failovers lists both.
faults:
  - {kind: kill, target: landing_controller, at_s: 20.0}      # the active instance
  - {kind: kill, target: disturbance_observer, at_s: 35.0}
