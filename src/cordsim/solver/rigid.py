"""Rigid analytic surfaces and rigid bodies (the support, the indenter and the pellets).

A *surface* is an analytic solid described in its body's frame (origin at the body's reference
point; bodies translate, they do not rotate): :class:`Plane` (the rigid support, a half-space) and
:class:`FlatCylinder` (a flat-ended cylinder whose two circular edges carry a fillet of radius
``r_f``: the 5 mm indenter and pellets I-III). Each surface answers, for any point, the signed
distance to its boundary (negative inside the solid), the outward unit normal and the closest
boundary point. The per-point query is one ``@njit`` function, :func:`signed_distance`, that the
contact kernel calls with the surface's ``kind`` code and ``geometry`` array; a new surface adds
one branch there and one class here.

The flat cylinder is a solid of revolution, so its signed distance is the exact signed distance of
its half-profile in the (radial distance rho, axial coordinate s) plane: the rectangle
``0 <= rho <= R, 0 <= s <= L`` with its outer corners rounded by ``r_f`` (a rounded box, exact on
the face, the fillet and the side, inside and outside).

A *body* carries a surface's frame: :class:`PrescribedBody` moves on a given displacement history
(the indenter at constant velocity), :class:`FreeBody` integrates Newton's law for one rigid
translation (the 7 g pellet) with the same leapfrog as the mesh, and :class:`MountedBody` is a
surface on a massless spring and dashpot in parallel (a compliant support). Contact pairs add
their reaction to ``body.pending_force`` during a cycle; ``advance(dt)`` consumes it, stores it
in ``body.force`` and moves the body from t_n to t_{n+1}, so ``velocity`` is the half-step
velocity v_{n+1/2}, the same convention as the mesh nodes.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numba import njit

#: surface kind codes used by :func:`signed_distance`
PLANE = 0
FLAT_CYLINDER = 1


def _unit(vector, key: str) -> np.ndarray:
    v = np.asarray(vector, dtype=np.float64)
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise ValueError(f"{key} must be a finite 3-vector, got {vector!r}")
    norm = float(np.linalg.norm(v))
    if norm == 0.0:
        raise ValueError(f"{key} must be non-zero, got {vector!r}")
    return v / norm


def _vector3(vector, key: str) -> np.ndarray:
    v = np.array(vector, dtype=np.float64)
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise ValueError(f"{key} must be a finite 3-vector, got {vector!r}")
    return v


def _positive(value: float, key: str) -> float:
    v = float(value)
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"{key} = {value!r} is out of range: allowed (0, inf) in SI units")
    return v


class _Surface:
    """What every surface has: a ``kind`` code, a ``geometry`` array and the vectorised query."""

    kind: int
    geometry: np.ndarray

    def query(self, points):
        """Signed distance (n,), outward normal (n, 3), closest point (n, 3) of (n, 3) points in
        the body frame."""
        return query(self.kind, self.geometry, points)


class Plane(_Surface):
    """Rigid half-space ``(x - point) . normal <= 0``; ``normal`` points out of the solid.

    ``point`` is relative to the owning body's position (for a fixed support, use a body at the
    support's location and ``point = 0``).
    """

    kind = PLANE

    def __init__(self, normal, point=(0.0, 0.0, 0.0)):
        n = _unit(normal, "normal")
        p = _vector3(point, "point")
        self.geometry = np.concatenate([p, n])


class FlatCylinder(_Surface):
    """Rigid flat-ended cylinder, ``radius`` and ``length``, both edges filleted by ``fillet``.

    The contact face is centred on the body's reference point; ``axis`` points from the face into
    the cylinder (for an indenter or pellet coming down from +y onto the cord: ``axis = +y``).
    """

    kind = FLAT_CYLINDER

    def __init__(self, radius: float, length: float, fillet: float, axis=(0.0, 1.0, 0.0)):
        a = _unit(axis, "axis")
        r = _positive(radius, "radius")
        h = _positive(length, "length")
        rf = float(fillet)
        limit = min(r, 0.5 * h)
        if not (math.isfinite(rf) and 0.0 <= rf < limit):
            raise ValueError(
                f"fillet = {fillet!r} is out of range: allowed [0, min(radius, length/2)) "
                f"= [0, {limit!r}) m"
            )
        self.radius, self.length, self.fillet = r, h, rf
        self.geometry = np.array([a[0], a[1], a[2], r, h, rf])

    @classmethod
    def from_face_area(cls, area: float, length: float, fillet: float, axis=(0.0, 1.0, 0.0)):
        """Cylinder whose face has ``area`` (m^2): radius sqrt(area / pi); the paper gives areas."""
        return cls(math.sqrt(_positive(area, "area") / math.pi), length, fillet, axis)

    @property
    def face_area(self) -> float:
        """Projected area of the face, pi R^2 (m^2), fillet included (what the paper quotes)."""
        return math.pi * self.radius**2


@njit(cache=True)
def _plane(g, x, y, z):
    nx, ny, nz = g[3], g[4], g[5]
    d = (x - g[0]) * nx + (y - g[1]) * ny + (z - g[2]) * nz
    return d, nx, ny, nz


@njit(cache=True)
def _flat_cylinder(g, x, y, z):
    ax, ay, az, radius, length, rf = g[0], g[1], g[2], g[3], g[4], g[5]
    s = x * ax + y * ay + z * az  # axial coordinate from the face
    px, py, pz = x - s * ax, y - s * ay, z - s * az  # radial vector
    rho = math.sqrt(px * px + py * py + pz * pz)
    if rho > 0.0:
        ex, ey, ez = px / rho, py / rho, pz / rho
    else:  # on the axis: any radial direction; pick one perpendicular to the axis, fixed
        if abs(ax) < 0.9:
            ex, ey, ez = 0.0, az, -ay
        else:
            ex, ey, ez = -az, 0.0, ax
        norm = math.sqrt(ex * ex + ey * ey + ez * ez)
        ex, ey, ez = ex / norm, ey / norm, ez / norm
    # rounded box in (rho, s'): s' = s - L/2, half-extents (R, L/2), corner radius rf
    qr = rho - (radius - rf)
    qs = abs(s - 0.5 * length) - (0.5 * length - rf)
    sign_s = 1.0 if s >= 0.5 * length else -1.0
    if qr > 0.0 or qs > 0.0:  # outside the inner box: nearest feature is a side, a face or a fillet
        cr = max(qr, 0.0)
        cs = max(qs, 0.0)
        dist = math.sqrt(cr * cr + cs * cs)
        nr, ns = cr / dist, cs / dist
        d = dist - rf
    elif qr > qs:  # inside the inner box, closer to the side
        nr, ns = 1.0, 0.0
        d = qr - rf
    else:  # inside the inner box, closer to a face
        nr, ns = 0.0, 1.0
        d = qs - rf
    ns *= sign_s
    return d, nr * ex + ns * ax, nr * ey + ns * ay, nr * ez + ns * az


@njit(cache=True)
def signed_distance(kind, g, x, y, z):
    """(distance, nx, ny, nz) of body-frame point (x, y, z) to surface ``kind``, geometry ``g``."""
    if kind == PLANE:
        return _plane(g, x, y, z)
    return _flat_cylinder(g, x, y, z)


@njit(cache=True)
def _query(kind, g, points, d, normal, closest):
    for i in range(points.shape[0]):
        di, nx, ny, nz = signed_distance(kind, g, points[i, 0], points[i, 1], points[i, 2])
        d[i] = di
        normal[i, 0], normal[i, 1], normal[i, 2] = nx, ny, nz
        closest[i, 0] = points[i, 0] - di * nx
        closest[i, 1] = points[i, 1] - di * ny
        closest[i, 2] = points[i, 2] - di * nz


def query(kind: int, geometry: np.ndarray, points) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Vectorised :func:`signed_distance` plus closest points ``x - d n`` for (n, 3) points."""
    p = np.ascontiguousarray(np.atleast_2d(points), dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"points must have shape (n, 3), got {np.shape(points)}")
    d = np.empty(p.shape[0])
    normal = np.empty_like(p)
    closest = np.empty_like(p)
    _query(kind, geometry, p, d, normal, closest)
    return d, normal, closest


