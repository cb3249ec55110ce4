# Fig. B.1.2: phi(x) with a prescribed +-100 um actuator displacement centred on the x_ref
# that holds phi = 45 deg, for several vertical offsets r4 (L_AB = 2 mm, L_OA = 0.5 mm):
# small r4 flaps more but less linearly; larger r4 moves the dead point to more negative
# angles.
name: appendix_b1_phi_of_x
description: App. B.1.2 flap angle against prescribed actuator displacement for several r4
device: ../devices/appendix_b.yaml
problem: kinematics
settings:
  stroke: 100 um
  flap_center: 45 deg
  vary: {path: transmission.vertical_offset, values: [0 mm, 0.25 mm, 0.5 mm, 1 mm, 1.5 mm]}
