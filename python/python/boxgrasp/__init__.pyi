"""Grasp planning for soft hands by bounding-box decomposition: numpy in, numpy out.

Units are SI (metres, radians, kilograms); poses are ``a_from_b`` 4x4 matrices
(``p_in_a = a_from_b @ p_in_b``); quaternions are (x, y, z, w).
"""

from os import PathLike
from typing import Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

Up = Union[None, str, Sequence[float]]
Order = Union[str, Sequence[int], Tuple[float, float, float]]

def hands() -> List[str]:
    """The built-in hand presets, for ``plan(obj, hand=NAME)``."""

def builtins() -> List[str]:
    """The built-in objects, for ``load("builtin:NAME")``."""

def load(
    path: Union[str, "PathLike[str]"],
    up: Up = None,
    units: Optional[str] = None,
    sample: Optional[int] = None,
    seed: int = 0,
) -> "Object":
    """Read an object file (.ply .pcd .stl .obj .xyz .shl) or ``"builtin:NAME"``.

    ``up=None`` finds the resting pose (as ``--up auto``); ``units=None`` guesses from the size
    ("m" or "mm" to choose); ``sample=N`` replaces a mesh's vertices by N surface samples.
    Raises FileNotFoundError, OSError or ValueError with the command line's message.
    """

class Object:
    """An object in metres: its points, its mesh when it has one, its up direction."""

    @staticmethod
    def from_points(
        points: npt.NDArray[Union[np.float32, np.float64]],
        up: Up = None,
        units: Optional[str] = "m",
        drop_non_finite: bool = False,
    ) -> "Object":
        """An object from an (N, 3) float32/float64 C-contiguous array (for example
        ``np.asarray(open3d_cloud.points)``).

        ``up=None`` finds the resting pose; NaN or infinite rows raise ValueError unless
        ``drop_non_finite=True``. Raises TypeError for another dtype, ValueError for another
        shape, a non-contiguous or empty array, or an unusable object (fewer than 4 distinct
        points, all on one line).
        """

    @staticmethod
    def from_mesh(
        vertices: npt.NDArray[Union[np.float32, np.float64]],
        triangles: npt.NDArray[Union[np.int32, np.int64, np.uint32, np.uint64]],
        up: Up = None,
        units: Optional[str] = "m",
        drop_non_finite: bool = False,
    ) -> "Object":
        """An object from a triangle mesh (for example trimesh's ``mesh.vertices, mesh.faces``)."""

    @property
    def points(self) -> npt.NDArray[np.float64]:
        """The points, (N, 3), metres, object frame (a new array)."""
    @property
    def triangles(self) -> Optional[npt.NDArray[np.uint32]]:
        """The mesh's triangles, (M, 3), or None for a point cloud."""
    @property
    def up(self) -> npt.NDArray[np.float64]:
        """The unit up direction, (3,)."""
    @property
    def support_height_m(self) -> float:
        """Height of the support plane along ``up``, metres."""
    @property
    def source(self) -> str:
        """A path, ``builtin:NAME``, ``<points>`` or ``<mesh>``."""
    @property
    def warnings(self) -> List[str]:
        """What the reader noticed: units guessed, points dropped..."""
    @property
    def fingerprint(self) -> str:
        """The fingerprint output files carry (hex)."""
    def __len__(self) -> int: ...

class Decomposition:
    """Boxes in grasp order: box k is centred at ``centers[k]``, its axes the columns of
    ``rotations[k]``, its half sides ``half_extents[k]``."""

    @property
    def centers(self) -> npt.NDArray[np.float64]:
        """(K, 3), metres."""
    @property
    def rotations(self) -> npt.NDArray[np.float64]:
        """(K, 3, 3): column j of ``rotations[k]`` is box k's axis j (object frame)."""
    @property
    def half_extents(self) -> npt.NDArray[np.float64]:
        """(K, 3), metres."""
    @property
    def labels(self) -> npt.NDArray[np.int64]:
        """(N,): each point's box, -1 for none."""
    @property
    def node_ids(self) -> npt.NDArray[np.uint64]:
        """(K,): the boxes' node ids (for ``plan(order=[...])``)."""
    def __len__(self) -> int: ...

