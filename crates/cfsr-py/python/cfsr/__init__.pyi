"""Type stubs of the cfsr Python package (the native ``cfsr._cfsr`` module)."""

import os
from typing import Dict, List, Literal, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str
__all__ = ["Robot", "__version__"]

_ArrayLike = Union[npt.ArrayLike, Sequence[float]]
_F64 = npt.NDArray[np.float64]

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
