#!/usr/bin/python3
"""The polynomial coefficients of shaders/lib/trig.glsl, and the constants of its reductions.

Usage: minimax.py

Each polynomial P in s = r^2 minimises the largest relative error of the function it completes
(sin r = r + r^3 P, cos r = 1 - r^2/2 + r^4 P, atan a = a + a^3 P) over a Chebyshev grid of
r^2 in [1e-8, top^2], as a linear program (scipy's HiGHS), against mpmath at 80 bits. The
coefficients are then rounded to float, as the shader writes them, and the rounded
polynomial's error is printed in u = 2^-24 (evaluated in double: the approximation error
alone, before float arithmetic).
"""
from __future__ import annotations

import mpmath as mp
import numpy as np
from scipy.optimize import linprog

mp.mp.prec = 80
U = 2.0**-24

# name, function, how P completes it, top of the range of r, degree of P
POLYNOMIALS = (
    ("sin", mp.sin, lambda r: (mp.sin(r) - r) / r**3, np.pi / 4, 3),
    ("cos", mp.cos, lambda r: (mp.cos(r) - 1 + r**2 / 2) / r**4, np.pi / 4, 2),
    ("atan", mp.atan, lambda r: (mp.atan(r) - r) / r**3, 1.0, 8),
)


def complete(name: str, r: np.ndarray, p: np.ndarray) -> np.ndarray:
    s = r * r
    if name == "cos":
        return 1 - s / 2 + s * s * p
    return r + r * s * p


def fit(name, function, rest, top, degree, n=3000):
    s = 1e-8 + (top * top - 1e-8) * (1 - np.cos(np.linspace(0, np.pi, n))) / 2
    r = np.sqrt(s)
    target = np.array([float(rest(mp.mpf(x))) for x in r])
    exact = np.array([float(function(mp.mpf(x))) for x in r])
    # |error of f| / |f| = weight * |P(s) - target|
    weight = np.abs((r**4 if name == "cos" else r**3) / exact)
    basis = np.vander(s, degree + 1, increasing=True) * weight[:, None]
    rows = np.vstack(
        [np.hstack([basis, -np.ones((len(s), 1))]), np.hstack([-basis, -np.ones((len(s), 1))])]
    )
    bound = np.concatenate([weight * target, -weight * target])
    cost = np.zeros(degree + 2)
    cost[-1] = 1
    solution = linprog(cost, A_ub=rows, b_ub=bound, bounds=[(None, None)] * (degree + 2))
    coefficients = np.float32(solution.x[:-1])
    grid = np.linspace(0, top, 20001)[1:]
    p = np.polyval(coefficients.astype(np.float64)[::-1], grid * grid)
    exact = np.array([float(function(mp.mpf(x))) for x in grid])
    error = np.max(np.abs(complete(name, grid, p) - exact) / np.abs(exact)) / U
    return coefficients, error


def split(value, bits: int):
    """value rounded to `bits` significant bits."""
    mantissa, exponent = mp.frexp(value)
    return mp.ldexp(mp.nint(mp.ldexp(mantissa, bits)), exponent - bits)


def main() -> None:
    for name, function, rest, top, degree in POLYNOMIALS:
        coefficients, error = fit(name, function, rest, top, degree)
        text = ", ".join(str(c) for c in coefficients)
        print(f"{name}: P(s) = [{text}] (increasing powers), max relative error {error:.3f} u")
    mp.mp.prec = 200
    half_pi = mp.pi / 2
    c1 = split(half_pi, 12)
    c2 = split(half_pi - c1, 12)
    c3 = mp.mpf(float(np.float32(float(half_pi - c1 - c2))))
    print(f"pi/2 = {mp.nstr(c1, 17)} + {mp.nstr(c2, 17)} + {float(np.float32(float(c3)))!r}")
    print(f"  leaving {mp.nstr(half_pi - c1 - c2 - c3, 5)}")
    print(f"2/pi in float: {float(np.float32(float(2 / mp.pi)))!r}")
    for label, value in (("pi/2", mp.pi / 2), ("pi", mp.pi)):
        hi = np.float32(float(value))
        lo = np.float32(float(value - mp.mpf(float(hi))))
        print(f"{label} = {float(hi)!r} + {float(lo)!r} (float pair)")


if __name__ == "__main__":
    main()
