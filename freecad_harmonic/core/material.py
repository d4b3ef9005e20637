"""The flexspline material and the stress analysis's settings (the design file's
"stress" object): one table of parameters, read by core.stress.StressSettings and, for
the material's E and nu, by the load analysis (core.load.STEEL)."""
from .params import Param

#: steel by default: a quenched and tempered alloy steel of the 42CrMo4 / 40CrNiMoA
#: kind used for flexsplines (typical handbook values; change them for your steel)
PARAMS = (
    Param("youngs_modulus", 210000.0, "MPa", "Young's modulus E of the flexspline material",
          low=1000.0, high=1.0e6),
    Param("poisson_ratio", 0.3, "1", "Poisson's ratio nu of the flexspline material", low=0.0, high=0.5,
          high_open=True),
    Param("fatigue_limit", 480.0, "MPa", "fatigue limit sigma_f in fully reversed bending", low=1.0, high=1.0e4),
    Param("ultimate_strength", 1000.0, "MPa", "ultimate tensile strength sigma_u", low=1.0, high=1.0e4),
    Param("model", "toothed", "", "stress model: toothed ring, or plain ring (no teeth, for the thin-ring check)",
          kind=str, choices=("toothed", "plain")),
    Param("mesh", "default", "", "mesh: default, or coarse (a quick preview)", kind=str,
          choices=("default", "coarse")),
    Param("wall", 0.0, "mm", "wall thickness t of the plain ring (0: the rim below the tooth roots)", low=0.0),
    Param("ring_width", 0.0, "mm", "face width of the plain ring (0: its wall thickness, a curved bar)", low=0.0),
    Param("support", "auto", "", "where the wave generator holds the bore: the whole bore surface (the "
          "bearing), its middle line (a ring free to bend anticlastically), auto: bore for the toothed "
          "ring, middle line for the plain ring", kind=str, choices=("auto", "bore", "midline")),
)

#: (E MPa, nu) of the default material
STEEL = tuple(next(p.default for p in PARAMS if p.key == key) for key in ("youngs_modulus", "poisson_ratio"))
