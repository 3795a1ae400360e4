"""Parametric surfaces: fundamental forms, curvatures, areas and lengths of smooth surfaces.

A :class:`ParametricSurface` holds a map :math:`\\mathbf x(u, v)` into R³ together with its first
and second partial derivatives, each a vectorized callable ``(u, v) -> (..., 3)``, a parameter
domain and a name. Every function evaluates on arrays ``u``, ``v`` of any broadcastable shapes
and returns arrays of the broadcast shape (with a trailing axis of 3 for vectors and (2, 2) for
matrices), so a whole grid is one call.

======================================  =========================================================
:mod:`~ddglib.parametric.surfaces`      the surface object and its constructors (revolution,
                                        ruled, graph, sympy), :func:`parametric_mesh`
:mod:`~ddglib.parametric.examples`      sphere, cylinder, torus, catenoid, helicoid, Mercator
                                        and Lambert maps, :func:`make_surface`
:mod:`~ddglib.parametric.forms`         unit normal, first and second fundamental forms, shape
                                        operator, normal, principal, Gaussian and mean curvature
:mod:`~ddglib.parametric.integrals`     integrals, areas and lengths with the first form
======================================  =========================================================

Conventions
-----------
Normal
    ``unit_normal = x_u × x_v / |x_u × x_v|``. The constructors here put ``u`` around the z-axis
    and let ``v`` run *upward* along the profile, so the normal is **outward** on the sphere,
    the torus, the cylinder, the catenoid and the Mercator and Lambert maps of the sphere, and
    upward on a graph ``z = h(x, y)``.
Second fundamental form
    ``L = −x_uu · n``, ``M = −x_uv · n``, ``N = −x_vv · n`` (equivalently
    :math:`\\mathrm{II}(w, w) = \\langle d\\mathbf n(w), w \\rangle`, the sign of the USC notes),
    so a surface that bends *away* from its normal has positive normal curvature: on a sphere of
    radius r with outward normals every normal curvature is ``1/r`` and ``H = 1/r``, matching
    ``Δx = −2Hn`` and the mesh functions of ddglib. (The Inria notes write ``e = x_uu · n``, the
    opposite sign.) Principal curvatures are sorted ``κ1 ≤ κ2``; ``H = (κ1 + κ2)/2``,
    ``K = κ1 κ2``.
Short names
    ``ddglib.parametric.sphere``, ``cylinder``, ``torus``, ``helicoid`` and ``catenoid`` are
    aliases of the ``*_surface`` constructors. They are not re-exported from ``ddglib`` itself,
    where those names belong to the mesh generators of :mod:`ddglib.shapes`.

References
----------
M. P. do Carmo, *Differential Geometry of Curves and Surfaces*, 1976, chapter 3.
"""

from .examples import *  # noqa: F401,F403
from .examples import __all__ as _examples
from .examples import catenoid, cylinder, helicoid, sphere, torus  # noqa: F401
from .forms import *  # noqa: F401,F403
from .forms import __all__ as _forms
from .integrals import *  # noqa: F401,F403
from .integrals import __all__ as _integrals
from .surfaces import *  # noqa: F401,F403
from .surfaces import __all__ as _surfaces

__all__ = [*_surfaces, *_examples, *_forms, *_integrals]
