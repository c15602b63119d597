# Single-wagon test stand in the manner of a single-car test: one C80 behind a locomotive brake valve
# (the locomotive stands in for the test rig's supply). Charging from empty, then a 50 kPa reduction.
name: stand_single_wagon
description: single C80 on the stand; initial charging, 50 kPa service, release
duration_s: 600.0
train:
  formation:
    - {vehicle: HXD1}
    - {vehicle: C80}
  eot: false
  initial_speed_kmh: 0.0
brake:
  submodels: 1
  charged: false
schedule:
  exchange_step_ms: 20.0
commands:
  script:
    - {t_s: 0.0, handle: release}
    - {t_s: 450.0, handle: service, reduction_kpa: 50.0}
    - {t_s: 520.0, handle: release}
recording:
  rate_hz: 10.0
