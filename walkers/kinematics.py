"""Map the reduced coordinates q = (hip x, hip y, x5, x8, x11, x14) to the paper's 14
coordinates x1..x14 and their rates, and measure the joint-constraint residuals.

All functions take arrays whose last axis is the coordinate axis, so they work on one
state or a whole trajectory at once.
"""

from __future__ import annotations

import numpy as np

from .params import Body


def coordinates(q, body: Body):
    """x1..x14 (last axis 14) from q (last axis 6)."""
    q = np.asarray(q, dtype=float)
    X, Y, tR, tL, sR, sL = np.moveaxis(q, -1, 0)
    h1, h2, l1 = body.l1 / 2, body.l2 / 2, body.l1
    out = np.empty(q.shape[:-1] + (14,))
    out[..., 0], out[..., 1] = X, Y
    for thigh, shank, a, b in ((tR, sR, 2, 8), (tL, sL, 5, 11)):
        out[..., a] = X + h1 * np.cos(thigh)
        out[..., a + 1] = Y - h1 * np.sin(thigh)
        out[..., a + 2] = thigh
        out[..., b] = X + l1 * np.cos(thigh) + h2 * np.cos(shank)
        out[..., b + 1] = Y - l1 * np.sin(thigh) - h2 * np.sin(shank)
        out[..., b + 2] = shank
    return out


def rates(q, qd, body: Body):
    """x1'..x14' from q and q'."""
    q, qd = np.asarray(q, dtype=float), np.asarray(qd, dtype=float)
    _, _, tR, tL, sR, sL = np.moveaxis(q, -1, 0)
    Xd, Yd, tRd, tLd, sRd, sLd = np.moveaxis(qd, -1, 0)
    h1, h2, l1 = body.l1 / 2, body.l2 / 2, body.l1
    out = np.empty(q.shape[:-1] + (14,))
    out[..., 0], out[..., 1] = Xd, Yd
    for t, s, td, sd, a, b in ((tR, sR, tRd, sRd, 2, 8), (tL, sL, tLd, sLd, 5, 11)):
        out[..., a] = Xd - h1 * np.sin(t) * td
        out[..., a + 1] = Yd - h1 * np.cos(t) * td
        out[..., a + 2] = td
        out[..., b] = Xd - l1 * np.sin(t) * td - h2 * np.sin(s) * sd
        out[..., b + 1] = Yd - l1 * np.cos(t) * td - h2 * np.cos(s) * sd
        out[..., b + 2] = sd
    return out


def accelerations(q, qd, qdd, body: Body):
    """x1''..x14'' from q, q', q''."""
    q, qd, qdd = (np.asarray(a, dtype=float) for a in (q, qd, qdd))
    _, _, tR, tL, sR, sL = np.moveaxis(q, -1, 0)
    _, _, tRd, tLd, sRd, sLd = np.moveaxis(qd, -1, 0)
    Xdd, Ydd, tRdd, tLdd, sRdd, sLdd = np.moveaxis(qdd, -1, 0)
    h1, h2, l1 = body.l1 / 2, body.l2 / 2, body.l1
    out = np.empty(q.shape[:-1] + (14,))
    out[..., 0], out[..., 1] = Xdd, Ydd
    for t, s, td, sd, tdd, sdd, a, b in ((tR, sR, tRd, sRd, tRdd, sRdd, 2, 8),
                                         (tL, sL, tLd, sLd, tLdd, sLdd, 5, 11)):
        ct, st, cs, ss = np.cos(t), np.sin(t), np.cos(s), np.sin(s)
        out[..., a] = Xdd - h1 * (st * tdd + ct * td**2)
        out[..., a + 1] = Ydd - h1 * (ct * tdd - st * td**2)
        out[..., a + 2] = tdd
        out[..., b] = Xdd - l1 * (st * tdd + ct * td**2) - h2 * (ss * sdd + cs * sd**2)
        out[..., b + 1] = Ydd - l1 * (ct * tdd - st * td**2) - h2 * (cs * sdd - ss * sd**2)
        out[..., b + 2] = sdd
    return out


def constraint_residual(x, body: Body):
    """The 8 joint-constraint residuals g(x) of the paper's 14-coordinate form (docs/model.md, Body) (m), last axis 8."""
    x = np.asarray(x, dtype=float)
    c = [x[..., i] for i in range(14)]
    h1, h2 = body.l1 / 2, body.l2 / 2
    x1, x2, x3, x4, x5, x6, x7, x8, x9, x10, x11, x12, x13, x14 = c
    return np.stack([
        x1 - (x3 - h1 * np.cos(x5)),
        x2 - (x4 + h1 * np.sin(x5)),
        x1 - (x6 - h1 * np.cos(x8)),
        x2 - (x7 + h1 * np.sin(x8)),
        x3 + h1 * np.cos(x5) - (x9 - h2 * np.cos(x11)),
        x4 - h1 * np.sin(x5) - (x10 + h2 * np.sin(x11)),
        x6 + h1 * np.cos(x8) - (x12 - h2 * np.cos(x14)),
        x7 - h1 * np.sin(x8) - (x13 + h2 * np.sin(x14)),
    ], axis=-1)


def joints(q, body: Body):
    """Joint positions (..., 5, 2) from q: hip, right knee, right ankle, left knee, left ankle."""
    q = np.asarray(q, dtype=float)
    X, Y, tR, tL, sR, sL = np.moveaxis(q, -1, 0)
    out = np.empty(q.shape[:-1] + (5, 2))
    out[..., 0, 0], out[..., 0, 1] = X, Y
    for k, (t, s) in enumerate(((tR, sR), (tL, sL))):
        knee_x, knee_y = X + body.l1 * np.cos(t), Y - body.l1 * np.sin(t)
        out[..., 1 + 2 * k, 0], out[..., 1 + 2 * k, 1] = knee_x, knee_y
        out[..., 2 + 2 * k, 0] = knee_x + body.l2 * np.cos(s)
        out[..., 2 + 2 * k, 1] = knee_y - body.l2 * np.sin(s)
    return out


def ankles(q, body: Body):
    """Ankle positions (..., 2 feet, 2) from q: [right (x, y), left (x, y)]."""
    return joints(q, body)[..., [2, 4], :]