class _Body:
    """State shared by both body kinds: position, half-step velocity, time and force bookkeeping."""

    def __init__(self, surface, position):
        if not isinstance(surface, _Surface):
            raise TypeError(f"surface must be a Plane or a FlatCylinder, got "
                            f"{type(surface).__name__}")
        self.surface = surface
        self.position = _vector3(position, "position")
        self.velocity = np.zeros(3)
        self.time = 0.0
        self.pending_force = np.zeros(3)  # reactions added by contact pairs this cycle
        self.force = np.zeros(3)  # total contact force of the last completed cycle, N


class PrescribedBody(_Body):
    """Rigid body on a prescribed path: ``position(t) = position0 + displacement(t)``.

    ``displacement`` maps time (s) to a 3-vector (m). ``velocity`` after ``advance`` is the mean
    velocity over the step, (x_{n+1} - x_n)/dt, as the leapfrog needs. ``external_work`` is the work
    the prescribed motion has done on the model up to t_n (the time of the last contact forces):
    the trapezoidal sum of -(F_{n-1} + F_n)/2 . (x_n - x_{n-1}), consistent with the energies the
    solver evaluates at t_n.
    """

    def __init__(self, surface, position0, displacement: Callable[[float], object]):
        super().__init__(surface, position0)
        self.position0 = self.position.copy()
        self.displacement = displacement
        self.position = self.position0 + _vector3(displacement(0.0), "displacement(0)")
        self.external_work = 0.0
        self._dt_prev = 0.0

    @classmethod
    def constant_velocity(cls, surface, position0, velocity):
        """Body moving at a constant ``velocity`` (m/s) from ``position0`` (m): the indenter."""
        v = _vector3(velocity, "velocity")
        body = cls(surface, position0, lambda t: v * t)
        body.velocity = v.copy()
        return body

    def advance(self, dt: float) -> None:
        """Move to t + dt on the prescribed path; record this cycle's contact force and work."""
        self.external_work -= 0.5 * self._dt_prev * float((self.force + self.pending_force)
                                                          @ self.velocity)
        new = self.position0 + _vector3(self.displacement(self.time + dt), "displacement(t)")
        self.velocity = (new - self.position) / dt
        self._dt_prev = dt
        self.position = new
        self.time += dt
        self.force = self.pending_force
        self.pending_force = np.zeros(3)


