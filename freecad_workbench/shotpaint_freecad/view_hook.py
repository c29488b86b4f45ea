"""How the document layer shows a painted part without importing the GUI:
the GUI (InitGui.py) sets the factory at start-up, the document calls it for
each painted part it makes or reopens. Nothing here imports anything, so
setting the hook costs FreeCAD's start-up nothing."""

_factory = None


def set_view_provider_factory(factory):
    """factory(view_object) gives a painted part its view provider; None: none."""
    global _factory
    _factory = factory


def view_provider_factory():
    return _factory
