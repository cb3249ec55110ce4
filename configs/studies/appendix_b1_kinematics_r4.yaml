# Fig. B.1.1 (top): flap peak-to-peak against crank length L_OA for several vertical
# offsets r4, coupler link L_AB = 1.81 mm, with a prescribed +-100 um actuator displacement
# about the x_ref that holds phi = 45 deg (kinematics only, (4.2)). r4 = 0 and L_OA = 0 are
# allowed: r2 stays positive through the flexure lengths (4.4). Designs that cannot
# assemble (4.1) or whose stroke reaches the dead point are failed points.
name: appendix_b1_kinematics_r4
description: App. B.1.1 flap p-p against crank length for several r4 (L_AB = 1.81 mm)
device: ../devices/appendix_b.yaml
device_overrides: {transmission.coupler_link_length: 1.81 mm}
problem: sweep
settings:
  over:
    - {path: transmission.crank_length, start: 0 mm, stop: 1 mm, num: 21}
    - {path: transmission.vertical_offset, values: [0 mm, 0.25 mm, 0.5 mm, 0.75 mm, 1 mm]}
  analysis: {problem: kinematics, settings: {stroke: 100 um, flap_center: 45 deg}}
  outputs: [phi_pp_deg, harmonic_distortion, dead_point_margin_deg]
  sensitivities: [transmission.crank_length, transmission.vertical_offset]
