"""The mass elements of a body-form system: what the derivation needs of each rigid body and particle.

Each element is written in the frames that keep its expressions smallest (nhstudy.input.bodies.generate
picks them among the body's frame and its ancestors):

    velocity        v, the velocity of the mass centre in N, components in ``velocity_frame``
    velocity_rate   the angular velocity of ``velocity_frame`` in N, in the same components
    angular_velocity  w, the body's angular velocity in N, components in ``rotation_frame``
    rotation_rate   the angular velocity of ``rotation_frame`` in N, in its components
    inertia         the central inertia in ``rotation_frame`` (constant there: the body frame, or a
                    frame it turns in about an axis of symmetry of its inertia)

T = m/2 v.v + 1/2 w.I.w. The derivation (nhstudy.derive.kane) forms the generalized inertia forces
from the partial velocities dv/d dot(q), dw/d dot(q) and the rates of momentum
m (dv/dt + velocity_rate x v) and I dw/dt + rotation_rate x I w (d/dt of components in a frame
that turns, plus that frame's turning).
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import sympy as sp

__all__ = ["MassElement"]


@dataclass(frozen=True)
class MassElement:
    name: str
    kind: str                      # "rigid_body" | "particle"
    mass: sp.Expr
    velocity_frame: str
    velocity: tuple                # 3 expressions, linear in dot(q)
    velocity_rate: tuple           # 3 expressions
    rotation_frame: str | None = None
    angular_velocity: tuple | None = None
    rotation_rate: tuple | None = None
    inertia: tuple | None = None   # 3 x 3 nested tuples, constant

    @property
    def kinetic(self) -> sp.Expr:
        v = self.velocity
        T = self.mass * (v[0] ** 2 + v[1] ** 2 + v[2] ** 2) / 2
        if self.inertia is not None:
            w = self.angular_velocity
            Iw = [sum(self.inertia[i][j] * w[j] for j in range(3)) for i in range(3)]
            T += sum(w[i] * Iw[i] for i in range(3)) / 2
        return T

    def substituted(self, subs: dict) -> "MassElement":
        """The same element with ``subs`` (e.g. eliminated coordinates) replaced everywhere."""
        if not subs:
            return self

        def s(v):
            return None if v is None else tuple(sp.sympify(e).xreplace(subs) for e in v)
        return replace(self, velocity=s(self.velocity), velocity_rate=s(self.velocity_rate),
                       angular_velocity=s(self.angular_velocity), rotation_rate=s(self.rotation_rate))
