"""The persistence protocol of a proxy whose state lives in its object's properties."""


class Stateless:
    """dumps/loads (FreeCAD 1.0) and __getstate__/__setstate__ (0.20) of a proxy that
    keeps nothing of its own: a schema number, so that FreeCAD 0.20 keeps the proxy
    (a state of None drops it when the file is reopened)."""

    def dumps(self):
        return {"schema": 1}

    def loads(self, state):
        return None

    __getstate__ = dumps
    __setstate__ = loads
