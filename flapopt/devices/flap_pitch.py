"""Flap and pitch of a wing on a compliant pitch hinge, coordinates (phi, psi), driven by
an actuator through a transmission with a rigid coupler (Mateti Sec. 4.2.2-4.2.3). The
same model serves every flap-pitch device: what differs between families is the drive
train (actuator and transmission), given as a `DriveTrain`.

U (4.12) = U_train(phi) + 1/2 k_psi psi^2, U_train the strain energy of the actuator and
  the transmission as a function of phi (the train's `energy`, exact or linearised);
T (4.14-4.15) = 1/2 q'^T J q' + 1/2 m_eq (dx/dphi phi')^2, J with the added inertias in air
  (and, for a transmission whose mass follows from its film, the moving links' inertia
  about O in J_phi and their share moving with the actuator tip in m_eq).
  The reflected actuator mass is small (Sec. 4.2.2) but kept: it comes from the energies.
dW (4.13) = (F_act dx/dphi - F_N r_cp,x cos(psi) cos(phi) - c_phi phi') dphi
          + (-F_N r_cp,y + M_psi - c_psi psi') dpsi
  with the actuator's blocking force F_act = G V and the blade-element loads F_N, M_psi of
  `blade_element.BladeElementAerodynamics`. The aerodynamic loads act only in air with
  air_model 'quasi_steady', and then c_phi, c_psi are the
  vacuum values (B.6: "c_phi is the linear viscous damping in vacuum"); with
  'tuned_damping' F_N = M_psi = 0 and c_phi, c_psi are the tuned air values (the linear
  model, Sec. 4.3.1). See `models.common.AirModel`.

Phase: in these sign-consistent equations pure inertial coupling (J_xy < 0) puts psi in
anti-phase with phi; the dissertation calls that "zero degree relative phase".
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, cast

import casadi as ca

from flapopt.components import wing_structure
from flapopt.devices import piezo_outputs
from flapopt.devices.blade_element import BladeElementAerodynamics
from flapopt.models.common import (
    AirModel,
    D31Model,
    DriveSymbols,
    Environment,
    Kinematics,
    ModelError,
    symbolic_parameters,
)
from flapopt.models.lagrangian import Model, lagrangian_model
from flapopt.outputs import (
    ANGLE,
    DIMENSIONLESS,
    METRE,
    MICROMETRE,
    MICRONEWTON,
    MICROWATT,
    MILLINEWTON,
    NEWTON_METRE,
)

if TYPE_CHECKING:
    from flapopt.device import Device
    from flapopt.devices.shared_schema import Aerodynamics, Wing


@dataclass(frozen=True)
class TrainState:
    """The drive train at flap angle phi: the actuator position x(phi), the strain energy
    of actuator and transmission, the transmission hinges' deflections from their
    unstrained state (`flexures.<H>.angle`), and the actuator's rest position."""

    position: ca.SX
    energy: ca.SX
    deflections: dict[str, ca.SX]
    rest_position: ca.SX


class FlapPitchConfig(Protocol):
    """What the flap-pitch model reads of a device's schema besides its drive train."""

    name: str
    wing: Wing
    aerodynamics: Aerodynamics


class DriveTrain(Protocol):
    """An actuator and a transmission, as the flap-pitch model needs them."""

    @property
    def label(self) -> str: ...

    def rest_angle(self, P: dict) -> ca.SX:
        """The flap angle at which actuator and transmission are unstrained."""
        ...

    def blocking_force(self, P: dict, D: dict, voltage: ca.SX, d31_model: D31Model) -> ca.SX:
        """The actuator's blocking force at a voltage."""
        ...

    def state(self, P: dict, D: dict, phi: ca.SX, kinematics: Kinematics) -> TrainState:
        ...

    def drive_outputs(self, P: dict, D: dict, drive: DriveSymbols) -> dict[str, ca.SX]:
        """What the drive imposes on the actuator (`Model.drive_outputs`)."""
        ...


