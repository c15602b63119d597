# A small test train for the graph tests: HXD1 + 12 C80 + HXD1 + 12 C80 + EOT, 4 brake sub-models.
name: test_small
description: small two-block train, 50 kPa reduction then release, 4 sub-models
duration_s: 3.0
train:
  formation:
    - {vehicle: HXD1}
    - {vehicle: C80, count: 12}
    - {vehicle: HXD1}
    - {vehicle: C80, count: 12}
  eot: true
  initial_speed_kmh: 60.0
brake:
  submodels: 4
  remote_lag_s: 0.2
  eot_delay_s: 0.4
schedule:
  exchange_step_ms: 20.0
commands:
  script:
    - {t_s: 0.1, handle: service, reduction_kpa: 50.0, electric_brake: 0.5}
    - {t_s: 2.0, handle: release}
recording:
  rate_hz: 20.0
