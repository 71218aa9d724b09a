"""Type stubs of the native ``cfsr._cfsr`` module (the ``cfsr`` package re-exports it)."""

import os
from typing import Any, Callable, Dict, List, Literal, Optional, Sequence, Tuple, TypedDict, Union, final

import numpy as np
import numpy.typing as npt

__version__: str
__all__ = [
    "__version__",
    "Robot",
    "Orbit",
    "Environment",
    "Simulator",
    "EARTH_MU",
    "EARTH_RADIUS",
    "run_scenario",
    "default_scenario",
    "cli_main",
    "campaign_runs",
    "campaign_columns",
    "campaign_materialize",
    "campaign_part",
    "CampaignOutput",
]

EARTH_MU: float
"""Earth's gravitational parameter (m^3/s^2)."""
EARTH_RADIUS: float
"""Earth's equatorial radius (m)."""

_ArrayLike = Union[npt.ArrayLike, Sequence[float]]
_F64 = npt.NDArray[np.float64]

class _CameraRequired(TypedDict):
    eye: _ArrayLike
    target: _ArrayLike

class _Camera(_CameraRequired, total=False):
    """A pinhole camera in the reference frame (m); ``up`` defaults to +z, ``fov_y`` (rad) to 30 deg."""

    up: _ArrayLike
    fov_y: float

