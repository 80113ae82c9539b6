# A fault schedule for a realtime run of configs/paper.yaml (docs/failsafe.md):
#   shipland launch configs/paper.yaml --mode realtime --faults configs/faults_example.yaml
# Run times in s. The summary (summary.json "faults") lists what each did.
faults:
  - {kind: freeze, target: vessel_motion, at_s: 0.5, duration_s: 2.0}        # HOLD_CLEAR, ABORT
  - {kind: second_writer, topic: ControlCommand, at_s: 4.0, duration_s: 1.0} # refused
  - {kind: freeze, target: disturbance_observer, at_s: 6.0, duration_s: 1.0} # NO_ESTIMATE
  - {kind: corrupt, topic: VesselState, field: z2_m, at_s: 8.0, duration_s: 0.2}  # refused: stale
  - {kind: kill, target: landing_controller, at_s: 50.0}                     # the plant holds
