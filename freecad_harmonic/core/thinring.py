"""Thin-ring shapes of a flexspline pushed out by rollers or discs.

Linear theory of the inextensible thin ring (Timoshenko, *Strength of Materials*
part I, art. 81-83; Timoshenko & Gere, *Theory of Elastic Stability*, art. 7.4; for
wave generators Ivanov, *Volnovye zubchatye peredachi*, 1981, ch. 2): the radial
displacement w(theta) of the neutral layer obeys

    (w'' + w) / R^2 = -M(theta) / (E I),    integral of w over a turn = 0

(the second: the neutral layer keeps its length). Two equal outward point loads P at
theta = 0 and pi give M = P R (1/pi - sin theta / 2) on 0 <= theta <= pi, and the even,
pi-periodic solution

    g(x) = C [1/pi + x cos x / 4 - (pi/8) cos x - sin x / 4],   0 <= x <= pi,
    g'(x) = C (pi/8 - x/4) sin x,   C = -P R^3 / (E I)

(the same g as the Fourier series of the inextensible ring, whose cos(n x) term, n
even, is q_n R^4 / (E I (n^2 - 1)^2) with q_n = 2 P / (pi R): g = -(2 / pi) sum over
even n >= 2 of cos(n x) / (n^2 - 1)^2 for C = 1; a test compares the two). Every shape here is a sum of such load pairs, scaled so that the
shape is 1 on the major axis (theta = 0):

- two rollers on the major axis:           f = g(theta)
- four rollers at +-beta from the major axis:  f ~ g(theta - beta) + g(theta + beta)
- a disc generator, the ring lying on the disc over the arc |theta| < beta: the disc
  presses with an even pressure p over the arc and with point loads P = p R cot(beta)
  at its ends. With that P the ring's normal force in the arc is p R at every
  angle, so the shear and the bending moment there are constant: the ring follows
  a circle (the disc) over the arc and is free outside it (half-ring balance:
  2 N = 2 p R (1 - cos beta) + 2 P sin beta = 2 p R). The pressure part is the
  integral of g over the arc, with g's antiderivative
  G(x) = C [x/pi + x sin x / 4 + cos x / 2 - (pi/8) sin x] (pi-periodic after
  G(0) is taken off, because g has mean 0):
      f ~ cot(beta) [g(theta - beta) + g(theta + beta)] + G(theta + beta) - G(theta - beta)

Shapes are returned as (f, f', f'') with f(0) = 1 (C cancels).
"""
import numpy as np

#: the wave generators shaped by this module
KINDS = ("two_rollers", "four_rollers", "disc")
#: those of them placed by a contact angle beta
ANGLED = ("four_rollers", "disc")


def _fold(x):
    return np.mod(np.asarray(x, dtype=float), np.pi)


def pair(x):
    """(g, g', g'') of two opposite outward point loads at 0 and pi, with C = 1."""
    x = _fold(x)
    s, c = np.sin(x), np.cos(x)
    g = 1 / np.pi + x * c / 4 - (np.pi / 8) * c - s / 4
    g1 = (np.pi / 8 - x / 4) * s
    g2 = -s / 4 + (np.pi / 8 - x / 4) * c
    return g, g1, g2


def pair_integral(x):
    """The antiderivative of g (C = 1) that vanishes at 0; pi-periodic (g has mean 0)."""
    x = _fold(x)
    return x / np.pi + x * np.sin(x) / 4 + np.cos(x) / 2 - (np.pi / 8) * np.sin(x) - 0.5


def _raw(kind, beta, theta):
    if kind == "two_rollers":
        return pair(theta)
    lo, hi = pair(theta - beta), pair(theta + beta)
    if kind == "four_rollers":
        return tuple(a + b for a, b in zip(lo, hi))
    cot = 1.0 / np.tan(beta)
    w = cot * (lo[0] + hi[0]) + pair_integral(theta + beta) - pair_integral(theta - beta)
    w1 = cot * (lo[1] + hi[1]) + hi[0] - lo[0]
    w2 = cot * (lo[2] + hi[2]) + hi[1] - lo[1]
    return w, w1, w2


def shape(kind, beta, theta):
    """(f, f', f'') at theta (rad from the major axis) of a roller or disc wave
    generator, beta its contact angle (rad, four rollers and disc); f(0) = 1."""
    scale = _raw(kind, beta, 0.0)[0]
    return tuple(v / scale for v in _raw(kind, beta, theta))