@final
class Robot:
    """A floating-base robot (spacecraft base + tree of arms) and a workspace to evaluate it.

    q (nq,) = [p (3, m), quaternion x y z w (base -> reference), joint positions];
    v (nv,) = [base linear (3, m/s), base angular (3, rad/s) velocity in base axes, joint rates];
    tau (nv,) = [base force (3, N), base moment (3, N m) in base axes, joint efforts].
    6-vectors and 6-row Jacobians are [linear; angular]. No gravity, inertial reference frame.
    """

    @staticmethod
    def from_urdf(path: Union[str, "os.PathLike[str]"]) -> "Robot":
        """Loads a URDF file on a free-flying base (Pinocchio's body/joint/frame order)."""
    @staticmethod
    def from_urdf_string(text: str) -> "Robot":
        """Builds the robot from URDF text; ValueError names the offending link/joint."""
    @staticmethod
    def default() -> "Robot":
        """The built-in dual-arm servicer spacecraft."""
    def with_reaction_wheels(self, wheels: List[Dict[str, Any]]) -> "Robot":
        """This robot with reaction wheels on its base, as its last joints (rotors moved out of the
        locked-rotor base); each dict: axis, inertia, max_torque, max_speed[, viscous_friction,
        coulomb_friction]."""
    def reaction_wheel_torques(self, v: _ArrayLike, command: _ArrayLike) -> Tuple[_F64, bool]:
        """Generalized force (nv,) of the wheel motors for ``command`` within the limits, less friction,
        and whether a limit cut it."""
    def reaction_wheel_momentum(self, v: _ArrayLike) -> _F64:
        """The wheels' angular momentum relative to the base (N m s, base axes)."""
    @property
    def name(self) -> str: ...
    @property
    def nq(self) -> int:
        """Configuration dimension (7 + one per joint, two per continuous joint)."""
    @property
    def nv(self) -> int:
        """Velocity dimension (6 + number of joints)."""
    @property
    def n_joints(self) -> int: ...
    @property
    def n_bodies(self) -> int:
        """Bodies, base included: the row count of ``f_ext``."""
    @property
    def total_mass(self) -> float:
        """Total mass (kg)."""
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def body_names(self) -> List[str]:
        """Base first; the row order of ``f_ext``."""
    @property
    def frame_names(self) -> List[str]: ...
    @property
    def lower_limits(self) -> _F64:
        """(nq,) lower position limits; -inf for base and continuous-joint entries."""
    @property
    def upper_limits(self) -> _F64:
        """(nq,) upper position limits; +inf for base and continuous-joint entries."""
    @property
    def velocity_limits(self) -> _F64:
        """(nv,) velocity limits; +inf for the base and where URDF gives none."""
    @property
    def effort_limits(self) -> _F64:
        """(nv,) effort limits; +inf for the base and where URDF gives none."""
    def neutral(self) -> _F64:
        """(nq,) base at the origin, identity attitude, joints at 0 (clamped to limits)."""
    def random_configuration(self, seed: int) -> _F64:
        """(nq,) reproducible random configuration for ``seed``."""
    def integrate(self, q: _ArrayLike, v: _ArrayLike, dt: float) -> _F64:
        """(nq,) q (+) v dt on the configuration manifold (pinocchio.integrate(q, v*dt))."""
    def mass_matrix(self, q: _ArrayLike) -> _F64:
        """(nv, nv) joint-space inertia H(q)."""
    def bias_forces(self, q: _ArrayLike, v: _ArrayLike) -> _F64:
        """(nv,) C(q, v) v (Pinocchio's nonLinearEffects with zero gravity)."""
    def forward_dynamics(
        self, q: _ArrayLike, v: _ArrayLike, tau: _ArrayLike, f_ext: Optional[_ArrayLike] = None
    ) -> _F64:
        """(nv,) acceleration; f_ext (n_bodies, 6) rows [force; moment] in body axes."""
    def inverse_dynamics(
        self, q: _ArrayLike, v: _ArrayLike, a: _ArrayLike, f_ext: Optional[_ArrayLike] = None
    ) -> _F64:
        """(nv,) generalized force producing ``a``; f_ext as in forward_dynamics."""
    def center_of_mass(self, q: _ArrayLike) -> _F64:
        """(3,) system CoM in the reference frame (m)."""
    def momentum(self, q: _ArrayLike, v: _ArrayLike, point: Optional[_ArrayLike] = None) -> _F64:
        """(6,) [linear; angular about the origin or ``point``], reference axes."""
    def kinetic_energy(self, q: _ArrayLike, v: _ArrayLike) -> float:
        """Kinetic energy (J)."""
    def frame_pose(self, q: _ArrayLike, name: str) -> _F64:
        """(4, 4) homogeneous transform frame -> reference."""
    def frame_jacobian(
        self, q: _ArrayLike, name: str, reference: Literal["aligned", "local"] = "aligned"
    ) -> _F64:
        """(6, nv) frame Jacobian, rows [linear; angular]."""
    def generalized_jacobian(self, q: _ArrayLike, name: str) -> _F64:
        """(6, n) generalized Jacobian J* (zero-momentum motion), reference axes."""
    def centroidal_momentum_matrix(self, q: _ArrayLike) -> _F64:
        """(6, nv) A_G: h_G = A_G v about the CoM, reference axes."""
    def paper_model(self, q: _ArrayLike, v: _ArrayLike) -> Dict[str, _F64]:
        """Keys H_T, D_sc, D_scm, D_m, b_T, C_sc, C_xiB (reference-aligned velocities)."""
    def forward_dynamics_batch(self, Q: _ArrayLike, V: _ArrayLike, TAU: _ArrayLike) -> _F64:
        """(N, nv) forward dynamics per row; releases the GIL, uses all cores."""
    def inverse_dynamics_batch(self, Q: _ArrayLike, V: _ArrayLike, A: _ArrayLike) -> _F64:
        """(N, nv) inverse dynamics per row; releases the GIL, uses all cores."""
    def mass_matrix_batch(self, Q: _ArrayLike) -> _F64:
        """(N, nv, nv) mass matrix per row; releases the GIL, uses all cores."""
    def render(
        self,
        q: _ArrayLike,
        width: int = 640,
        height: int = 480,
        view: Literal["iso", "radial", "along-track", "orbit-normal"] = "iso",
        camera: Optional[_Camera] = None,
        com_markers: bool = True,
        lvlh_axes: bool = True,
        body_frames: bool = False,
        target_size: Optional[_ArrayLike] = None,
        grasp_point: Optional[_ArrayLike] = None,
        urdf: Optional[Union[str, "os.PathLike[str]"]] = None,
    ) -> npt.NDArray[np.uint8]:
        """(height, width, 4) uint8 RGBA image of the robot at q, rendered headless (wgpu;
        lavapipe without a GPU). Row 0 is the top. Bodies coloured by class; CoM markers,
        LVLH axes (x red, y green, z blue), body-frame axes, target box, grasp point optional.
        The camera looks along ``view`` and frames the scene, unless ``camera`` fixes a pinhole
        camera: focal length (height/2)/tan(fov_y/2) pixels, principal point at the centre.
        ``urdf`` draws that file's visuals (same robot) instead of the model-derived shapes.
        RuntimeError without a graphics adapter; ValueError for bad sizes or arguments."""
    def animate(
        self,
        qs: _ArrayLike,
        fps: float = 10.0,
        width: int = 480,
        height: int = 360,
        view: Literal["iso", "radial", "along-track", "orbit-normal"] = "iso",
        urdf: Optional[Union[str, "os.PathLike[str]"]] = None,
        gif: Optional[Union[str, "os.PathLike[str]"]] = None,
    ) -> npt.NDArray[np.uint8]:
        """(n, height, width, 4) uint8 frames of the configurations qs (time order) seen by one
        fitted camera, the end-effector trail growing; with ``gif`` also a looping animated GIF
        at ``fps`` there (notebooks: ``IPython.display.Image(filename=gif)``)."""

