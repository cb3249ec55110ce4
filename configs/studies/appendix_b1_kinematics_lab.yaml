# Fig. B.1.1 (bottom): flap peak-to-peak against crank length L_OA for several coupler
# links L_AB, vertical offset r4 = 1 mm, prescribed +-100 um actuator displacement about
# the x_ref that holds phi = 45 deg (kinematics only, (4.2)).
name: appendix_b1_kinematics_lab
description: App. B.1.1 flap p-p against crank length for several L_AB (r4 = 1 mm)
device: ../devices/appendix_b.yaml
problem: sweep
settings:
  over:
    - {path: transmission.crank_length, start: 0 mm, stop: 1 mm, num: 21}
    - {path: transmission.coupler_link_length, values: [1.81 mm, 2 mm, 2.5 mm, 3 mm, 4 mm]}
  analysis: {problem: kinematics, settings: {stroke: 100 um, flap_center: 45 deg}}
  outputs: [phi_pp_deg, harmonic_distortion, dead_point_margin_deg]
