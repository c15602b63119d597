# Efficiency case (docs/study.md, case 3): a 100 kPa service application of a charged 30-wagon train, unsplit against partitioned.
# The study split it in two (half the state variables per sub-model); benchmarks/bench_efficiency.py runs it
# with brake.submodels = 1 and 2 and prints wall time and state variables per sub-model.
# Defaults the study leaves open [A]: one HXD1 at the front, no EOT, standing on level track.
name: efficiency_30_wagons_braking
description: a 100 kPa service application of a charged 30-wagon train
duration_s: 60.0
train:
  formation:
    - {vehicle: HXD1}
    - {vehicle: C80, count: 30}
  eot: false
  initial_speed_kmh: 0.0
brake:
  submodels: 2
  charged: true
schedule:
  exchange_step_ms: 20.0
commands:
  script:
    - {t_s: 1.0, handle: service, reduction_kpa: 100.0}
recording:
  rate_hz: 10.0