class _OrbitState(TypedDict):
    position_eci: _F64
    """(3,) target CoM from the Earth's centre, ECI (m)."""
    velocity_eci: _F64
    """(3,) target velocity, ECI (m/s)."""
    lvlh_to_eci: _F64
    """(3, 3) C_IT: columns are the Hill LVLH axes (x radial out, y along-track, z normal) in ECI."""
    omega: _F64
    """(3,) angular velocity of the LVLH frame w.r.t. inertial space, LVLH axes (rad/s)."""
    omega_dot: _F64
    """(3,) its time derivative, LVLH axes (rad/s^2)."""
    radius: float
    """Orbit radius |R_t| (m)."""

class _OrbitElements(TypedDict):
    a: float
    e: float
    i: float
    raan: float
    argp: float
    nu: float

@final
class Orbit:
    """The target's Keplerian (two-body) orbit; SI units, angles in rad, t in s from epoch."""

    @staticmethod
    def circular(altitude: Optional[float] = None, radius: Optional[float] = None) -> "Orbit":
        """Circular equatorial Earth orbit: exactly one of altitude above EARTH_RADIUS or radius (m)."""
    @staticmethod
    def keplerian(
        a: float,
        e: float = 0.0,
        i: float = 0.0,
        raan: float = 0.0,
        argp: float = 0.0,
        nu: float = 0.0,
        mu: float = ...,
    ) -> "Orbit":
        """Classical elements at epoch (a in m, angles in rad, 0 <= e < 1); mu defaults to EARTH_MU."""
    @property
    def mean_motion(self) -> float:
        """n = sqrt(mu / a^3) (rad/s)."""
    @property
    def period(self) -> float:
        """2 pi / n (s)."""
    @property
    def mu(self) -> float:
        """Gravitational parameter (m^3/s^2)."""
    @property
    def elements(self) -> _OrbitElements:
        """Elements at epoch: a (m), e, i, raan, argp, nu (rad)."""
    def state(self, t: float) -> _OrbitState:
        """Target state and Hill LVLH frame ``t`` seconds after epoch."""

