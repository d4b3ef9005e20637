"""The Harmonic Drive's child objects (its bodies and its sketch): found by the names the
drive keeps in its properties, made once, and kept in the drive's App::Part."""


def body(obj, prop):
    """A child body named in ``prop``, or None."""
    name = getattr(obj, prop, "")
    return obj.Document.getObject(name) if name else None


def set_body(obj, prop, name, shape):
    """Create (once) the child Part::Feature named in ``prop`` and give it ``shape``."""
    child = body(obj, prop)
    if child is None:
        child = obj.Document.addObject("Part::Feature", name)
        child.Label = f"{obj.Label}_{name}"
        setattr(obj, prop, child.Name)
        adopt(obj, child)
    child.Shape = shape
    return child


def adopt(obj, child):
    """Put a child (body or sketch) in the drive's App::Part, where the drive is in one,
    so that it moves with the Part (its placement is the drive's, local to the Part)."""
    container = obj.getParentGeoFeatureGroup() if hasattr(obj, "getParentGeoFeatureGroup") else None
    if container is not None and child not in container.Group:
        container.addObject(child)


def adopt_all(obj):
    """Move the existing children into the drive's container (after the drive moved)."""
    for prop in ("FlexsplineBody", "WaveGeneratorBody", "DynamicSplineBody", "ToothSpaceSketch"):
        child = body(obj, prop)
        if child is not None:
            adopt(obj, child)
