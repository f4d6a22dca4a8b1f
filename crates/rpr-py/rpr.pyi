"""Kinematics, dynamics and trajectories of serial robot arms (rpr, in Rust).

SI units throughout: joint positions in rad (revolute) or m (prismatic), velocities in
rad/s or m/s, accelerations in rad/s^2 or m/s^2, torques in N m and forces in N.
Joint vectors have shape (n,); batches of states (N, n). Float64 numpy arrays are read
in place and must be C-contiguous; lists and arrays of other dtypes are converted.
"""

from os import PathLike
from typing import Any, Optional, Sequence, TypedDict, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = Union[npt.NDArray[np.float64], Sequence[float]]
BatchLike = Union[npt.NDArray[np.float64], Sequence[Sequence[float]]]
Path = Union[str, "PathLike[str]"]

class RprError(Exception):
    """Base class of every error rpr raises; raised itself for a failure inside the
    kinematics or dynamics that is not the input's fault."""

class RobotFileError(RprError):
    """A robot file (TOML) or URDF that cannot be read or is invalid."""

class ScenarioError(RprError):
    """A scenario file that cannot be read or is invalid, or a motion that cannot be sampled."""

class UnreachableError(RprError):
    """A pose or path that no joint vector (within the limits) reaches."""

class ArgumentError(RprError, ValueError):
    """An argument of the wrong shape, length, type or value (non-finite, non-contiguous)."""

class IkSolution:
    """One inverse-kinematics solution."""

    @property
    def q(self) -> npt.NDArray[np.float64]:
        """The joint vector, shape (n,), rad or m."""
    @property
    def branch(self) -> str:
        """"d2+" / "d2-" (RPR closed form), or the numeric solver's label."""
    @property
    def within_limits(self) -> bool:
        """True when every joint is within its position limits."""
    @property
    def residual(self) -> float:
        """Forward-kinematics error at q against the target (m and rad)."""
    @property
    def method(self) -> str:
        """"closed-form" or "numeric"."""

