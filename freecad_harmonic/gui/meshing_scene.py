"""Shaded scene of the meshing animation: the deformed flexspline (tooth ring, and for a
cup or hat its coned tube down to the diaphragm, the open end at z = b) and the wave
generator as coin face sets whose topology is built once; each frame only moves their
points (computed from the same kinematics as the envelope, core.flexspline).

Frames: the drive's (tooth ring over z = 0 .. b, a cup's diaphragm at z = b - L);
angles as the feature's WaveGeneratorAngle (clockwise from +Y)."""
import numpy as np

from ..core import coning
from ..core.fitting import evaluate
from ..core.flexspline import neutral_offset_curve, place_points, tooth_poses
from ..core.flexspline import progress as flexspline_progress
from ..core.kinematics import ROLLING, rolling_elements, wave_generator

#: points per tooth outline in the picture (the solid bodies keep the exact curve)
TOOTH_POINTS = 24
#: points round the wave generator and the cup tube
ROUND_POINTS = 240
#: axial levels of a cup's or hat's tube (diaphragm to the tooth ring)
TUBE_LEVELS = 6


def bands(n, a, b):
    """Quads (coin coordIndex with -1 ends) joining two closed rings of n points that
    start at indices a and b."""
    i = np.arange(n)
    j = (i + 1) % n
    return np.column_stack([a + i, a + j, b + j, b + i, np.full(n, -1)]).ravel()


