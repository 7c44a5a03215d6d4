"""Generic rotation helpers: axis-angle, random rotations, angle of a rotation.

None of these appear in either document; they are the vocabulary of the
simulator, the residual check and the explorer.  Matrices are ``(..., 3, 3)``
and act on column vectors; "active" means the matrix turns a vector.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]


def skew(v: npt.ArrayLike) -> FloatArray:
    """Cross-product matrix ``[v]x`` of ``(..., 3)`` vectors: ``skew(v) @ w == cross(v, w)``."""
    v = np.asarray(v, dtype=np.float64)
    out = np.zeros((*v.shape[:-1], 3, 3))
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out


def rotation_from_vector(rotvec: npt.ArrayLike) -> FloatArray:
    """Active rotation matrix of a rotation vector (axis times angle, radians), Rodrigues.

    Parameters
    ----------
    rotvec : array_like of float, shape (..., 3)
        Rotation vectors: the unit axis times the angle in radians.

    Returns
    -------
    ndarray of float64, shape (..., 3, 3)
        The active rotation matrices (``R @ v`` turns ``v`` about the axis).

    Raises
    ------
    ValueError
        ``rotvec`` is not an array of real numbers of shape ``(..., 3)``.

    See Also
    --------
    random_rotations : Uniformly random rotations.

    Examples
    --------
    >>> import numpy as np
    >>> from solver.rotations import rotation_from_vector
    >>> print((rotation_from_vector([0.0, 0.0, np.pi / 2]) @ [1.0, 0.0, 0.0]).round(12) + 0.0)
    [0. 1. 0.]
    """
    try:
        r = np.asarray(rotvec, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(
            "Expected `rotvec` to be an array of real numbers of shape (..., 3) (axis times "
            f"angle in radians), got {type(rotvec).__name__}"
        ) from None
    if r.shape[-1:] != (3,):  # a (2,) vector failed deep inside skew() with an IndexError
        raise ValueError(
            f"Expected `rotvec` to have shape (..., 3) (axis times angle in radians), got {r.shape}"
        )
    angle = np.linalg.norm(r, axis=-1)
    small = angle < 1e-8
    safe = np.where(small, 1.0, angle)
    # Series for tiny angles keeps the identity exact instead of 0/0.
    a = np.where(small, 1.0 - angle**2 / 6.0, np.sin(angle) / safe)
    b = np.where(small, 0.5 - angle**2 / 24.0, (1.0 - np.cos(angle)) / safe**2)
    k = skew(r)
    return np.eye(3) + a[..., None, None] * k + b[..., None, None] * (k @ k)


def rotation_about(axis: npt.ArrayLike, angle: npt.ArrayLike) -> FloatArray:
    """Active rotation by ``angle`` (radians, ``(...)``) about unit ``axis`` (``(..., 3)``)."""
    u = np.asarray(axis, dtype=np.float64)
    u = u / np.linalg.norm(u, axis=-1, keepdims=True)
    return rotation_from_vector(u * np.asarray(angle, dtype=np.float64)[..., None])


def rotation_angle(m: npt.ArrayLike) -> FloatArray:
    """Angle of rotation matrices ``(..., 3, 3)`` in [0, pi], accurate near 0.

    ``acos((tr - 1) / 2)`` loses half the digits near the identity (1e-8 rad
    from rounding alone); atan2 of the skew and trace parts does not.
    """
    m = np.asarray(m, dtype=np.float64)
    sx = m[..., 2, 1] - m[..., 1, 2]
    sy = m[..., 0, 2] - m[..., 2, 0]
    sz = m[..., 1, 0] - m[..., 0, 1]
    sin2 = np.sqrt(sx * sx + sy * sy + sz * sz)  # 2 sin(angle)
    cos2 = m[..., 0, 0] + m[..., 1, 1] + m[..., 2, 2] - 1.0  # 2 cos(angle)
    return np.arctan2(sin2, cos2)


def rotation_vector(m: npt.ArrayLike) -> FloatArray:
    """Rotation vector (axis times angle) of rotation matrices ``(..., 3, 3)``, angle < pi.

    Exact inverse of :func:`rotation_from_vector` away from angle = pi.
    """
    m = np.asarray(m, dtype=np.float64)
    v = np.stack(
        [m[..., 2, 1] - m[..., 1, 2], m[..., 0, 2] - m[..., 2, 0], m[..., 1, 0] - m[..., 0, 1]], -1
    )
    angle = rotation_angle(m)
    norm = np.linalg.norm(v, axis=-1)
    scale = np.where(norm > 0.0, angle / np.where(norm > 0.0, norm, 1.0), 0.5)
    return v * scale[..., None]


def random_rotations(rng: np.random.Generator, shape: tuple[int, ...] = ()) -> FloatArray:
    """Uniformly distributed rotation matrices of shape ``(*shape, 3, 3)``.

    From normalized Gaussian quaternions (uniform on the 3-sphere).

    Parameters
    ----------
    rng : Generator
        The random numbers.
    shape : tuple of int, default ()
        The batch shape.

    Returns
    -------
    ndarray of float64, shape ``(*shape, 3, 3)``
        Rotation matrices, uniform over the rotations.

    Raises
    ------
    ValueError
        A negative size in ``shape``.

    See Also
    --------
    rotation_from_vector : A rotation of a given axis and angle.
    random_unit_vectors : Uniformly random directions.

    Examples
    --------
    >>> import numpy as np
    >>> from solver.rotations import random_rotations
    >>> m = random_rotations(np.random.default_rng(0), (4,))
    >>> print(m.shape, bool(np.allclose(m @ m.swapaxes(-1, -2), np.eye(3))))
    (4, 3, 3) True
    """
    q = rng.standard_normal((*shape, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def random_unit_vectors(rng: np.random.Generator, shape: tuple[int, ...] = ()) -> FloatArray:
    """Uniformly distributed unit vectors of shape ``(*shape, 3)``.

    Parameters
    ----------
    rng : Generator
        The random numbers.
    shape : tuple of int, default ()
        The batch shape.

    Returns
    -------
    ndarray of float64, shape ``(*shape, 3)``
        Unit vectors, uniform on the sphere.

    Raises
    ------
    ValueError
        A negative size in ``shape``.

    See Also
    --------
    random_rotations : Uniformly random rotations.

    Examples
    --------
    >>> import numpy as np
    >>> from solver.rotations import random_unit_vectors
    >>> v = random_unit_vectors(np.random.default_rng(0), (2, 5))
    >>> print(v.shape, bool(np.allclose(np.linalg.norm(v, axis=-1), 1.0)))
    (2, 5, 3) True
    """
    v = rng.standard_normal((*shape, 3))
    return v / np.linalg.norm(v, axis=-1, keepdims=True)
