"""The 6D pose of a held connector housing from the stereo pair near the gripper (thesis §4.2.2: "stereo
reconstruction ... to recover the full 6D pose of relevant task features ... to compensate for grasp-induced
misalignments").

The housing is a box of known size (its connector type's :meth:`~tactree.cell.ConnectorType.housing`), darker than
everything round it. In each image (OpenCV) the dark pixels near where the nominal grasp puts the housing make one
region, whose outline is the housing's silhouette. The pose is the one whose box, projected through both calibrated
cameras (:mod:`tactree.stereo_rig`), best explains both outlines: a two-view, model-based PnP whose
correspondences are the silhouette itself. Each view contributes the signed distance of the model outline's samples
to the observed region's edge (from distance transforms) and that of the observed outline's samples to the model's;
a robust least-squares fit (scipy) starts from the nominal grasp. Two views fix the depth a single camera's
silhouette leaves loose.

Everything is in the tool frame (:class:`~tactree.cell.StereoSpec`); a pose is the connector frame's rotation and
origin there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tactree.errors import PerceptionError
from tactree.stereo_rig import PinholeCamera

__all__ = ["HousingPose", "DARK", "estimate_housing_pose", "rotation_vector", "rotation_angle", "box_corners"]

DARK = 22
"""The darkest colour channel's level [0–255] under which a pixel is the housing's. The simulated housings
(albedo 0.1) image at 8–16 behind 2 levels of noise, the fingers, latch plates and shadows on the board at 25 and
more."""
_MARGIN = 0.006
"""How far from the nominal grasp the housing is looked for [m]."""
_SAMPLES = 80
"""Points sampled along each outline, model and observed, per view."""
_LOSS_SCALE = 1.5
"""Residual [px] beyond which the fit treats an outline point as an outlier (soft L1)."""


@dataclass(frozen=True)
class HousingPose:
    """A housing's estimated pose in the tool frame."""

    rotation: np.ndarray
    """The connector frame's axes (columns) in the tool frame."""
    position: np.ndarray
    """The connector frame's origin in the tool frame [m]."""
    residual: float
    """RMS distance between the fitted and the observed outlines over both views [px]."""
    pixels: tuple[int, int]
    """How many housing pixels each view found."""


def rotation_vector(omega: np.ndarray) -> np.ndarray:
    """The rotation matrix of rotation vector ``omega`` [rad] (Rodrigues)."""
    angle = float(np.linalg.norm(omega))
    if angle < 1e-12:
        return np.eye(3)
    k = np.asarray(omega, dtype=float) / angle
    kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(angle) * kx + (1 - np.cos(angle)) * kx @ kx


def rotation_angle(a: np.ndarray, b: np.ndarray) -> float:
    """The angle [rad] of the rotation that takes orientation ``a`` to ``b`` (both rotation matrices)."""
    return float(np.arccos(np.clip((np.trace(a.T @ b) - 1) / 2, -1.0, 1.0)))


def box_corners(centre: np.ndarray, half: np.ndarray) -> np.ndarray:
    """The 8 corners (8, 3) of the box of ``half`` sizes about ``centre``."""
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
    return np.asarray(centre, dtype=float) + signs * np.asarray(half, dtype=float)


def _outline_samples(polygon: np.ndarray, n: int) -> np.ndarray:
    """``n`` points evenly spaced along the closed ``polygon`` (k, 2)."""
    edges = np.roll(polygon, -1, axis=0) - polygon
    lengths = np.linalg.norm(edges, axis=1)
    at = np.linspace(0.0, lengths.sum(), n, endpoint=False)
    cum = np.concatenate([[0.0], np.cumsum(lengths)])
    k = np.clip(np.searchsorted(cum, at, side="right") - 1, 0, len(polygon) - 1)
    frac = (at - cum[k]) / np.maximum(lengths[k], 1e-12)
    return polygon[k] + edges[k] * frac[:, None]


def _to_polygon(points: np.ndarray, cv2) -> np.ndarray:  # type: ignore[no-untyped-def]
    """The convex outline (k, 2) of projected points, at their own (double) precision."""
    return points[cv2.convexHull(points.astype(np.float32), returnPoints=False).ravel()]


