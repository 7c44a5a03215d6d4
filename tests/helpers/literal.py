"""Plain matrix transcriptions of the two documents, one case at a time, with switches
for the OCR's literal readings.  The errata tests run both readings of each line.

These are written from the documents, not from the solver: ``Q1 Q2 Q3`` as printed,
``numpy.linalg`` and ``arctan2`` (ARCTRIG equals atan2 on unit pairs, which
test_gimbals shows), so they double as an independent check of the solver's
component-major kernels.
"""

from __future__ import annotations

import numpy as np


def q1(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, -s], [0, 1, 0], [s, 0, c]])


def q2(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])


def q3(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, s], [0, -s, c]])


def smnb(g: np.ndarray) -> np.ndarray:
    return q3(g[2]) @ q2(g[1]) @ q1(g[0])  # eq 1d


def unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def skew_vector(s: np.ndarray) -> np.ndarray:
    return np.array([s[2, 1], s[0, 2], s[1, 0]])  # [S32, S13, S21]


def rotation_vector(a: np.ndarray, b: np.ndarray, *, transpose: bool = True) -> np.ndarray:
    r = (a.T if transpose else a) @ b  # eqs 2a/2b/5a/5b
    return unit(skew_vector(r.T - r))  # eqs 2c-4


def frame(
    v1: np.ndarray, v2: np.ndarray, *, x_sign: float = 1.0, eq_6c_literal: bool = False
) -> np.ndarray:
    ux = x_sign * unit(v1)  # x_sign = -1: the 1972 eqs 6a/7a read with a minus sign
    uy = unit(np.cross(unit(v1), unit(v2)))
    uz = np.cross(ux, ux) if eq_6c_literal else np.cross(ux, uy)  # 1972 6c as printed: XU x XU
    return np.array([ux, uy, uz])


def extract(a1: np.ndarray, *, figure_2c: bool = False) -> np.ndarray:
    """Eqs 13-16, returned as (x, y, z)."""
    zd = unit(np.array([-a1[0, 2], 0.0, a1[0, 0]]))
    y = np.arctan2(zd[0], zd[2])
    z = np.arctan2(a1[0, 1], zd[2] * a1[0, 0] - zd[0] * a1[0, 2])
    sin_x, cos_x = zd @ a1[1], zd @ a1[2]
    if figure_2c:  # the 1972 Figure 2c swaps them
        sin_x, cos_x = cos_x, sin_x
    return np.array([np.arctan2(sin_x, cos_x), y, z])


A1_READINGS = {
    # The corrected section-4 line and the readings the OCR invites.
    "corrected": lambda d, c, a: d @ c.T @ a,
    "literal_desired_transposed": lambda d, c, a: d.T @ a,
    "literal_csm_transposed": lambda d, c, a: c.T @ a,
    "reordered_transposes": lambda d, c, a: d.T @ c @ a,
    "reordered_csm_first": lambda d, c, a: c.T @ d @ a,
    "a_first": lambda d, c, a: a @ d @ c.T,
}


def docked(
    csm: np.ndarray,
    lm: np.ndarray,
    *,
    mode: int = 1,
    eq_5b_transpose: bool = True,
    a1_reading: str = "corrected",
    refsmmat_csm: np.ndarray | None = None,
    refsmmat_lm_desired: np.ndarray | None = None,
    mode2_csm_sign: float = -1.0,
    footnote_lm_attitude: int = 1,
    theta_literal: bool = False,
) -> dict[str, np.ndarray | float]:
    """Section 4 of the 1969 note for one case; gimbals (k, 3) radians."""
    s = [smnb(g) for g in csm] + [smnb(g) for g in lm]  # SMNB1-3 CSM, SMNB4-6 LM (mode 1)
    k = len(csm)
    c, l_ = s[:k], s[k:]
    rv1_c = rotation_vector(c[0], c[1])
    rv1_l = rotation_vector(l_[0], l_[1])
    if mode == 1:
        rv2_c = rotation_vector(c[1], c[2])
        rv2_l = rotation_vector(l_[1], l_[2], transpose=eq_5b_transpose)
    else:
        rv2_c = mode2_csm_sign * unit(c[0][0])  # footnote: -SMNB1 row 1
        rv2_l = unit(l_[footnote_lm_attitude - 1][0])  # footnote: SMNB4 row 1 = LM set 1
    n = frame(rv1_c, rv2_c)
    m = frame(rv1_l, rv2_l)
    a = n.T @ m  # eq 12
    if refsmmat_csm is not None and refsmmat_lm_desired is not None:
        a = A1_READINGS[a1_reading](refsmmat_lm_desired, refsmmat_csm, a)
    r1 = c[0].T @ c[1]
    phi1 = np.arccos(np.clip((np.trace(r1) - 1) / 2, -1, 1))
    if theta_literal:  # eq 18 as printed: ARCOS[RV1 - RV2], read as the length of the difference
        with np.errstate(invalid="ignore"):
            theta = float(np.arccos(np.linalg.norm(rv1_c - rv2_c)))
    else:
        theta = float(np.arccos(np.clip(rv1_c @ rv2_c, -1, 1)))
    return {"torquing": extract(a), "phi1": float(phi1), "theta": theta}


def stars(
    present: np.ndarray,
    reference: np.ndarray,
    m_r_ds: np.ndarray,
    *,
    eq_6a_minus: bool = False,
    eq_7a_minus: bool = False,
    eq_6c_literal: bool = False,
    figure_2c: bool = False,
    reversed_projection: bool = False,
) -> np.ndarray:
    """The 1972 document for one case; returns the torquing angles (x, y, z)."""
    d = [m_r_ds @ r for r in reference]  # eq 5
    u = frame(
        present[0], present[1], x_sign=-1.0 if eq_6a_minus else 1.0, eq_6c_literal=eq_6c_literal
    )  # eq 6
    u_d = frame(d[0], d[1], x_sign=-1.0 if eq_7a_minus else 1.0)  # eq 7
    xd = u.T @ u_d if reversed_projection else u_d.T @ u  # eq 10
    return extract(xd, figure_2c=figure_2c)