def decompose(
    obj: Object,
    *,
    fit: str = "min-volume",
    split_criterion: str = "volume",
    threshold: float = 0.9,
    min_points: int = 3,
    min_volume: float = 1e-5,
    max_depth: Optional[int] = None,
    cut_cost: str = "relative",
    order: Order = "outermost",
) -> Decomposition:
    """Split the object into boxes (the command line's decomposition flags as keywords)."""

class Plan:
    """Planned hand poses, in the planner's order."""

    @property
    def object_from_hand(self) -> npt.NDArray[np.float64]:
        """(M, 4, 4) homogeneous matrices: ``p_in_object = T @ p_in_hand``."""
    @property
    def quat_xyzw(self) -> npt.NDArray[np.float64]:
        """(M, 4) rotations as quaternions (x, y, z, w)."""
    @property
    def positions(self) -> npt.NDArray[np.float64]:
        """(M, 3) palm origins in the object frame, metres."""
    @property
    def box_ids(self) -> npt.NDArray[np.int64]:
        """(M,) indices into ``decomposition`` (-1 for the surface baseline)."""
    @property
    def x_t(self) -> npt.NDArray[np.float64]:
        """(M,) translation along the hand's x from the aligned pose, metres."""
    @property
    def alpha_t(self) -> npt.NDArray[np.float64]:
        """(M,) rotation about the hand's x from the aligned pose, radians."""
    @property
    def rejections(self) -> Dict[str, int]:
        """Rejected or missing poses by reason."""
    @property
    def poses_wanted(self) -> int: ...
    @property
    def method(self) -> str: ...
    @property
    def hand(self) -> str: ...
    @property
    def decomposition(self) -> Decomposition: ...
    def to_json(self) -> str:
        """The plan file ``boxgrasp plan --out`` writes."""
    def __len__(self) -> int: ...

def plan(
    obj: Object,
    hand: str = "softhand-paper",
    seed: int = 0,
    *,
    method: str = "mvbb",
    boxes: int = 5,
    per_box: int = 40,
    standoff: Optional[float] = None,
    order: Order = "outermost",
    fit: str = "min-volume",
    split_criterion: str = "volume",
    threshold: float = 0.9,
    min_points: int = 3,
    min_volume: float = 1e-5,
    max_depth: Optional[int] = None,
    cut_cost: str = "relative",
) -> Plan:
    """Plan grasps; the same object, hand, seed and keywords give ``boxgrasp plan``'s poses.
    An unknown hand raises ValueError listing the built-in ones."""

class Simulation:
    """One physics trial per pose of a plan."""

    @property
    def criteria(self) -> List[str]: ...
    def success(self, criterion: str) -> npt.NDArray[np.bool_]:
        """(M,) whether the object was held under ``criterion``."""
    def outcomes(self, criterion: str) -> List[str]:
        """Per trial: "success", "failure" or "invalid"."""
    def success_rate(self, criterion: str) -> float: ...
    def trials(self) -> List[dict]:
        """Every trial in full, as ``boxgrasp simulate --out`` writes them."""
    @property
    def body(self) -> str: ...
    @property
    def object_mass_kg(self) -> float: ...
    @property
    def warnings(self) -> List[str]: ...
    def __len__(self) -> int: ...

def simulate(
    obj: Object,
    plan: Plan,
    criteria: Union[str, Sequence[str]] = "all",
    body: Optional[str] = None,
    mass: Optional[float] = None,
    threads: Optional[int] = None,
    progress: Optional[Callable[[int, int], None]] = None,
) -> Simulation:
    """Simulate the hand closing at every pose (rapier3d), GIL released; Ctrl-C raises
    KeyboardInterrupt. ``criteria``: "all" or some of "authors", "release", "lift"."""
