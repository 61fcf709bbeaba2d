# Inside the 3:1 resonance of a sinusoidal floor: amplitude 4 cm, wavelength 4.2 m. At 4 cm the
# walker locks to the floor — three strides per wave, mean stride exactly wavelength/3 — for
# wavelengths 4.15-4.325 m (at 3 and 3.5 cm it never locks: the floor phase slides in
# proportion to the detuning). At 4.2 m the locked gait is period-6: two waves per cycle, the
# 6-stride map's leading multiplier -0.68 (real, negative: a period-doubled 3:1 cycle),
# exponent -0.05/s (= ln 0.68 per 6 strides); stride lengths 1.10-1.66 m.
# See sinusoid_chaotic.yaml (4.25 m) for the chaotic gait next to it.
name: sinusoid_period6
duration: 100.0
dt: 1.0e-4
terrain: {type: sinusoid, amplitude: 0.04, wavelength: 4.2, start: 3.0}
walkers:
  - name: a
integration: {locate_events: true}
analysis: {start: 40.0, dynamics: true}
output: {log_rate: 50}
