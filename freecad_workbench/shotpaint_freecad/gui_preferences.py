"""Shotpaint's preferences page (Edit > Preferences > Shotpaint) and the values it keeps.

The values live in FreeCAD's parameter group PARAM_GROUP, so scripts and the
panels read the same numbers the page shows.
"""

import FreeCAD
from PySide2 import QtWidgets

PARAM_GROUP = "User parameter:BaseApp/Preferences/Mod/Shotpaint"

# name: (label, default, minimum, maximum, decimals, suffix)
SETTINGS = {
    "RadiusFraction": ("Default brush radius (fraction of the part's diagonal)",
                       0.02, 0.001, 0.5, 3, ""),
    "SkinThickness": ("Default skin thickness", 2.0, 0.01, 1000.0, 2, " mm"),
    "CornerThreshold": ("Sharp-corner threshold", 135.0, 1.0, 179.0, 1, " °"),
}


def _params():
    return FreeCAD.ParamGet(PARAM_GROUP)


def value(name):
    """The stored value of one setting (its default when never set)."""
    default = SETTINGS[name][1]
    return _params().GetFloat(name, default)


def radius_fraction():
    return value("RadiusFraction")


def skin_thickness_mm():
    return value("SkinThickness")


def corner_threshold_deg():
    return value("CornerThreshold")


HAPTIC_DEVICES = ("sim", "falcon", "spacemouse", "openhaptics")


def haptic_device():
    """The stylus the stylus command opens: sim (default), falcon, spacemouse, openhaptics."""
    name = _params().GetString("HapticDevice", "sim")
    return name if name in HAPTIC_DEVICES else "sim"


class ShotpaintPreferencePage:
    """A Python preference page: FreeCAD calls loadSettings/saveSettings."""

    def __init__(self, parent=None):
        self.form = QtWidgets.QWidget(parent)
        self.form.setWindowTitle("Shotpaint")
        layout = QtWidgets.QFormLayout(self.form)
        self.boxes = {}
        for name, (label, default, lo, hi, decimals, suffix) in SETTINGS.items():
            box = QtWidgets.QDoubleSpinBox(self.form)
            box.setRange(lo, hi)
            box.setDecimals(decimals)
            box.setSuffix(suffix)
            box.setValue(default)
            layout.addRow(label, box)
            self.boxes[name] = box
        self.device = QtWidgets.QComboBox(self.form)
        self.device.addItems(list(HAPTIC_DEVICES))
        layout.addRow("Haptic device (falls back to sim when absent)", self.device)

    def loadSettings(self):
        for name, box in self.boxes.items():
            box.setValue(value(name))
        self.device.setCurrentText(haptic_device())

    def saveSettings(self):
        params = _params()
        for name, box in self.boxes.items():
            params.SetFloat(name, float(box.value()))
        params.SetString("HapticDevice", self.device.currentText())


def register():
    import FreeCADGui
    FreeCADGui.addPreferencePage(ShotpaintPreferencePage, "Shotpaint")
