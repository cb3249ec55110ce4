# Figs 4.4.1-4.4.3: the model-based redesign of Sec. 4.4, swept in frequency at 0 VDC with
# 300 and 150 VAC. The dissertation reports a peak mean lift of about 1250 uN near 123 Hz
# with the flap resonance at 117 Hz. The device file writes down every choice the text
# leaves open; each variant below changes one of them, so the summary shows how far the
# lift peak moves with it. No parameter is tuned to reach the quoted numbers.
name: redesign
description: LionFly redesign of Sec. 4.4 against frequency (Figs 4.4.1-4.4.3), with what-ifs
device: ../devices/lf1203_redesign.yaml
problem: periodic
settings:
  environment: air
  kinematics: linearised  # the dissertation's model (Sec. 4.2.2), as in lf1203_periodic
  drives:
    - {dc: 0 V, ac: 300 V}
    - {dc: 0 V, ac: 150 V}
  frequency: {start: 40 Hz, stop: 400 Hz, points: 91}
  continuation: arclength
  mesh: {intervals: 40, degree: 4, scheme: legendre}
  trace_frequency: 123 Hz     # the frequency of Fig. 4.4.1
  variants:
    transmission_not_recomputed:
      description: k_phi and the amplification kept at LF1203's 2.5 deg, rest angle 45 deg
      device: {transmission.linearisation_angle: 2.5 deg}
    inertia_scaled_from_cad:
      description: wing inertias of Table 4.3.4 scaled by the mass ratio 1.35 / 10.44
      device:
        wing.mass_properties:
          kind: given
          mass: 1.35 mg
          inertia_yy: 224.76 mg*mm^2
          inertia_xy: -59.62 mg*mm^2
          inertia_xx: 22.65 mg*mm^2
    vein_fraction_from_lf1203:
      description: vein area fraction 0.2394 fitted to LF1203's wing (250 um veins, 20 um membrane, 10.44 mg), giving 1.11 mg
      device: {wing.mass_properties.vein_area_fraction: 0.2394}
    hinge_width_scaled_with_length:
      description: pitch-hinge width scaled with its length (1.710 mm, same width/length as LF1203's hinge)
      device: {wing.pitch_hinge.width: 1.710 mm}
    exact_kinematics:
      description: full slider-rocker kinematics phi(x) instead of the linearised transmission
      kinematics: exact
  reference:                  # Sec. 4.4 / Figs 4.4.2-4.4.3
    peak_mean_lift_uN: 1250
    peak_frequency_hz: 123
    flap_resonance_hz: 117
    lift_to_weight: 1.0
