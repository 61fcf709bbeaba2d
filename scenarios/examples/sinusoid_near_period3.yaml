# Paper §6-5: "period-3" on a sinusoidal floor whose wavelength is three strides (4.45 m,
# amplitude 1 cm). It is not locked: three stride lengths (1.43-1.55 m) recur, but the floor
# phase at touchdown slides by -0.0021 wavelengths every three strides (return_map_a.png shows
# three short arcs, not three points), so the gait is quasi-periodic near the 3:1 resonance —
# the prototype's "near-period-3". The slide is proportional to the detuning (+0.0091 at 4.40 m,
# +0.0001 at 4.44 m, -0.0044 at 4.46 m, -0.0088 at 4.48 m): no locking plateau at 1 cm. The
# 3-stride map's floor-phase multiplier is 1.0000 and the exponent ~0.
name: sinusoid_near_period3
duration: 100.0
dt: 1.0e-4
terrain: {type: sinusoid, amplitude: 0.01, wavelength: 4.45, start: 3.0}
walkers:
  - name: a
integration: {locate_events: true}
analysis: {start: 40.0, dynamics: true}
output: {log_rate: 50}