def viscous_damping(P: dict, coordinate: str, air_model: AirModel | None) -> ca.SX:
    """Linear viscous damping of a coordinate ('flap' or 'pitch'): the tuned air value
    for the `tuned_damping` air model, the vacuum value otherwise (see AirModel)."""
    key = "tuned_air" if air_model == "tuned_damping" else "vacuum"
    name = f"damping.{coordinate}.{key}"
    if name not in P:
        raise ModelError(f"{name}: required by air_model 'tuned_damping' (the linear air "
                         "model's tuned damping)")
    return P[name]


def bending_ratios(D: dict, deflections: dict[str, ca.SX]) -> dict[str, ca.SX]:
    """Each hinge's bending over its allowed angle (3.1), `<hinge>.bending_ratio`; within
    yield while |ratio| <= 1. `deflections` maps 'flexures.<H>.angle' or
    'pitch_hinge_angle' to the hinge's deflection from its unstrained state."""
    allowed = {f"flexures.{h}.angle": f"flexures.{h}.max_angle" for h in "OAB"}
    allowed["wing.pitch_hinge.angle"] = "wing.pitch_hinge.max_angle"
    return {f"{name.removesuffix('.angle')}.bending_ratio": angle / D[allowed[name]]
            for name, angle in deflections.items()}

def build_flap_pitch(
    device: Device, environment: Environment, kinematics: Kinematics, d31_model: D31Model,
    air_model: AirModel | None, train: DriveTrain,
) -> Model:
    """The flap-pitch model of a device with a drive train."""
    cfg = cast(FlapPitchConfig, device.config)
    params = symbolic_parameters(device)
    P, D = params.P, params.D
    q = ca.SX.sym("q", 2)
    qd = ca.SX.sym("qd", 2)
    V = ca.SX.sym("V")
    phi, psi = q[0], q[1]
    phid, psid = qd[0], qd[1]
    phi0 = train.rest_angle(P)
    drive_train = train.state(P, D, phi, kinematics)
    x_of_phi, deflections = drive_train.position, drive_train.deflections
    dx_dphi = ca.jacobian(x_of_phi, phi)
    potential = drive_train.energy + 0.5 * D["wing.pitch_hinge.stiffness"] * psi**2

    in_air = environment == "air"
    # the transmission's moving links (a LionFly film transmission; 0 where its mass is
    # given, or lumped into the wing's inertia as in robobee_like)
    J_phi = D["wing.inertia_yy"] + P.get("wing.spar.inertia_yy", 0.0) + D.get(
        "transmission.link_inertia", 0.0)
    J_phipsi = D["wing.inertia_xy"]
    J_psi = D["wing.inertia_xx"]
    if in_air:
        J_phi = J_phi + D["wing.added_inertia_yy"] + P.get("wing.spar.added_inertia_yy", 0.0)
        J_phipsi = J_phipsi + D["wing.added_inertia_xy"]
        J_psi = J_psi + D["wing.added_inertia_xx"]
    kinetic = 0.5 * (J_phi * phid**2 + 2 * J_phipsi * phid * psid + J_psi * psid**2)
    slider_mass = D["actuator.equivalent_mass"] + D.get("transmission.slider_link_mass", 0.0)
    kinetic = kinetic + 0.5 * slider_mass * (dx_dphi * phid) ** 2

    blocking_force = train.blocking_force(P, D, V, d31_model)
    drive_torque = blocking_force * dx_dphi
    Q_phi = drive_torque - viscous_damping(P, "flap", air_model) * phid
    Q_psi = -viscous_damping(P, "pitch", air_model) * psid
    air_outputs = {"normal_force": ca.SX(0), "lift": ca.SX(0)}   # of BladeElementAerodynamics
    if air_model == "quasi_steady":
        air = BladeElementAerodynamics(cfg.aerodynamics).loads(P, D, q, qd)
        Q_phi, Q_psi = Q_phi + air.generalized_forces[0], Q_psi + air.generalized_forces[1]
        air_outputs.update(air.outputs)
    ratios = bending_ratios(D, {**deflections, "wing.pitch_hinge.angle": psi})
    outputs = {
        "phi": phi,
        "psi": psi,
        "x": x_of_phi,
        **deflections,
        "wing.pitch_hinge.angle": psi,
        **ratios,
        **air_outputs,
        "input_power": drive_torque * phid,
        # force of the actuator tip on the transmission, positive along x (negative: the
        # coupler is in compression)
        "actuator_force": (actuator_force := blocking_force
                           - D["actuator.stiffness"] * (x_of_phi - drive_train.rest_position)),
    }
    if "actuator.root_strain_per_force" in D:
        # the bending strain the transmission's load puts on the actuator's root
        outputs["actuator.root_strain"] = actuator_force * D["actuator.root_strain_per_force"]
    acceleration = ca.SX.sym("qdd", 2)
    outputs.update(structure_outputs(D, air_outputs["normal_force"], acceleration, psi))
    if "transmission.frame_rated_load" in D:
        # the load the frame reacts over the load it is sized for (<= 1 within it)
        outputs["transmission.frame.load_ratio"] = (actuator_force
                                                    / D["transmission.frame_rated_load"])
    return lagrangian_model(
        name=f"{cfg.name} flap-pitch, {train.label} ({environment}{_air_label(air_model)}, "
             f"{kinematics} kinematics)",
        coordinates=("phi", "psi"),
        coordinate_scales=(math.radians(10.0), math.radians(10.0)),
        q=q, qd=qd, voltage=V, parameters=params,
        kinetic=kinetic, potential=potential, generalized_force=ca.vertcat(Q_phi, Q_psi),
        outputs=outputs, reference=ca.vertcat(phi0, 0.0),
        output_units={**OUTPUT_UNITS, **dict.fromkeys(deflections, ANGLE),
                      **dict.fromkeys(ratios, DIMENSIONLESS)},
        drive=(drive := DriveSymbols.make()),
        drive_outputs=(drive_outputs := train.drive_outputs(P, D, drive)),
        drive_output_units=piezo_outputs.units(drive_outputs), acceleration=acceleration,
    )


