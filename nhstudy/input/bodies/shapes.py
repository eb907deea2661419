"""Contact points of convex shapes on a plane.

Given the plane's unit normal n written in the shape's frame (n points from the plane to the side
the body is on), each function returns the vector from the shape's reference point (centre or
vertex) to the point of the surface that touches the plane: the point whose outward normal is -n.

    sphere (radius R):                 -R n
    disc, thin rim (radius R, axis e): -R w / |w|,  w = n - (n.e) e     (the rim point nearest the plane)
    ellipsoid (semi-axes a, b, c):     -S n / sqrt(n.S n),  S = diag(a^2, b^2, c^2)
    paraboloid z = x^2/(2a) + y^2/(2b) about its vertex, opening along +z of its frame (a, b: the
    radii of curvature at the vertex): (-a n1/n3, -b n2/n3, (a n1^2 + b n2^2)/(2 n3^2)), for n3 > 0

Each follows from the convexity condition "outward normal = -n" on the implicit surface; they are
checked against a brute-force minimisation of the height over the surface in tests/input/test_bodies.py.
"""
from __future__ import annotations

import sympy as sp

__all__ = ["contact_offset", "SHAPE_FORMULAS"]


def _sphere(n, size, axis, root):
    (R,) = size
    return tuple(-R * c for c in n)


def _disc(n, size, axis, root):
    (R,) = size
    ne = sum(a * b for a, b in zip(n, axis))
    w = [c - ne * e for c, e in zip(n, axis)]
    norm = root(sum(c ** 2 for c in w))
    return tuple(-R * c / norm for c in w)


def _ellipsoid(n, size, axis, root):
    a, b, c = size
    s = (a ** 2 * n[0], b ** 2 * n[1], c ** 2 * n[2])
    norm = root(sum(x * y for x, y in zip(n, s)))
    return tuple(-x / norm for x in s)


def _paraboloid(n, size, axis, root):
    a, b = size
    n1, n2, n3 = n
    return (-a * n1 / n3, -b * n2 / n3, (a * n1 ** 2 + b * n2 ** 2) / (2 * n3 ** 2))


SHAPE_FORMULAS = {"sphere": _sphere, "disc": _disc, "ellipsoid": _ellipsoid, "paraboloid": _paraboloid}


def contact_offset(kind: str, n, size, axis=None, root=sp.sqrt) -> tuple:
    """The vector (3 components in the shape's frame) from the shape's point to the contact point.
    ``root`` takes the square root of a positive expression (the caller may simplify it)."""
    return SHAPE_FORMULAS[kind](tuple(n), tuple(size), None if axis is None else tuple(axis), root)
