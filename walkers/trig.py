"""sin and cos that the compiler can vectorise: Cody–Waite range reduction by π/2 and the
fdlibm/musl minimax polynomials on [−π/4, π/4], with the quadrant chosen by selects.

Numba's ``math.sin``/``math.cos`` are calls into libm here (no SVML): a loop over walkers
that calls them cannot be vectorised, and eight such calls were about half of one right-hand
side. ``sincos`` is straight-line arithmetic (no calls, no branches, no integer conversion),
so LLVM turns a loop of it into AVX-512 code, and inlined into scalar code it costs a few ns.

Accuracy: for |x| ≤ 1e5, within 1 ulp of libm's (correctly rounded in practice) values, ~3%
of them differ by that ulp (``tests/test_batch.py`` checks ≤ 2 ulp, and an absolute error
< 1e-21 within 1e-6 of a zero, where the reduction's error, ~7e-27·|x|, exceeds an ulp); the
reduction's product is exact while x·2/π < 2^20, beyond which the error grows like ulp(x). Angles here
are within a few radians and the sinusoid terrain's phase is < 1e4. inf and NaN give NaN.
"""

from __future__ import annotations

from numba import njit

_TWO_OVER_PI = 6.36619772367581382433e-01
# π/2 = PIO2_1 + PIO2_1T, PIO2_1 with 33 significant bits: n·PIO2_1 is exact for |n| < 2^20
_PIO2_1 = 1.57079632673412561417e+00
_PIO2_1T = 6.07710050650619224932e-11
_ROUND = 6755399441055744.0  # 1.5·2^52: (v + _ROUND) − _ROUND rounds v to an integer

_S1, _S2, _S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04
_S4, _S5, _S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10
_C1, _C2, _C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05
_C4, _C5, _C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11


@njit(cache=True, forceinline=True)
def sincos(x):
    """(sin x, cos x)."""
    fn = (x * _TWO_OVER_PI + _ROUND) - _ROUND  # nearest integer to x / (π/2)
    r = x - fn * _PIO2_1
    w = fn * _PIO2_1T
    a = r - w  # x − fn·π/2 = a + b, |a| ≤ π/4
    b = (r - a) - w
    z = a * a
    zz = z * z
    # sin(a + b), musl __sin with the tail b
    rs = _S2 + z * (_S3 + z * _S4) + z * zz * (_S5 + z * _S6)
    v = z * a
    s = a - ((z * (0.5 * b - v * rs) - b) - v * _S1)
    # cos(a + b), musl __cos
    rc = z * (_C1 + z * (_C2 + z * _C3)) + zz * zz * (_C4 + z * (_C5 + z * _C6))
    hz = 0.5 * z
    one_minus = 1.0 - hz
    c = one_minus + (((1.0 - one_minus) - hz) + (z * rc - a * b))
    # quadrant fn mod 4 as a float (no int conversion: that of NaN is undefined)
    q = fn - 4.0 * ((fn * 0.25 + _ROUND) - _ROUND)  # in {-2, -1, 0, 1, 2}
    q = q + 4.0 if q < 0.0 else q
    odd = (q == 1.0) | (q == 3.0)
    sin_x = c if odd else s
    cos_x = s if odd else c
    sin_x = -sin_x if q >= 2.0 else sin_x
    cos_x = -cos_x if (q == 1.0) | (q == 2.0) else cos_x
    return sin_x, cos_x


@njit(cache=True, forceinline=True)
def sin(x):
    """sin x (``sincos``)."""
    return sincos(x)[0]


@njit(cache=True, forceinline=True)
def cos(x):
    """cos x (``sincos``)."""
    return sincos(x)[1]
