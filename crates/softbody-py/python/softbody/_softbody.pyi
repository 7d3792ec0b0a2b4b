"""Type stub of the extension module: every class and function of the ``softbody`` package.

Keyword parameters of bodies and worlds are the scene format's fields (``docs/scene-format.md``,
``softbody.params()``); a bad value raises ``ValueError`` naming it, an unknown keyword
``TypeError``.
"""

from collections.abc import Sequence
from os import PathLike
from typing import Any, Literal, TypedDict

import numpy as np
import numpy.typing as npt

__version__: str

Point = Sequence[float] | npt.NDArray[np.floating[Any]]
Falloff = Literal["inverse_distance", "individual", "gaussian"] | dict[str, dict[str, float]]
Path = str | PathLike[str]

class Param(TypedDict):
    key: str
    label: str
    unit: str
    min: float
    max: float
    default: float
    effect: str

def params() -> list[Param]:
    """The parameter table (``softbody params``): key, label, unit, range, default, effect."""

def render(
    what: Body | World | Scene,
    path: Path | None = None,
    *,
    width: int = 512,
    height: int = 512,
    point_size: float | None = None,
) -> npt.NDArray[np.uint8] | None:
    """Draws a body, world or scene; writes a PNG to ``path`` (atomically) and returns ``None``,
    or returns the picture as an RGBA array of shape ``(height, width, 4)``."""

class Body:
    """A body of particles, 2D or 3D; alone, or in a ``World`` once added to it.

    Keyword parameters (``**params`` below), as a scene file's body fields: ``spacing``,
    ``origin``, ``masses``, ``stiffness``, ``damping``, ``air_drag``, ``deformation``
    (``"rigid"``, ``"linear"``, ``"quadratic"``), ``beta``, ``rotation`` (``"optimal"``,
    ``"average_angle"``), ``positions``, ``rest_position_tolerance``,
    ``rest_velocity_tolerance``, ``velocity``, ``collision_radius``, ``self_collision``,
    ``plasticity`` (``{"yield": …, "creep": …, "max": …}``), ``regions`` (a width in cells, or
    ``{"width": …}``), ``fracture``, and ``mode`` (``"release"``, ``"continuous"``).
    """

    @staticmethod
    def builtin(
        name: str,
        *,
        width: int | None = None,
        height: int | None = None,
        depth: int | None = None,
        radius: float | None = None,
        dimensions: int | None = None,
        **params: Any,
    ) -> Body:
        """A built-in body: ``rectangle``, ``human``, ``glass``, ``glass_hollow``; in 3D also
        ``box`` and ``sphere``."""
    @staticmethod
    def blueprint(rows: str | Sequence[str], *, depth: int | None = None, **params: Any) -> Body:
        """A body from 0/1 rows (``---`` lines part a 3D blueprint's layers)."""
    @staticmethod
    def grid(width: int, height: int, depth: int | None = None, **params: Any) -> Body:
        """A full grid of particles: a rectangle, or a box with ``depth``."""
    @staticmethod
    def from_points(points: npt.ArrayLike, **params: Any) -> Body:
        """A body of the given points, shape ``(n, 2)`` or ``(n, 3)``."""
    @staticmethod
    def from_file(path: Path, *, depth: int | None = None, **params: Any) -> Body:
        """A body from a blueprint file."""
    @staticmethod
    def from_image(
        image: Path | npt.NDArray[np.uint8],
        *,
        columns: int = 64,
        threshold: float = 0.5,
        coverage: Literal["auto", "alpha", "dark"] = "auto",
        depth: int | None = None,
        **params: Any,
    ) -> Body:
        """A body from a picture (a PNG or JPEG file, or an RGBA/RGB ``uint8`` array)."""
    @staticmethod
    def from_dict(
        spec: dict[str, Any], *, dimensions: int = 2, mode: str | None = None
    ) -> Body:
        """A body from a scene file's body object."""

    @property
    def dimensions(self) -> int: ...
    def __len__(self) -> int: ...
    @property
    def positions(self) -> npt.NDArray[np.float32]:
        """``(n, 2)`` or ``(n, 3)`` float32, a copy; assign an array of that shape to move the
        particles."""
    @positions.setter
    def positions(self, value: npt.ArrayLike) -> None: ...
    @property
    def velocities(self) -> npt.NDArray[np.float32]:
        """As ``positions``, world units/s."""
    @velocities.setter
    def velocities(self, value: npt.ArrayLike) -> None: ...
    @property
    def goals(self) -> npt.NDArray[np.float32]: ...
    @property
    def rest_offsets(self) -> npt.NDArray[np.float32]: ...
    @property
    def masses(self) -> npt.NDArray[np.float32] | None: ...
    def copy_positions_to(self, out: npt.NDArray[np.float32]) -> None:
        """Fills a C-contiguous float32 array of shape ``(n, d)``: no allocation."""
    @property
    def is_at_rest(self) -> bool: ...
    @property
    def rest_step(self) -> int | None: ...
    @property
    def steps(self) -> int: ...
    @property
    def mode(self) -> str: ...
    @mode.setter
    def mode(self, value: str) -> None: ...
    @property
    def spacing(self) -> float: ...
    @property
    def stiffness(self) -> float: ...
    @stiffness.setter
    def stiffness(self, value: float) -> None: ...
    @property
    def damping(self) -> float: ...
    @damping.setter
    def damping(self, value: float) -> None: ...
    @property
    def air_drag(self) -> float: ...
    @air_drag.setter
    def air_drag(self, value: float) -> None: ...
    @property
    def centre_of_mass(self) -> list[float]: ...
    def pick(self, point: Point, radius: float = 12.0) -> int | None:
        """The particle nearest ``point`` within ``radius``, or ``None``."""
    def drag(self, particle: int, by: Point, falloff: Falloff | None = None) -> None:
        """Drags a particle by ``by``; the others follow by ``falloff``
        (``"inverse_distance"`` by default)."""
    def pin(self, particle: int, target: Point) -> None: ...
    def unpin(self) -> None: ...
    def release(self) -> None:
        """Fits the rigid pose and fixes the goals: the body springs back as it steps."""
    def reset(self) -> None: ...
    def step(self, dt: float, n: int = 1) -> None:
        """``n`` steps of ``dt`` seconds, the GIL released."""
    def trajectory(self, dt: float, n: int, every: int = 1) -> npt.NDArray[np.float32]:
        """``n`` steps; the positions before them and after every ``every``-th, shape
        ``(1 + n // every, particles, d)``."""
    def kinetic_energy(self) -> float: ...
    def max_goal_distance(self) -> float: ...
    def copy(self) -> Body: ...
    def __copy__(self) -> Body: ...
    def __deepcopy__(self, memo: Any) -> Body: ...

