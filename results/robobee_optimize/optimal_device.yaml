# RoboBee-like: the optimum of flapopt study robobee_optimize (problem optimize)
# objective lift_per_weight = 1.069068229467121, lift-to-weight 1.069068229467121; IPOPT Solve_Succeeded; verified: yes
# study config sha256 f4078c1c19c6312c7a1b5621037b8d3ab11ae9819dcdf1f29b3065969b9809ad
# input robobee_optimize.yaml sha256 32026718871f3d800223ac0fa859063504f83031952e21666065be8f9e1e35ff
# input ../devices/robobee_like.yaml sha256 5c102c3aae83f492c4a55acdd06692aa6feef64aeb20727c0155def9b832914d
# the optimal drive (a study's, not a device value): frequency 150.87458749693056 Hz, dc 0.0 V, ac 250.0 V
# designed values (written below in SI, to round-trip exactly):
#   wing.pitch_hinge.thickness = 19.30908613 um
# everything else as in robobee_like.yaml with the study's device_overrides
name: RoboBee-like
description: RoboBee-class flap-pitch device with a lumped actuator and a constant-ratio
  transmission (the optimum of study robobee_optimize)
model: lumped_flap_pitch
environment:
  air_density: 1.2 kg/m^3
  gravity: 9.81 m/s^2
payload_mass: 40 mg
actuator:
  kind: lumped
  stiffness: 300 N/m
  effective_mass: 25 mg
  force_gain: 0.75 mN/V
  mass: 40 mg
  rated_voltage: 250 V
transmission:
  kind: ratio
  ratio: 2666 rad/m
  flap_stiffness: 28.2 uN*m/rad
  mass: 5 mg
wing:
  root_offset_x: 1.0 mm
  root_offset_y: 0 mm
  planform:
    kind: rectangle
    span: 15 mm
    mean_chord: 3.6 mm
  mass_properties:
    kind: given
    mass: 0.55 mg
    inertia_yy: 50.05 mg*mm^2
    inertia_xy: -8.415 mg*mm^2
    inertia_xx: 2.376 mg*mm^2
  added_inertia: computed
  pitch_hinge:
    length: 0.1 mm
    thickness: 1.930908612933581e-05 m
    width: 1.9 mm
    material: PI-2525
  spar:
    mass: 0 mg
    inertia_yy: 1.05 mg*mm^2
aerodynamics:
  normal_force_model: sine
  normal_force_coefficient: 3.4
  rotational_damping_coefficient: 5.0
damping:
  flap:
    vacuum: 2.48 mN*um*s
  pitch:
    vacuum: 0.118 mN*um*s
