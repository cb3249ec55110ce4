# Fig. B.1.3: flap peak-to-peak at +-150 V against crank length L_OA (0-1 mm, (B.1)) for
# several actuator widths: the swing of the solved equilibrium (4.9) (phi_pp_deg, solid in
# the figure) against the swing the bimorph's free displacement would give through (4.2)
# (phi_pp_free_deg, dashed). L_AB = 2 mm, r4 = 1 mm, t_f = 25 um, phi_0 = 45 deg.
name: appendix_b2_crank
description: App. B.1.2 static flap p-p at +-150 V against crank length, solved and free
device: ../devices/appendix_b.yaml
problem: sweep
settings:
  over:
    - {path: transmission.crank_length, start: 0 mm, stop: 1 mm, num: 21}
    - {path: actuator.width, values: [0.5 mm, 2 mm, 5 mm, 10 mm]}
  analysis:
    problem: static
    settings: {voltage: {start: -150 V, stop: 150 V, step: 150 V}}
  outputs: [phi_pp_deg, phi_pp_free_deg, x_pp_um, x_free_pp_um]
  sensitivities: [transmission.crank_length, actuator.width, actuator.free_length]
