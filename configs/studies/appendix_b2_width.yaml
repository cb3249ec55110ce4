# Fig. B.1.5: flap peak-to-peak at +-150 V against the actuator's width (0.5-10 mm, (B.3))
# for several crank lengths, solved (4.9) and by free displacement.
name: appendix_b2_width
description: App. B.1.2 static flap p-p at +-150 V against actuator width
device: ../devices/appendix_b.yaml
problem: sweep
settings:
  over:
    - {path: actuator.width, start: 0.5 mm, stop: 10 mm, num: 20}
    - {path: transmission.crank_length, values: [0 mm, 0.25 mm, 0.5 mm, 1 mm]}
  analysis:
    problem: static
    settings: {voltage: {start: -150 V, stop: 150 V, step: 150 V}}
  outputs: [phi_pp_deg, phi_pp_free_deg, x_pp_um, x_free_pp_um]
