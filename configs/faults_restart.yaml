# A fault schedule for a run whose standby controller restarts (docs/standby.md, "Restart and
# rejoin"):
#   shipland launch configs/paper.yaml --mode realtime --standby landing_controller \
#     --restart landing_controller --faults configs/faults_restart.yaml
# (in lockstep too). The first kill hits the active controller, the standby takes over, the
# launch starts the dead one again and it rejoins from the other's state; the second kill hits
# the one that took over, and the rejoined one flies on. summary.json: failovers, rejoins.
faults:
  - {kind: kill, target: landing_controller, at_s: 20.0}      # the active instance
  - {kind: kill, target: landing_controller, at_s: 40.0}      # the active one again
