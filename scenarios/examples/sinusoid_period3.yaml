# Paper §6-5 / Fig. 12: a period-3 gait, locked to a sinusoidal floor (amplitude 4 cm,
# wavelength 4.3 m: three strides per wave, mean stride exactly wavelength/3). The same three
# strides repeat, and the floor phase at touchdown with them; the 3-stride map's leading
# multipliers are a complex pair at |0.80|, the exponent -0.06/s. Near the tongue's edge
# (4.325 m) the lock is weaker (multiplier 0.93); beyond 4.35 m it slides (quasi-periodic).
# Inside the tongue: period-9 (4.275), chaos (4.225-4.25), period-6 (4.15-4.2):
# sinusoid_resonance_map.yaml. At 1 cm the floor never locks (sinusoid_near_period3.yaml).
name: sinusoid_period3
duration: 100.0
dt: 1.0e-4
terrain: {type: sinusoid, amplitude: 0.04, wavelength: 4.3, start: 3.0}
walkers:
  - name: a
integration: {locate_events: true}
analysis: {start: 40.0, dynamics: true}
output: {log_rate: 50}
