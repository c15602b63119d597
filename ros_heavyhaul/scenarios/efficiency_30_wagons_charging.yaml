# Efficiency case (docs/study.md, case 3): initial charging of an empty 30-wagon train from the locomotive, unsplit against partitioned.
# The study split it in two (half the state variables per sub-model); benchmarks/bench_efficiency.py runs it
# with brake.submodels = 1 and 2 and prints wall time and state variables per sub-model.
# Defaults the study leaves open [A]: one HXD1 at the front, no EOT, standing on level track.
name: efficiency_30_wagons_charging
description: initial charging of an empty 30-wagon train from the locomotive
duration_s: 300.0
train:
  formation:
    - {vehicle: HXD1}
    - {vehicle: C80, count: 30}
  eot: false
  initial_speed_kmh: 0.0
brake:
  submodels: 2
  charged: false
schedule:
  exchange_step_ms: 20.0
commands:
  script:
    - {t_s: 0.0, handle: release}
recording:
  rate_hz: 10.0
