# Fig. B.1.4: flap peak-to-peak at +-150 V against the actuator's free length (5-25 mm,
# (B.2)) for several widths, solved (4.9) and by free displacement; L_OA = 0.5 mm.
name: appendix_b2_length
description: App. B.1.2 static flap p-p at +-150 V against actuator length
device: ../devices/appendix_b.yaml
problem: sweep
settings:
  over:
    - {path: actuator.free_length, start: 5 mm, stop: 25 mm, num: 21}
    - {path: actuator.width, values: [0.5 mm, 2 mm, 5 mm, 10 mm]}
  analysis:
    problem: static
    settings: {voltage: {start: -150 V, stop: 150 V, step: 150 V}}
  outputs: [phi_pp_deg, phi_pp_free_deg, x_pp_um, x_free_pp_um]
