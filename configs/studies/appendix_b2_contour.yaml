# Fig. B.1.6: the static flap peak-to-peak at +-150 V over actuator length (5-25 mm) and
# width (0.5-10 mm), L_OA = 0.5 mm: filled contours, the best design marked.
name: appendix_b2_contour
description: App. B.1.2 contour of static flap p-p over actuator length and width
device: ../devices/appendix_b.yaml
problem: sweep
settings:
  over:
    - {path: actuator.free_length, start: 5 mm, stop: 25 mm, num: 21}
    - {path: actuator.width, start: 0.5 mm, stop: 10 mm, num: 20}
  analysis:
    problem: static
    settings: {voltage: {start: -150 V, stop: 150 V, step: 150 V}}
  outputs: [phi_pp_deg, x_pp_um]
