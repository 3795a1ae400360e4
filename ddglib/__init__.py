"""ddglib: the reference library of the discrete differential geometry course kit.

Every function takes plain numpy arrays and returns plain numpy / scipy.sparse results.

Conventions (repeated in each function where they matter)
----------------------------------------------------------
Arrays
    ``V`` (n, 3) float64 vertex positions; ``F`` (m, 3) int64 0-based triangle indices; ``E`` (k, 2)
    edges; per-corner arrays are (m, 3) with column ``i`` belonging to corner ``F[:, i]`` (or to the
    edge opposite that corner, where a function says so); ``UV`` (n, 2) parameter positions. The
    vertex count always comes from ``V``, never from ``F.max()``.
Orientation
    Faces listed counter-clockwise seen from outside have outward normals
    ``(V[F1] - V[F0]) x (V[F2] - V[F0])``.
Laplacian
    ``L`` (``cotan_laplacian``) is the *integrated* operator: ``(L f)_i ≈ ∫_{cell i} Δf dA``. It is
    symmetric and negative semi-definite, like ``igl.cotmatrix``; ``L @ ones = 0``. With the mass
    matrix ``M`` (``mass_matrix``), ``M⁻¹ L`` is the pointwise Laplace-Beltrami operator and
    ``M⁻¹ L V = Δx = -2 H n``.
Curvature
    Mean curvature is signed: ``H = (κ1 + κ2) / 2 > 0`` on a sphere with outward normals
    (``H = 1/r``); principal curvatures come sorted, ``κ1 ≤ κ2``. That is the opposite order of
    the course's source notes (the "Discrete surfaces" chapter, the Inria "Curves and surfaces"
    course and USC CS599), which call the larger one κ1: their ``κ1 = H + √(H² − K)`` is ``κ2``
    here. "Integrated" quantities (angle defect, mass, integrated mean curvature) are sums over
    a vertex's cell and carry units of length^(d-2) for a quantity of dimension 1/length^d;
    "pointwise" ones are integrated ones divided by the cell area.
Boundary
    Each function says what it does at boundary vertices. The angle defect is ``2π − Σθ`` inside and
    ``π − Σθ`` (the discrete geodesic curvature) on the boundary, so its sum is ``2πχ`` exactly.
Errors
    Bad input raises :class:`DDGInputError` (a ``ValueError``) naming the argument and what was
    received (:mod:`ddglib.validation` holds every check).
Large meshes
    The public functions read as the formula they document. On meshes of more than 16k faces a
    few of them run the same formula block by block (``ddglib._fused``): the same result, several
    times faster and lighter on memory at a million faces.
"""

from .validation import DDGInputError  # noqa: F401, I001  (the order below is the course's)
from .mesh import *  # noqa: F401,F403
from .io import *  # noqa: F401,F403
from .examples import *  # noqa: F401,F403
from .shapes import *  # noqa: F401,F403
from .parametric import *  # noqa: F401,F403
from .curves import *  # noqa: F401,F403
from .operators import *  # noqa: F401,F403
from .curvature import *  # noqa: F401,F403
from .gauss_bonnet import *  # noqa: F401,F403
from .parametrization import *  # noqa: F401,F403
from .distances import *  # noqa: F401,F403
from .bezier import *  # noqa: F401,F403
from .quality import *  # noqa: F401,F403
from .smoothing import *  # noqa: F401,F403

__version__ = "0.1.0"