class Robot:
    """A serial robot arm of revolute and prismatic joints.

    Each joint may have a drive (the robot file's `armature` and `friction = { viscous,
    coulomb }`, 0 by default): armature Ia (kg m^2 or kg), viscous friction b (N m s/rad or
    N s/m), Coulomb friction fc (N m or N). With M, C, G the rigid links':
    rnea = (M + diag(Ia)) qdd + C qd + G + b qd + fc sign(qd), sign(0) = 0;
    crba = M + diag(Ia); forward_dynamics inverts rnea; coriolis and gravity are C and G only;
    joint_friction = b qd + fc sign(qd).
    """

    @staticmethod
    def from_toml(path: Path) -> Robot:
        """Loads a robot file (TOML); raises RobotFileError naming file, line, joint and field."""
    @staticmethod
    def from_urdf(path: Path, tip: Optional[str] = None) -> Robot:
        """Imports a URDF's chain from the root link to `tip`; raises RobotFileError."""
    @staticmethod
    def report_arm() -> Robot:
        """The case study's 3-DOF planar RPR arm: q = (theta1 rad, d2 m, theta3 rad)."""
    @property
    def name(self) -> str: ...
    @property
    def dof(self) -> int:
        """The number of joints n."""
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def joint_kinds(self) -> list[str]:
        """"revolute" or "prismatic" per joint."""
    @property
    def position_limits(self) -> npt.NDArray[np.float64]:
        """Shape (n, 2): lower, upper (rad or m; +-inf when unbounded)."""
    @property
    def velocity_limits(self) -> npt.NDArray[np.float64]:
        """Shape (n,): rad/s or m/s."""
    @property
    def effort_limits(self) -> npt.NDArray[np.float64]:
        """Shape (n,): N m or N."""
    @property
    def armature(self) -> npt.NDArray[np.float64]:
        """Ia, shape (n,): rotor inertia reflected to each joint, kg m^2 or kg (0 when absent)."""
    @property
    def viscous_friction(self) -> npt.NDArray[np.float64]:
        """b, shape (n,): N m s/rad or N s/m (0 when absent)."""
    @property
    def coulomb_friction(self) -> npt.NDArray[np.float64]:
        """fc, shape (n,): N m or N (0 when absent)."""
    @property
    def gravity_vector(self) -> npt.NDArray[np.float64]:
        """Gravity acceleration in the world frame, shape (3,), m/s^2."""
    @property
    def is_planar(self) -> bool: ...
    @property
    def warnings(self) -> list[str]: ...
    def to_toml(self) -> str: ...
    def fk(self, q: ArrayLike) -> npt.NDArray[np.float64]:
        """Tool pose T(world, tool)(q), shape (4, 4), positions in m."""
    def frames(self, q: ArrayLike) -> npt.NDArray[np.float64]:
        """Joint frames T(world, i)(q), i = 1..n, shape (n, 4, 4)."""
    def jacobian(self, q: ArrayLike) -> npt.NDArray[np.float64]:
        """Geometric Jacobian, shape (6, n): linear velocity rows (m/s) then angular (rad/s), world frame."""
    def jacobian_dot(self, q: ArrayLike, qd: ArrayLike) -> npt.NDArray[np.float64]:
        """dJ/dt (q, qd), shape (6, n): tool acceleration = J qdd + Jdot qd."""
    def ik(
        self, pose: Union[ArrayLike, npt.NDArray[np.float64]], all: bool = False, seed: Optional[ArrayLike] = None
    ) -> list[IkSolution]:
        """Inverse kinematics of (x, y, phi), (x, y, z, roll, pitch, yaw) or a 4x4 pose."""
    def rnea(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> npt.NDArray[np.float64]:
        """tau = M(q) qdd + C(q, qd) qd + G(q) + Ia qdd + b qd + fc sign(qd), shape (n,), N m or N (RNEA)."""
    def crba(self, q: ArrayLike) -> npt.NDArray[np.float64]:
        """Mass matrix with the armature, M(q) + diag(Ia), shape (n, n) (CRBA);
        kinetic energy qd^T (M + diag(Ia)) qd / 2."""
    def coriolis(self, q: ArrayLike, qd: ArrayLike) -> npt.NDArray[np.float64]:
        """Coriolis matrix C(q, qd) of the rigid links (no drive terms), shape (n, n),
        Christoffel-consistent (Mdot - 2C skew)."""
    def gravity(self, q: ArrayLike) -> npt.NDArray[np.float64]:
        """G(q) = RNEA(q, 0, 0) of the rigid links (the drive terms vanish at rest), shape (n,), N m or N."""
    def velocity_terms(self, q: ArrayLike, qd: ArrayLike) -> npt.NDArray[np.float64]:
        """V(q, qd) = C(q, qd) qd of the rigid links (one RNEA pass), shape (n,), N m or N."""
    def nonlinear_effects(self, q: ArrayLike, qd: ArrayLike) -> npt.NDArray[np.float64]:
        """h(q, qd) = rnea(q, qd, 0) = C qd + G + b qd + fc sign(qd), shape (n,), N m or N."""
    def kinetic_energy(self, q: ArrayLike, qd: ArrayLike) -> float:
        """T = qd^T (M(q) + diag(Ia)) qd / 2, J."""
    def potential_energy(self, q: ArrayLike) -> float:
        """U = -sum_i m_i g . p_com_i(q), J; dU/dq = gravity(q)."""
    def joint_friction(self, qd: ArrayLike) -> npt.NDArray[np.float64]:
        """F(qd) = b qd + fc sign(qd) (sign(0) = 0), shape (n,), N m or N."""
    def forward_dynamics(self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike) -> npt.NDArray[np.float64]:
        """qdd = (M(q) + diag(Ia))^-1 (tau - C qd - G - b qd - fc sign(qd)), shape (n,), rad/s^2 or m/s^2."""
    def rnea_batch(self, q: BatchLike, qd: BatchLike, qdd: BatchLike) -> npt.NDArray[np.float64]:
        """rnea (drive terms included) for N states: (N, n) arrays in, (N, n) out; GIL released, every core."""
    def crba_batch(self, q: BatchLike) -> npt.NDArray[np.float64]:
        """crba (M + diag(Ia)) for N states: (N, n) in, (N, n, n) out."""
    def coriolis_batch(self, q: BatchLike, qd: BatchLike) -> npt.NDArray[np.float64]:
        """coriolis (rigid links only) for N states: (N, n) in, (N, n, n) out."""
    def gravity_batch(self, q: BatchLike) -> npt.NDArray[np.float64]:
        """gravity (rigid links only) for N states: (N, n) in, (N, n) out."""
    def forward_dynamics_batch(self, q: BatchLike, qd: BatchLike, tau: BatchLike) -> npt.NDArray[np.float64]:
        """forward_dynamics (drive terms included) for N states: (N, n) in, (N, n) out."""

class ActiveRun(TypedDict):
    s: tuple[float, float]
    limit: str
    joint: Optional[int]

class Scenario:
    """A motion of a robot, from a scenario file."""

    @property
    def title(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def robot(self) -> Robot: ...
    @property
    def dt(self) -> float:
        """The sampling step, s."""
    @property
    def duration(self) -> float:
        """The motion's duration, s."""
    def traj(self, dt: Optional[float] = None) -> dict[str, npt.NDArray[np.float64]]:
        """Samples: t (N,), x, y, phi (N,), q, qd, qdd, tau (N, n); tau is Robot.rnea of
        each state (drive terms included)."""
    def retime(self, stages: int = 400, max_stages: int = 100000) -> dict[str, Any]:
        """The time-optimal motion (TOPP-RA): traj()'s arrays plus duration, original_duration,
        uniform_duration (float or None) and active (list of ActiveRun)."""

def load_scenario(path: Path) -> Scenario:
    """Loads a scenario file; raises ScenarioError or RobotFileError."""