@final
class Environment:
    """Orbital environment: q and v live in the target's rotating Hill LVLH frame."""

    def __new__(
        cls,
        orbit: Orbit,
        relative_gravity: Optional[Literal["linear", "nonlinear", "off"]] = "nonlinear",
        gravity_gradient: bool = True,
        j2: bool = False,
        drag: Optional[Dict[str, Any]] = None,
        srp: Optional[Dict[str, Any]] = None,
    ) -> "Environment":
        """The description of a scenario's [environment] (docs/scenario.md), with its defaults
        and checks. relative_gravity: "nonlinear" (exact), "linear" (Clohessy-Wiltshire) or
        "off" (None is a deprecated "off").

        drag keys ([environment.drag]): cd, area_m2, center_of_pressure_b_m,
        target_ballistic_coefficient_m2_per_kg, rho0_kg_per_m3, h0_m, scale_height_m. srp keys
        ([environment.srp]): cr, area_m2, center_of_pressure_b_m, sun_direction_eci,
        sun_distance_m, target_area_to_mass_m2_per_kg. The names without units (area, rho0, ...)
        are deprecated aliases. Unknown keys and values out of range raise ValueError naming
        the key. J2, target drag or target SRP propagate the target
        numerically (its LVLH frame then also turns about x)."""
    def target_state(self, t: float) -> Dict[str, Any]:
        """Target state and LVLH rates at t (as Orbit.state, plus acceleration_eci)."""
    @property
    def j2(self) -> bool: ...
    @property
    def orbit(self) -> Orbit: ...
    @property
    def relative_gravity(self) -> Literal["linear", "nonlinear", "off"]: ...
    @property
    def gravity_gradient(self) -> bool: ...

_Control = Union[None, _ArrayLike, Callable[[float, _F64, _F64], _ArrayLike]]

class _RecordingRequired(TypedDict):
    t: _F64
    """(N,) time (s)."""
    q: _F64
    """(N, nq) configuration."""
    v: _F64
    """(N, nv) velocity."""
    com: _F64
    """(N, 3) system CoM in the reference frame (m)."""
    momentum: _F64
    """(N, 6) [linear (kg m/s); angular about the reference origin (kg m^2/s)], reference axes."""
    kinetic_energy: _F64
    """(N,) kinetic energy relative to the reference frame (J)."""
    tau: _F64
    """(N, nv) generalized force applied at each sample (base force, moment, joint efforts)."""
    stop: Literal["duration", "non_finite", "target_distance"]

class _Recording(_RecordingRequired, total=False):
    """What ``Simulator.run`` returns; the keys below are present only with an environment."""

    base_position_eci: _F64
    """(N, 3) inertial position of the base origin (m)."""
    base_velocity_eci: _F64
    """(N, 3) inertial velocity of the base origin (m/s)."""
    target_position_eci: _F64
    """(N, 3) inertial position of the target (m)."""
    disturbances: Dict[str, _F64]
    """model name -> (N, 6) [force (N); moment about the system CoM (N m)], LVLH axes."""
    jacobi_integral: _F64
    """(N,) Jacobi integral (J) where defined (circular orbit, linear gravity, no J2/drag/SRP)."""

@final
class Simulator:
    """RK4 (or adaptive DP5(4)) simulation of a copy of ``robot``, in free space (environment=None,
    inertial reference frame) or relative to a target (q, v relative to its Hill LVLH frame:
    x radial out, y along-track, z orbit normal). Layouts as Robot; starts neutral, at rest, t = 0.
    """

    def __new__(
        cls,
        robot: Robot,
        environment: Optional[Environment] = None,
        dt: float = 0.01,
        integrator: Literal["rk4", "rk45"] = "rk4",
        rtol: float = 1e-10,
        atol: float = 1e-12,
    ) -> "Simulator":
        """dt in s (> 0); integrator: "rk4" (one fixed step per dt) or "rk45" (adaptive
        Dormand-Prince 5(4) sub-steps per dt meeting rtol/atol)."""
    def reset(self, q: _ArrayLike, v: Optional[_ArrayLike] = None, t: float = 0.0) -> None:
        """Sets q (nq,), v (nv,; zeros if None) and t (s); validated first."""
    def step(self, tau: _Control = None) -> None:
        """One RK4 step; tau: None (zero), array (nv,) held, or f(t, q, v) at the stage times."""
    def run(self, duration: float, control: _Control = None, record_every: int = 1) -> _Recording:
        """Runs for duration s (whole steps), recording the start and every record_every-th step."""
    @property
    def t(self) -> float:
        """Current time (s)."""
    @property
    def q(self) -> _F64:
        """(nq,) current configuration (a copy)."""
    @property
    def v(self) -> _F64:
        """(nv,) current velocity (a copy)."""
    @property
    def dt(self) -> float: ...
    @property
    def integrator(self) -> str: ...
    @property
    def nq(self) -> int: ...
    @property
    def nv(self) -> int: ...
    @property
    def environment(self) -> Optional[Environment]: ...
    @property
    def stop_distance(self) -> Optional[float]:
        """run stops when |base origin| < stop_distance (m, to the reference origin); None: off."""
    @stop_distance.setter
    def stop_distance(self, value: Optional[float]) -> None: ...