class Geometry:
    """The points of every ring at a wave-generator angle (numpy only)."""

    def __init__(self, design, tooth_curve, race, width, wall=None, length=None):
        self.design = design
        self.width = width
        self.race = race
        tooth = evaluate(tooth_curve, np.linspace(0, 1, TOOTH_POINTS))
        self.outer = tooth
        self.inner = np.column_stack([tooth[:, 0], np.full(len(tooth), race)])
        coned = design.body_type in ("cup", "hat")
        length = length or (coning.body_length(design) if coned else width)
        # tooth ring levels: z = 0 (rear) and z = b (the open end); zeta from the diaphragm
        self.levels = [(0.0, length - width), (width, length)]
        self.tube = []
        if coned:
            zetas = np.linspace(0.0, length - width, TUBE_LEVELS)
            self.tube = [(zeta - (length - width), zeta) for zeta in zetas]
            self.wall = wall
        self._wgs = {}

    def _wg(self, zeta):
        omega = float(coning.omega_at(self.design, zeta))
        if omega not in self._wgs:
            d = coning.section_design(self.design, max(omega, 1e-9))
            self._wgs[omega] = (d, wave_generator(d))
        return self._wgs[omega]

    def flexspline(self, angle_deg):
        """(tooth ring points (4 Z_F P, 3), tube points or None): the rings outer z=0,
        inner z=0, outer z=b, inner z=b; then per tube level inner and outer."""
        d = self.design
        progress = flexspline_progress(d, angle_deg)
        rings = []
        for z, zeta in self.levels:
            ds, wg = self._wg(zeta)
            placed = tooth_poses(ds, wg, progress, True)
            for pts in (self.outer, self.inner):
                x, y = place_points(pts, placed)
                rings.append(np.column_stack([x.ravel(), y.ravel(), np.full(x.size, z)]))
        ring = np.vstack(rings)
        if not self.tube:
            return ring, None
        tube = []
        for z, zeta in self.tube:
            ds, wg = self._wg(zeta)
            for offset in (self.race, self.race + self.wall):
                c = neutral_offset_curve(wg, offset, progress, True, samples=ROUND_POINTS)
                tube.append(np.column_stack([c, np.full(len(c), z)]))
        return ring, np.vstack(tube)

    def rolling(self):
        """The wave generator is rollers or discs (drawn as cylinders), not a cam."""
        return self.design.wave_generator in ROLLING

    def wave_generator(self, angle_deg, bore):
        """A cam's rings: outer (the flexspline's bore) and the cam's bore, at z = 0 and b.
        Rollers or discs (core.kinematics.rolling_elements, turned with the wave
        generator as the bodies are): each its circle at its two ends (rollers over the
        face width, discs over one half each)."""
        d = self.design
        progress = flexspline_progress(d, angle_deg)
        ds, wg = self._wg(self.levels[1][1])
        t = np.linspace(0, 2 * np.pi, ROUND_POINTS, endpoint=False)
        out = []
        if self.rolling():
            turn = wg.z_ratio * progress
            c, s = np.cos(turn), np.sin(turn)
            for k, (x, y, r) in enumerate(rolling_elements(ds, wg)):
                cx, cy = x * c + y * s, -x * s + y * c
                ends = (0.0, self.width) if d.wave_generator != "disc" else (k * self.width / 2, (k + 1) * self.width / 2)
                for z in ends:
                    out.append(np.column_stack([cx + r * np.cos(t), cy + r * np.sin(t), np.full(len(t), z)]))
            return np.vstack(out)
        cam = neutral_offset_curve(wg, self.race, progress, True, samples=ROUND_POINTS)
        # the bore's points at the cam's polar angles: each end-ring quad radial (quads
        # skewed across the ring overlap one another and streak the end face)
        hole = cam * (bore / np.hypot(cam[:, 0], cam[:, 1]))[:, None]
        for z in (0.0, self.width):
            for c in (cam, hole):
                out.append(np.column_stack([c, np.full(len(c), z)]))
        return np.vstack(out)

    def ring_faces(self):
        n = self.design.z_flex * TOOTH_POINTS
        return np.concatenate([bands(n, 0, n), bands(n, 2 * n, 3 * n),      # the two end faces
                               bands(n, 0, 2 * n), bands(n, n, 3 * n)])     # teeth and bore

    def tube_faces(self):
        m = ROUND_POINTS
        out = [bands(m, 0, m)]                                             # the diaphragm's ring
        for k in range(len(self.tube) - 1):
            a, b = 2 * m * k, 2 * m * (k + 1)
            out += [bands(m, a, b), bands(m, a + m, b + m)]                # bore and outside
        return np.concatenate(out)

    def round_faces(self):
        """The wave generator's faces: a cam's two end rings and its bore (not its
        outside: that is the flexspline's bore, drawn by the flexspline; two polygons of
        one surface fight in the depth buffer and speckle the picture); each roller's or
        disc's side and its two end caps."""
        m = ROUND_POINTS
        if not self.rolling():
            return np.concatenate([bands(m, 0, m), bands(m, 2 * m, 3 * m), bands(m, m, 3 * m)])
        out = []
        for k in range(len(rolling_elements(*self._wg(self.levels[1][1])))):
            a = 2 * m * k
            out += [bands(m, a, a + m), np.append(np.arange(a + m - 1, a - 1, -1), -1),
                    np.append(np.arange(a + m, a + 2 * m), -1)]
        return np.concatenate(out)


class ShadedSet:
    """A coin face set (fixed topology, moving points), lit on both sides."""

    def __init__(self, coin, parent, rgb, faces):
        sep = coin.SoSeparator()
        material = coin.SoMaterial()
        material.diffuseColor = rgb
        material.specularColor = (0.3, 0.3, 0.3)
        hints = coin.SoShapeHints()
        hints.vertexOrdering = coin.SoShapeHints.COUNTERCLOCKWISE
        hints.shapeType = coin.SoShapeHints.UNKNOWN_SHAPE_TYPE  # two-sided lighting
        hints.creaseAngle = 0.6
        self.coords = coin.SoCoordinate3()
        faceset = coin.SoIndexedFaceSet()
        faceset.coordIndex.setValues(0, len(faces), [int(i) for i in faces])
        for node in (material, hints, self.coords, faceset):
            sep.addChild(node)
        parent.addChild(sep)

    def move(self, points):
        self.coords.point.setValues(0, len(points), points.tolist())