def _depth_in_polygon(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Each point's distance to the nearest edge of the closed convex ``polygon``, positive inside it."""
    a, b = polygon, np.roll(polygon, -1, axis=0)
    ab = b - a
    rel = points[:, None, :] - a[None]
    t = np.clip(np.einsum("pkd,kd->pk", rel, ab) / np.maximum((ab**2).sum(1), 1e-12), 0.0, 1.0)
    distance = np.linalg.norm(rel - t[..., None] * ab[None], axis=2).min(axis=1)
    cross = ab[None, :, 0] * rel[..., 1] - ab[None, :, 1] * rel[..., 0]
    inside = np.all(cross >= 0, axis=1) | np.all(cross <= 0, axis=1)
    return np.where(inside, distance, -distance)


def _bilinear(field: np.ndarray, points: np.ndarray) -> np.ndarray:
    h, w = field.shape
    x = np.clip(points[:, 0], 0, w - 1.001)
    y = np.clip(points[:, 1], 0, h - 1.001)
    x0, y0 = x.astype(int), y.astype(int)
    fx, fy = x - x0, y - y0
    return (field[y0, x0] * (1 - fx) * (1 - fy) + field[y0, x0 + 1] * fx * (1 - fy)
            + field[y0 + 1, x0] * (1 - fx) * fy + field[y0 + 1, x0 + 1] * fx * fy)


@dataclass
class _View:
    camera: PinholeCamera
    depth: np.ndarray
    """Each pixel's distance to the observed region's edge, positive inside it [px]."""
    outline: np.ndarray
    """Samples of the observed outline (n, 2): its boundary pixels' centres, half a pixel inside the edge [px]."""
    pixels: int


def _observe(image: np.ndarray, camera: PinholeCamera, nominal: np.ndarray, margin: float, cv2) -> _View:  # type: ignore[no-untyped-def]
    """The housing's outline in one view: the dark region that best overlaps the nominal housing's silhouette."""
    grey = cv2.medianBlur(np.ascontiguousarray(image.max(axis=2)), 5)
    h, w = grey.shape
    expected = _to_polygon(camera.project(nominal), cv2)
    spread = _to_polygon(camera.project(box_corners(nominal.mean(axis=0), np.ptp(nominal, axis=0) / 2 + margin)), cv2)
    roi = np.zeros((h, w), np.uint8)
    cv2.fillConvexPoly(roi, np.rint(spread).astype(np.int32), 1)
    dark = ((grey < DARK) & (roi > 0)).astype(np.uint8)
    dark = cv2.morphologyEx(dark, cv2.MORPH_OPEN, np.ones((3, 3), np.uint8))
    count, labels = cv2.connectedComponents(dark)
    prior = np.zeros((h, w), np.uint8)
    cv2.fillConvexPoly(prior, np.rint(expected).astype(np.int32), 1)
    overlaps = np.bincount(labels[prior > 0].ravel(), minlength=count)
    overlaps[0] = 0
    if count < 2 or overlaps.max() == 0:
        raise PerceptionError("the stereo pair sees no housing where the grasp should hold one")
    region = (labels == int(np.argmax(overlaps))).astype(np.uint8)
    contours, _ = cv2.findContours(region, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    contour = max(contours, key=len).reshape(-1, 2).astype(float)
    # a pixel's centre lies half a pixel from the edge of its side: the edge is where the two distances meet
    depth = np.where(region > 0, cv2.distanceTransform(region, cv2.DIST_L2, 5) - 0.5,
                     0.5 - cv2.distanceTransform(1 - region, cv2.DIST_L2, 5))
    outline = contour[np.linspace(0, len(contour) - 1, _SAMPLES).astype(int)]
    return _View(camera, depth, outline, int(region.sum()))


def estimate_housing_pose(images: tuple[np.ndarray, np.ndarray], cameras: tuple[PinholeCamera, PinholeCamera],
                          housing: tuple[np.ndarray, np.ndarray], nominal: tuple[np.ndarray, np.ndarray],
                          margin: float = _MARGIN) -> HousingPose:
    """The pose of the housing (``housing``: its box's centre and half sizes in the connector frame) seen in both
    ``images``, starting from the ``nominal`` grasp (rotation, origin in the tool frame). Raises
    :class:`~tactree.errors.PerceptionError` when a view shows no housing near the nominal grasp."""
    import cv2
    from scipy.optimize import least_squares

    r0, p0 = (np.asarray(v, dtype=float) for v in nominal)
    local = box_corners(*housing)

    def corners(x: np.ndarray) -> np.ndarray:
        return (local @ (r0 @ rotation_vector(x[:3])).T) + p0 + x[3:]

    start = corners(np.zeros(6))
    views = [_observe(image, cam, start, margin, cv2) for image, cam in zip(images, cameras, strict=True)]

    def residuals(x: np.ndarray) -> np.ndarray:
        out = []
        pts = corners(x)
        for v in views:
            polygon = _to_polygon(v.camera.project(pts), cv2)
            out.append(_bilinear(v.depth, _outline_samples(polygon, _SAMPLES)))
            out.append(_depth_in_polygon(v.outline, polygon) - 0.5)
        return np.concatenate(out)

    # fitted in units that move the outlines alike at this range: 0.05 rad and 2 mm; the Jacobian's forward
    # differences step a fraction of a pixel (1 mrad, 40 µm), over which the outlines' distances are smooth enough
    scale = np.array([0.05, 0.05, 0.05, 0.002, 0.002, 0.002])
    step = 0.02

    def scaled(z: np.ndarray) -> np.ndarray:
        return residuals(z * scale)

    def jacobian(z: np.ndarray) -> np.ndarray:
        here = scaled(z)
        return np.stack([(scaled(z + step * e) - here) / step for e in np.eye(6)], axis=1)

    fit = least_squares(scaled, np.zeros(6), jac=jacobian, loss="soft_l1", f_scale=_LOSS_SCALE)
    x = fit.x * scale
    return HousingPose(r0 @ rotation_vector(x[:3]), p0 + x[3:], float(np.sqrt(np.mean(fit.fun**2))),
                       (views[0].pixels, views[1].pixels))