class World:
    """Bodies on one clock with gravity, walls, obstacles and collisions."""

    def __init__(self, *, dimensions: int = 2, **params: Any) -> None:
        """World fields of the scene format as keywords: ``dt``, ``gravity``, ``bounds``,
        ``obstacles``, ``particle_collisions``, ``restitution``, ``friction``, ``substeps``,
        ``collision_iterations``."""
    def add(self, body: Body) -> Body:
        """Moves ``body`` into the world; the same object, now reading the world's body."""
    @property
    def bodies(self) -> list[Body]: ...
    def __len__(self) -> int: ...
    @property
    def dimensions(self) -> int: ...
    @property
    def dt(self) -> float: ...
    @property
    def steps(self) -> int: ...
    @property
    def time(self) -> float: ...
    @property
    def is_at_rest(self) -> bool: ...
    def step(self, n: int = 1) -> None:
        """``n`` steps of ``dt``, the GIL released."""
    def trajectory(self, n: int, every: int = 1) -> npt.NDArray[np.float32]:
        """``n`` steps; every body's positions before them and after every ``every``-th."""
    @property
    def obstacles(self) -> list[tuple[list[float], float]]: ...
    def all_positions(self) -> npt.NDArray[np.float32]: ...

class Scene:
    """A scene file, checked and built; ``run()`` gives ``softbody simulate``'s result."""

    @staticmethod
    def load(path: Path) -> Scene: ...
    @staticmethod
    def from_json(text: str) -> Scene: ...
    @staticmethod
    def from_dict(spec: dict[str, Any]) -> Scene: ...
    @property
    def dimensions(self) -> int: ...
    @property
    def description(self) -> str | None: ...
    @property
    def bodies(self) -> list[Body]: ...
    @property
    def world(self) -> World: ...
    def run(self, *, trace: bool = False) -> Result:
        """Runs to the scene's stop, the GIL released; each run starts from the beginning."""

class Result:
    """A run's result."""

    @property
    def steps(self) -> int: ...
    @property
    def simulated_seconds(self) -> float: ...
    @property
    def at_rest(self) -> bool: ...
    @property
    def bodies(self) -> list[BodyResult]: ...
    def to_dict(self) -> dict[str, Any]: ...
    def to_json(self) -> str: ...

class BodyResult:
    """One body's result."""

    @property
    def particles(self) -> int: ...
    @property
    def positions(self) -> npt.NDArray[np.float32]: ...
    @property
    def velocities(self) -> npt.NDArray[np.float32]: ...
    @property
    def at_rest(self) -> bool: ...
    @property
    def rest_step(self) -> int | None: ...
    @property
    def translation(self) -> list[float]: ...
    @property
    def rotation(self) -> float: ...
    @property
    def quaternion(self) -> tuple[float, float, float, float] | None: ...
    @property
    def centre_of_mass(self) -> list[float]: ...
    @property
    def plastic(self) -> list[float] | None: ...
    @property
    def pieces(self) -> list[list[int]] | None: ...
    @property
    def broken_links(self) -> int | None: ...
    @property
    def kinetic_energy(self) -> npt.NDArray[np.float64] | None: ...
    @property
    def max_goal_distance(self) -> npt.NDArray[np.float32] | None: ...
