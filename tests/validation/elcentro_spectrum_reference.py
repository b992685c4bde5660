#!/usr/bin/env python3
"""Elastic response spectrum of a ground-acceleration record, written
independently of quakerail: the exact recurrence for an excitation linear
between samples (Nigam & Jennings, "Calculation of response spectra from
strong-motion earthquake records", BSSA 59(2), 1969, eqs. 8-10), vectorised as
a linear filter. Its coefficients are checked against the matrix exponential
of the oscillator's augmented state matrix (Van Loan) before use.

Usage: elcentro_spectrum_reference.py RECORD PERIOD... --damping Z...
Reads a single-column record in g (header "#N points at equal spacing of DT
sec", N values honoured), prints one line per (damping, period):
  zeta period D[m] A[g] substep[s]
with A = omega^2 D and the peak of |u| sought every substep <= period/2000.
"""
import re
import sys

import numpy as np
from scipy import linalg, signal

G = 9.80665  # standard gravity, m/s^2


def read_record(path):
    count, step, values = None, None, []
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                m = re.search(r"(\d+)\s+points at equal spacing of\s+([0-9.]+)", line)
                if m:
                    count, step = int(m.group(1)), float(m.group(2))
                continue
            values.extend(float(v) for v in line.split())
    if count is None:
        sys.exit("no '<N> points at equal spacing of <dt>' header in " + path)
    return np.array(values[:count]) * G, step


def nigam_jennings(w, z, h):
    """[x, v]_{k+1} = A [x, v]_k + B [a_k, a_{k+1}] for x'' + 2 z w x' + w^2 x = -a."""
    wd = w * np.sqrt(1 - z * z)
    e, s, c = np.exp(-z * w * h), np.sin(wd * h), np.cos(wd * h)
    r = z / np.sqrt(1 - z * z)
    A = np.array([[e * (r * s + c), e * s / wd],
                  [-w / np.sqrt(1 - z * z) * e * s, e * (c - r * s)]])
    t1 = (2 * z * z - 1) / (w * w * h)
    t2 = 2 * z / (w ** 3 * h)
    b11 = e * ((t1 + z / w) * s / wd + (t2 + 1 / w ** 2) * c) - t2
    b12 = -e * (t1 * s / wd + t2 * c) - 1 / w ** 2 + t2
    b21 = (e * ((t1 + z / w) * (c - r * s) - (t2 + 1 / w ** 2) * (wd * s + z * w * c))
           + 1 / (w * w * h))
    b22 = -e * (t1 * (c - r * s) - t2 * (wd * s + z * w * c)) - 1 / (w * w * h)
    return A, np.array([[b11, b12], [b21, b22]])


def check_against_expm(w, z, h):
    # State [x, v, a, a'] with a linear in time: exp(M h) gives the exact step.
    M = np.zeros((4, 4))
    M[0, 1] = 1
    M[1, 0], M[1, 1], M[1, 2] = -w * w, -2 * z * w, -1
    M[2, 3] = 1
    E = linalg.expm(M * h)
    # a_k = a, a_{k+1} = a + h a'  ->  a' = (a_{k+1} - a_k)/h
    A_ref = E[:2, :2]
    B_ref = np.column_stack([E[:2, 2] - E[:2, 3] / h, E[:2, 3] / h])
    A, B = nigam_jennings(w, z, h)
    scale = max(np.abs(A_ref).max(), 1.0)
    if not (np.allclose(A, A_ref, rtol=1e-9, atol=1e-12 * scale)
            and np.allclose(B, B_ref, rtol=1e-7, atol=1e-12 * np.abs(B_ref).max())):
        sys.exit("Nigam-Jennings coefficients disagree with expm at w=%g z=%g h=%g" % (w, z, h))


def peak_response(acc, step, period, zeta):
    w = 2 * np.pi / period
    n = int(np.ceil(step / (period / 2000.0)))
    h = step / n
    check_against_expm(w, zeta, h)
    # The record refined linearly (exact: the input is linear between samples).
    t = np.arange(len(acc) - 1)[:, None] + np.arange(n)[None, :] / n
    fine = np.append(np.interp(t.ravel(), np.arange(len(acc)), acc), acc[-1])
    A, B = nigam_jennings(w, zeta, h)
    # x_{k+1} = A x_k + B0 p_k + B1 p_{k+1}: a strictly proper 2-input filter,
    # whose output k is x_k (x_0 = 0 at rest).
    x = np.zeros(len(fine))
    for j, p in enumerate((fine[:-1], fine[1:])):
        num, den = signal.ss2tf(A, B, np.array([[1.0, 0.0]]), np.zeros((1, 2)), input=j)
        x += signal.lfilter(num[0], den, np.append(p, 0.0))
    D = np.abs(x).max()
    return D, w * w * D / G, h


def main(argv):
    if "--damping" not in argv:
        sys.exit(__doc__)
    i = argv.index("--damping")
    path, periods, dampings = argv[1], [float(v) for v in argv[2:i]], [float(v) for v in argv[i + 1:]]
    acc, step = read_record(path)
    for z in dampings:
        for T in periods:
            D, A, h = peak_response(acc, step, T, z)
            print("%.3f %.4f %.10e %.10e %.6e" % (z, T, D, A, h))


if __name__ == "__main__":
    main(sys.argv)
