"""Drives whose proxy was lost come back alive, and a file tells a FreeCAD without
this workbench that the workbench is missing.

- Restore: a file saved by a FreeCAD that lacked the workbench stores the drive's
  proxy as null, so the drive would stay dead even where the workbench is installed.
  When a document is opened (restored, or activated: 0.20 signals no restore), each Part::FeaturePython that carries the drive's
  properties (ZCircular and ToothForm) but no proxy gets a new HarmonicDrive proxy
  (the design is all in its properties) and is marked for recompute.
- Save: while a document is written, each drive's Status reads MISSING, so that a
  FreeCAD without the workbench (which cannot run the drive) shows why; right after
  the write the live status is put back (the property does not mark the document
  modified).

Registered by Init.py through :func:`install`; light to import (FreeCAD is imported
only when a slot runs).
"""
#: what a drive's Status says in a file opened where the workbench is missing
MISSING = ("the Harmonic Drive workbench (freecad-harmonic) is missing: install it and reopen this file "
           "to recompute the drive (its design is kept in the properties)")


def is_drive(obj):
    props = getattr(obj, "PropertiesList", ())
    return getattr(obj, "TypeId", "") == "Part::FeaturePython" and "ZCircular" in props and "ToothForm" in props


def revive(doc):
    """Give every drive of ``doc`` without a proxy a new one; returns their names."""
    revived = []
    for obj in doc.Objects:
        if is_drive(obj) and getattr(obj, "Proxy", None) is None:
            from .feature import HarmonicDrive

            HarmonicDrive(obj)
            obj.Status = "revived: the proxy was lost (saved where the workbench was missing); rebuilt from " \
                         "the properties, recompute to refresh"
            obj.touch()
            revived.append(obj.Name)
        elif is_drive(obj) and obj.Status == MISSING:
            obj.Status = "restored: recompute to refresh"
    return revived


class Observer:
    """FreeCAD document observer (App.addDocumentObserver)."""

    def __init__(self):
        self._live = {}

    def slotActivateDocument(self, doc):
        """Fires right after a document is opened (FreeCAD 0.20 has no restore slot);
        revive() only touches drives that have no proxy, so later activations are free."""
        revive(doc)

    def slotFinishRestoreDocument(self, doc):  # FreeCAD 1.0
        revive(doc)

    def slotStartSaveDocument(self, doc, filename):
        self._live[doc.Name] = {}
        for obj in doc.Objects:
            if is_drive(obj):
                self._live[doc.Name][obj.Name] = obj.Status
                obj.Status = MISSING

    def slotFinishSaveDocument(self, doc, filename):
        for name, status in self._live.pop(doc.Name, {}).items():
            obj = doc.getObject(name)
            if obj is not None:
                obj.Status = status


_OBSERVER = []


def install():
    """Register the observer once per FreeCAD session."""
    if not _OBSERVER:
        import FreeCAD

        _OBSERVER.append(Observer())
        FreeCAD.addDocumentObserver(_OBSERVER[0])
    return _OBSERVER[0]
