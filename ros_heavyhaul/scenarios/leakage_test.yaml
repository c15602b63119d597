# The train leakage test on the study's 20,000 t train: charged to 600 kPa, the handle in lap at 1 s (the relay
# valve no longer charges the pipe: the pipe is isolated from the main reservoirs), held for a minute; the reading
# is how far the pipe falls at the lead in that minute. The joints leak 7.8 L/min of free air each at 600 kPa:
# the US train air brake test's 60 CFM limit for the whole train (49 CFR 232.207) shared over its 217 hose
# joints [A: how a real train's leakage is distributed]. The Chinese limit (of the order of 20 kPa in the minute)
# is recalled, not read. Leak-free is the default of every other scenario.
name: leakage_test
description: train leakage test, pipe isolated (lap) for 60 s, 60 CFM of joint leakage over the train
duration_s: 61.0
train:
  formation:
    - {vehicle: HXD1}
    - {vehicle: C80, count: 108}
    - {vehicle: HXD1}
    - {vehicle: C80, count: 108}
  eot: true
  initial_speed_kmh: 0.0
track:
  grade_permille: 0.0
brake:
  submodels: 8
  remote_lag_s: 2.0
  eot_delay_s: 4.0
schedule:
  exchange_step_ms: 100.0
commands:
  script:
    - {t_s: 1.0, handle: lap}
params:
  pipe: {joint_leak_free_air_l_min: 7.8}
recording:
  rate_hz: 2.0
