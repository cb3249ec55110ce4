# Sec. 5.1.2: "selecting an appropriate t_avg, t_psi between 20 to 75 um, the current model
# can be used to find an optimal wing span for a fixed actuator and mechanism". The LF1203
# actuator and slider-rocker (75 VDC / 75 VAC, the Chapter 4 drive; linearised
# transmission, Sec. 4.2.2) with the simplified rectangular wing (aspect ratio 3.46 of
# LF1203, t_avg = 40 um of SUEX; its inertias scale as t R^4 (5.1), its aerodynamics as R^5
# (5.3)-(5.4)): mean lift and lift-to-weight over the span R and the pitch-hinge thickness
# t_psi, the drive frequency re-optimised at every point (IPOPT, the orbit in the NLP, the
# limits of configs/studies/max_lift_per_weight.yaml), warm-started along the grid.
name: wing_span_scaling
description: Sec. 5.1.2 optimal span of the simplified wing over (R, t_psi), frequency re-optimised
device: ../devices/lf1203_rectangular.yaml
problem: sweep
settings:
  over:
    - {path: wing.planform.span, start: 10 mm, stop: 30 mm, num: 11}
    - {path: wing.pitch_hinge.thickness, values: [20 um, 30 um, 45 um, 60 um, 75 um]}
  analysis:
    problem: optimize
    settings:
      environment: air
      kinematics: linearised
      drive: {dc: 75 V, ac: 75 V}
      frequency: 40 Hz
      objective: lift_per_weight
      design:
        - {path: drive.frequency, lower: 10 Hz, upper: 200 Hz}
      limits:
        yield_safety_factor: 1.5
        buckling: {safety_factor: 1.5, end_condition: fixed-fixed}
        max_flap_pp: 90 deg
        max_pitch: 60 deg
        toggle_margin: 5 deg
      mesh: {intervals: 40, degree: 4}
      start: {start: 10 Hz, stop: 200 Hz, points: 77}
  outputs: [lift_to_weight, mean_lift_uN, frequency_hz, weight_uN, mean_input_power_uW]
  sensitivities: [wing.planform.span, wing.pitch_hinge.thickness, wing.mass_properties.thickness]
