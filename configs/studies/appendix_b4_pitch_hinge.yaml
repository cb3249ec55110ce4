# App. B.1.4: sizing the pitch hinge. For a target pitch amplitude of 20 deg (40 deg
# peak-to-peak, about LF1203's own at 75 VDC / 75 VAC, 37 Hz), the light-wing formula
# (B.20) gives k_psi = r_cp,y F_N / psi with the flap's resonant rate omega_n a_p of
# (B.15)/(B.18), and (B.21) the hinge width at LF1203's hinge thickness and length. The
# full orbit (flap and pitch, quasi-steady aerodynamics, at 37 Hz) over the hinge width
# shows the width, and through (4.7) the k_psi, that the wing actually needs for that
# pitch (`targets`).
name: appendix_b4_pitch_hinge
description: App. B.1.4 light-wing pitch-hinge sizing against the full orbit
device: ../devices/lf1203.yaml
problem: sweep
settings:
  over:
    - {path: wing.pitch_hinge.width, start: 1 mm, stop: 12 mm, num: 23, spacing: log}
  analysis:
    - problem: periodic
      settings:
        environment: air
        kinematics: linearised
        drives: [{dc: 75 V, ac: 75 V}]
        frequency: 37 Hz
        mesh: {intervals: 40, degree: 4}
    - problem: describing
      settings: {environment: air, kinematics: linearised, drive: {dc: 75 V, ac: 75 V},
                 target_pitch: 20 deg}
  outputs: [psi_pp_deg, phi_pp_deg, phase_deg, mean_lift_uN, pitch_hinge_stiffness_uNm,
            light_wing_pitch_stiffness_uNm, light_wing_pitch_hinge_width_mm]
  targets: [{output: psi_pp_deg, value: 40.0}]
  sensitivities: [wing.pitch_hinge.width]