def run_scenario(
    scenario: Optional[str] = None,
    *,
    path: Optional[str] = None,
    mode: Optional[Literal["controlled_floating", "free_flying", "free_floating"]] = None,
    mcap: Optional[str] = None,
    controller: Optional[Callable[[float, _F64, _F64, _F64], _ArrayLike]] = None,
    allow_large: bool = False,
    dataframe: bool = False,
) -> Dict[str, Any]:
    """Run a scenario (TOML text, "capture", "capture-detumble", a file via path, or the
    default approach and capture); returns the summary metrics and a "series" dict of per-step
    arrays (with dataframe=True a pandas.DataFrame with the columns of ``cfsr run --series``).
    The dict holds ``t`` (s), ``ee_error_m``, ``base_displacement_m``, ``base_force_n`` per
    step, and ``t_logged`` (s), ``q`` (logged, nq), ``v`` (logged, nv): the servicer's state at
    every logged step (the first, every ``simulation.log_every`` steps and the last) in the
    public layout (relative to LVLH), before and after capture alike: once rigid the target is fixed
    to the end effector and moves with it, so the layout is unchanged. With a free target also
    ``target_position`` (m), ``target_quaternion`` (xyzw, target -> LVLH),
    ``target_velocity`` (m/s), ``target_angular_velocity`` (rad/s), ``grasp_force`` (N) and
    ``grasp_torque`` (N m), one row per step in LVLH axes. Runs above 10^7 steps (or, with
    mcap, an estimated 2 GB log) raise ValueError unless allow_large."""

def default_scenario() -> str:
    """The built-in default scenario as TOML."""

def cli_main(argv: List[str]) -> int:
    """Runs the ``cfsr`` command line with ``argv`` (program name first); returns its exit status."""

def campaign_runs(text: str, base_dir: str) -> int:
    """The number of runs of the campaign TOML ``text`` (relative scenario paths against
    ``base_dir``); ValueError naming the key of an invalid campaign."""

def campaign_columns(text: str, base_dir: str) -> List[Tuple[str, str]]:
    """The (name, type) of each column of the campaign's rows, in order; type is "f64",
    "i64", "u64", "bool" or "str"."""

def campaign_materialize(text: str, base_dir: str, index: int) -> str:
    """The complete scenario TOML of run ``index``."""

def campaign_part(text: str, base_dir: str, start: int, stop: int) -> bytes:
    """Runs ``[start, stop)`` with the GIL released; its rows as a campaign part (Parquet
    bytes with the campaign identity and the row checksum in the footer)."""

@final
class CampaignOutput:
    """A campaign's output directory, locked from creation to ``finish``."""

    def __new__(
        cls,
        text: str,
        base_dir: str,
        out_dir: Union[str, os.PathLike[str]],
        path: Optional[Union[str, os.PathLike[str]]] = None,
        resume: bool = False,
    ) -> "CampaignOutput": ...
    def is_written(self, index: int) -> bool:
        """Whether run ``index`` is already written in the directory."""
    def add_part(self, part: bytes) -> int:
        """Stores a part of ``campaign_part`` (identity and checksum checked); its rows."""
    def close(self) -> None:
        """Releases the directory without finishing it (its parts stay for a resume)."""
    def finish(self, interrupted: bool = False) -> Tuple[int, int]:
        """Merges the parts into runs.parquet, writes summary.json and report.html and
        releases the directory; returns (rows, successes)."""
