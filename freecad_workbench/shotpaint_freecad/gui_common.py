"""What every GUI module of the workbench shares, at the bottom of their
imports: the icons' folder and the one way a failure is reported."""

import os

import FreeCAD

ICON_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "icons")


def icon_path(name):
    return os.path.join(ICON_DIR, name)


def report_error(what, exc):
    """One sentence in the report view: what failed and why."""
    reason = str(exc).strip().rstrip(".") or type(exc).__name__
    FreeCAD.Console.PrintError(f"Shotpaint: {what}: {reason}.\n")