#: the units of the flap-pitch model's outputs (besides the hinges' deflections, angles,
#: and their bending ratios): the wing structure's root moment and tip deflection are
#: shown in SI
OUTPUT_UNITS = {
    "phi": ANGLE, "psi": ANGLE, "x": MICROMETRE, "wing.pitch_hinge.angle": ANGLE,
    "normal_force": MICRONEWTON, "lift": MICRONEWTON, "input_power": MICROWATT,
    "actuator_force": MILLINEWTON, "actuator.root_strain": DIMENSIONLESS,
    "transmission.frame.load_ratio": DIMENSIONLESS,
    "wing.structure.root_moment": NEWTON_METRE,
    "wing.structure.tip_deflection": METRE,
    "wing.structure.deflection_ratio": DIMENSIONLESS,
    "wing.structure.stress_ratio": DIMENSIONLESS,
}


def structure_outputs(D: dict, normal_force: ca.SX, acceleration: ca.SX,
                 psi: ca.SX) -> dict[str, ca.SX]:
    """The wing structure's root moment, its root stress over its strength, the tip
    deflection and that over the span, at the state (`components.wing_structure`), where
    the wing has a structure (a leading-edge spar, or structural veins)."""
    if "wing.structure.bending_stiffness" not in D:
        return {}
    shapes = wing_structure.WingLoadShapes(**{
        name: D[f"wing.structure.{name}"] for name in (
            "aero_moment_arm", "aero_deflection", "flap_moment", "flap_deflection",
            "pitch_moment", "pitch_deflection")})
    moment = wing_structure.root_moment(shapes, normal_force, acceleration[0],
                                        acceleration[1], ca.cos(psi))
    deflection = wing_structure.tip_deflection(shapes, D["wing.structure.bending_stiffness"],
                                               normal_force, acceleration[0],
                                               acceleration[1], ca.cos(psi))
    out = {"wing.structure.root_moment": moment, "wing.structure.tip_deflection": deflection,
           "wing.structure.deflection_ratio": deflection / D["wing.span"]}
    if "wing.structure.strength" in D:
        out["wing.structure.stress_ratio"] = (moment * D["wing.structure.stress_per_moment"]
                                         / D["wing.structure.strength"])
    return out


def _air_label(air_model: AirModel | None) -> str:
    return {None: "", "quasi_steady": ": quasi-steady aerodynamics, vacuum damping",
            "tuned_damping": ": tuned air damping, no aerodynamic forces"}[air_model]
