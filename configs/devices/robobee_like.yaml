# A RoboBee-class flap-pitch device, described by lumped values instead of its geometry:
# a lumped actuator driving a constant-ratio transmission, a wing on a polyimide pitch
# hinge. Where each number comes from:
#  - Steinmeyer, Helbling & Wood (2019), Table I (as quoted for this project): actuator
#    stiffness k_a 300 N/m and effective tip mass m_a 25 mg, transmission ratio
#    T 2666 rad/m, transmission flap stiffness k_t 28.2 uN m/rad, total flap-axis inertia
#    J 51.1 mg mm^2 in vacuum (wing and transmission together). With the pitch locked the
#    vacuum flap mode is sqrt((k_a/T^2 + k_t)/(J + m_a/T^2)) / (2 pi) = 180.7 Hz.
#  - assumed (of the size class of RoboBee parts, not from that table): the blocking
#    force per volt (0.75 mN/V: a free displacement of 2.5 um/V, +-250 um at +-100 V, the
#    order of RoboBee bimorphs' free deflection), the masses (actuator 40 mg, transmission
#    5 mg, 40 mg for the airframe and the rest of the vehicle: 85.6 mg in all), the wing (a 15 mm x 3.6 mm rectangle of 0.55 mg, from 1 mm to 16 mm off the
#    flap axis, its leading edge on the pitch axis), the pitch hinge (7.5 um polyimide,
#    1.9 mm wide, 0.1 mm long: k_psi 3.65 uN m/rad), 2 % of critical viscous damping of
#    the flap mode (pitch locked) and of the pitch mode, and the rated voltage (250 V).
#  - the wing inertias are those of the uniform rectangle (flapopt's planform integrals
#    give the same); J_yy of the wing (50.05 mg mm^2) plus the transmission's share
#    (spar, 1.05 mg mm^2) make Table I's 51.1 mg mm^2.
#  - the quasi-steady coefficients are those of Table 4.3.1 (the same blade-element model
#    as the LionFly's).
name: RoboBee-like
description: RoboBee-class flap-pitch device with a lumped actuator and a constant-ratio transmission
model: lumped_flap_pitch

environment:
  air_density: 1.2 kg/m^3
  gravity: 9.81 m/s^2

payload_mass: 40 mg                  # airframe, wiring and the rest of the vehicle (assumed)

actuator:
  kind: lumped
  stiffness: 300 N/m                 # k_a, Table I
  effective_mass: 25 mg              # m_a at the tip, Table I
  force_gain: 0.75 mN/V              # assumed
  mass: 40 mg                        # assumed
  rated_voltage: 250 V               # assumed

transmission:
  kind: ratio
  ratio: 2666 rad/m                  # T, Table I
  flap_stiffness: 28.2 uN*m/rad      # k_t, Table I
  mass: 5 mg                         # assumed

wing:
  root_offset_x: 1.0 mm
  root_offset_y: 0 mm
  planform: {kind: rectangle, span: 15 mm, mean_chord: 3.6 mm}
  mass_properties:
    kind: given
    mass: 0.55 mg
    inertia_yy: 50.05 mg*mm^2        # m (x_r^2 + x_r R + R^2 / 3)
    inertia_xy: -8.415 mg*mm^2       # -m (x_r + R / 2) c / 2
    inertia_xx: 2.376 mg*mm^2        # m c^2 / 3
  added_inertia: computed
  pitch_hinge: {length: 0.1 mm, thickness: 7.5 um, width: 1.9 mm, material: PI-2525}
  spar:
    mass: 0 mg                       # counted in the transmission's mass
    inertia_yy: 1.05 mg*mm^2         # the transmission's share of Table I's J

aerodynamics:
  normal_force_model: sine
  normal_force_coefficient: 3.4
  rotational_damping_coefficient: 5.0

# 2 % of critical: c = 0.04 sqrt(k J) of the flap mode (k = k_a/T^2 + k_t, J = 54.62 mg
# mm^2) and of the pitch mode (k_psi, J_xx). No tuned air damping: in air the
# quasi-steady aerodynamics add the aerodynamic damping (air_model: quasi_steady).
damping:
  flap: {vacuum: 2.48 mN*um*s}
  pitch: {vacuum: 0.118 mN*um*s}