class FreeBody(_Body):
    """Free rigid body in translation (the pellet): mass, initial velocity, optional gravity.

    ``free`` selects the translational degrees of freedom that move (default all three; the pellet
    guided along y uses ``(False, True, False)``). Rotation is left out: the pellet's face meets a
    cord symmetric about the impact line, so the contact moment about the pellet's centre is zero
    by symmetry (and a quarter model cannot represent it anyway). For a quarter model give a quarter
    of the mass. ``velocity`` is the half-step velocity. As for the mesh nodes (the engine's
    cycle), the initial velocity is v(0), the first kick is half a step and later kicks span
    dt_n = (dt_{n-1/2} + dt_{n+1/2}) / 2, so the body's impulse equals the nodes' to round-off.
    """

    def __init__(self, surface, position, mass: float, velocity=(0.0, 0.0, 0.0),
                 gravity=(0.0, 0.0, 0.0), free=(True, True, True)):
        super().__init__(surface, position)
        self.mass = _positive(mass, "mass")
        mask = np.asarray(free, dtype=bool)
        if mask.shape != (3,):
            raise ValueError(f"free must be three booleans, got {free!r}")
        self.free = mask.astype(np.float64)
        self.velocity = _vector3(velocity, "velocity") * self.free
        self.gravity = _vector3(gravity, "gravity")
        self._dt_prev = None

    @property
    def kinetic_energy(self) -> float:
        """1/2 M |v_{n+1/2}|^2, J."""
        return 0.5 * self.mass * float(self.velocity @ self.velocity)

    def advance(self, dt: float) -> None:
        """Leapfrog step: v += dt_n (F_contact + M g) / M on the free DOFs, then x += dt v."""
        dt_kick = 0.5 * dt if self._dt_prev is None else 0.5 * (self._dt_prev + dt)
        self._dt_prev = dt
        accel = (self.pending_force / self.mass + self.gravity) * self.free
        self.velocity = self.velocity + dt_kick * accel
        self.position = self.position + dt * self.velocity
        self.time += dt
        self.force = self.pending_force
        self.pending_force = np.zeros(3)


class MountedBody(_Body):
    """A surface on a massless Kelvin-Voigt mount along ``axis``: the contact force F (its
    component along the axis) is balanced by the mount, F = k u + c du/dt, with stiffness
    ``stiffness`` k (N/m) and relaxation time ``relaxation`` c / k (s). Its displacement u
    relaxes towards F / k with time constant c / k, so a load held for long compresses it by
    F / k and one taken off leaves it on the way back: the mount stores and returns energy
    with a delay and dissipates some (the support of a specimen on a soft holder).

    Each step is backward Euler, u_(n+1) = (u_n + dt F / c) / (1 + dt / tau), stable for any
    step (first order: the relaxation is resolved when dt << tau). ``velocity`` is the mean
    velocity over the step, as the leapfrog needs; ``dissipated`` the dashpot's work, J."""

    def __init__(self, surface, position0, stiffness: float, relaxation: float,
                 axis=(0.0, 1.0, 0.0)):
        super().__init__(surface, position0)
        self.position0 = self.position.copy()
        self.stiffness = _positive(stiffness, "stiffness")
        self.relaxation = _positive(relaxation, "relaxation")
        self.axis = _unit(axis, "axis")
        self.displacement = 0.0  # u along the axis, m
        self.dissipated = 0.0

    @property
    def spring_energy(self) -> float:
        """1/2 k u^2, J."""
        return 0.5 * self.stiffness * self.displacement ** 2

    def advance(self, dt: float) -> None:
        """Move the mount to t + dt under this cycle's contact force; record the force."""
        load = float(self.pending_force @ self.axis)
        damping = self.stiffness * self.relaxation
        u_new = (self.displacement + dt * load / damping) / (1.0 + dt / self.relaxation)
        rate = (u_new - self.displacement) / dt
        self.dissipated += damping * rate * rate * dt
        self.displacement = u_new
        new = self.position0 + u_new * self.axis
        self.velocity = (new - self.position) / dt
        self.position = new
        self.time += dt
        self.force = self.pending_force
        self.pending_force = np.zeros(3)
