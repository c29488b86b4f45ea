"""Task panels: paint (palette, radius, eraser), boundaries, split and export.

Each panel is a FreeCAD task dialog (form + accept/reject). Errors land in the
report view as one sentence and in the panel's status line.
"""

import FreeCAD
import FreeCADGui as Gui
from PySide2 import QtCore, QtGui, QtWidgets

from . import document, gui_paint_tool, palette, results
from .gui_common import report_error

DIRECTIONS = (("Each region's mean normal", None), ("+X", (1, 0, 0)), ("-X", (-1, 0, 0)),
              ("+Y", (0, 1, 0)), ("-Y", (0, -1, 0)), ("+Z", (0, 0, 1)), ("-Z", (0, 0, -1)))


def show_panel(panel):
    """Show a panel in the task view, closing the one open before."""
    if Gui.Control.activeDialog():
        Gui.Control.closeDialog()
    Gui.Control.showDialog(panel)
    panel.opened()
    return panel


class _Panel:
    title = "Shotpaint"

    def __init__(self, obj):
        if obj is None:
            raise document.PaintedPartError("select a painted part first")
        self.obj = obj
        self.form = QtWidgets.QWidget()
        self.form.setWindowTitle(self.title)
        self.layout = QtWidgets.QVBoxLayout(self.form)
        self.status = QtWidgets.QLabel("")
        self.status.setWordWrap(True)

    def opened(self):
        pass

    def closed(self):
        pass

    def getStandardButtons(self):
        return int(QtWidgets.QDialogButtonBox.Close)

    def reject(self):
        self.closed()
        Gui.Control.closeDialog()
        return True

    accept = reject

    def _button(self, text, slot, tip=""):
        b = QtWidgets.QPushButton(text)
        b.setToolTip(tip)
        b.clicked.connect(lambda: self._guarded(text, slot))
        return b

    def _guarded(self, what, slot):
        try:
            slot()
        except Exception as exc:
            report_error(f"{what.rstrip('.').lower()} failed", exc)
            self.status.setText(str(exc))

    def _history_row(self, undo_text, redo_text):
        """Undo and redo buttons for the part's painting."""
        row = QtWidgets.QHBoxLayout()
        row.addWidget(self._button(undo_text, lambda: document.undo(self.obj)))
        row.addWidget(self._button(redo_text, lambda: document.redo(self.obj)))
        return row

    @staticmethod
    def _spin(lo, hi, value, decimals=3, suffix=""):
        box = QtWidgets.QDoubleSpinBox()
        box.setRange(lo, hi)
        box.setDecimals(decimals)
        box.setSuffix(suffix)
        box.setValue(value)
        return box


class PaintPanel(_Panel):
    title = "Shotpaint: paint"

    def __init__(self, obj, eraser=False):
        super().__init__(obj)
        self.palette = QtWidgets.QListWidget()
        self.palette.itemSelectionChanged.connect(self._pick_material)
        self.layout.addWidget(QtWidgets.QLabel("Materials"))
        self.layout.addWidget(self.palette)
        row = QtWidgets.QHBoxLayout()
        for text, slot in (("Add", self._add), ("Rename...", self._rename),
                           ("Colour...", self._recolor)):
            row.addWidget(self._button(text, slot))
        self.layout.addLayout(row)
        diagonal = document.painting_of(obj).diagonal
        form = QtWidgets.QFormLayout()
        self.radius = self._spin(diagonal * gui_paint_tool.RADIUS_LIMITS[0],
                                 diagonal * gui_paint_tool.RADIUS_LIMITS[1],
                                 float(getattr(obj.Radius, "Value", obj.Radius)), 4)
        self.radius.setToolTip("The sphere tool's radius (Ctrl+wheel in the view)")
        self.radius.valueChanged.connect(self._radius_changed)
        form.addRow("Radius", self.radius)
        self.eraser = QtWidgets.QCheckBox("Eraser (paint the base material)")
        self.eraser.setChecked(eraser)
        self.eraser.toggled.connect(self._eraser_changed)
        form.addRow(self.eraser)
        self.layout.addLayout(form)
        self.layout.addLayout(self._history_row("Undo stroke", "Redo stroke"))
        self.layout.addWidget(self.status)
        self.tool = None
        self._fill_palette()

    def opened(self):
        self.tool = gui_paint_tool.start_tool(self.obj, eraser=self.eraser.isChecked(),
                                              on_radius=self._radius_shown)

    def closed(self):
        gui_paint_tool.stop_active_tool()
        self.tool = None

    def _fill_palette(self):
        self.palette.blockSignals(True)
        self.palette.clear()
        for m in document.materials_of(self.obj):
            swatch = QtGui.QPixmap(16, 16)
            swatch.fill(QtGui.QColor(m["color"]))
            item = QtWidgets.QListWidgetItem(QtGui.QIcon(swatch), f"{m['id']}: {m['name']}")
            item.setData(QtCore.Qt.UserRole, m["id"])
            self.palette.addItem(item)
            if m["id"] == self.obj.ActiveMaterial:
                item.setSelected(True)
        self.palette.blockSignals(False)

    def _selected_id(self):
        items = self.palette.selectedItems()
        return int(items[0].data(QtCore.Qt.UserRole)) if items else int(self.obj.ActiveMaterial)

    def _pick_material(self):
        palette.set_active_material(self.obj, self._selected_id())

    def _add(self):
        entry = palette.add_material(self.obj)
        palette.set_active_material(self.obj, entry["id"])
        self._fill_palette()
        self.obj.ViewObject.Proxy.recolor()

    def _rename(self):
        mid = self._selected_id()
        name, ok = QtWidgets.QInputDialog.getText(self.form, "Rename material", "Name:",
                                                  text=palette.material(self.obj, mid)["name"])
        if ok and name.strip():
            palette.set_material(self.obj, mid, name=name.strip())
            self._fill_palette()

    def _recolor(self):
        mid = self._selected_id()
        color = QtWidgets.QColorDialog.getColor(
            QtGui.QColor(palette.material(self.obj, mid)["color"]), self.form)
        if color.isValid():
            palette.set_material(self.obj, mid, color=color.name())
            self._fill_palette()
            self.obj.ViewObject.Proxy.recolor()

    def _radius_changed(self, value):
        self.obj.Radius = value
        if self.tool is not None:
            self.tool.radius = value

    def _radius_shown(self, value):
        self.radius.blockSignals(True)
        self.radius.setValue(value)
        self.radius.blockSignals(False)
        self.obj.Radius = value

    def _eraser_changed(self, on):
        if self.tool is not None:
            self.tool.eraser = on


class BoundariesPanel(_Panel):
    title = "Shotpaint: boundaries"

    def __init__(self, obj):
        super().__init__(obj)
        from . import gui_preferences
        form = QtWidgets.QFormLayout()
        self.threshold = self._spin(1.0, 179.0, gui_preferences.corner_threshold_deg(), 1, " °")
        self.threshold.setToolTip("Painted leaves sticking out sharper than this are removed")
        form.addRow("Corner threshold", self.threshold)
        self.spacing = self._spin(0.0, 1e6, 0.0, 4)
        self.spacing.setToolTip("Distance between the curves' key points; 0: automatic")
        form.addRow("Key-point spacing", self.spacing)
        self.layout.addLayout(form)
        self.layout.addWidget(self._button("Filter sharp corners", self._filter))
        self.layout.addWidget(self._button("Trace boundaries", self._trace,
                                           "Make one wire per boundary curve"))
        self.layout.addWidget(self._button(
            "Repaint to smooth curves", self._repaint,
            "Make one mesh per material whose edges are the smooth curves, not the staircase"))

        trim = QtWidgets.QGroupBox("Trim a region")
        box = QtWidgets.QFormLayout(trim)
        self.region = QtWidgets.QComboBox()
        self.region.setToolTip("The painted region whose boundary the drawn line moves")
        box.addRow("Region", self.region)
        self.trim_button = QtWidgets.QPushButton("Draw the new course")
        self.trim_button.setCheckable(True)
        self.trim_button.setToolTip("Press on the region's boundary, drag the new course across "
                                    "the part, release on the same boundary")
        self.trim_button.toggled.connect(lambda on: self._guarded("Trim", lambda: self._trim(on)))
        box.addRow(self.trim_button)
        box.addRow(self._history_row("Undo", "Redo"))
        self.layout.addWidget(trim)
        self.layout.addWidget(self.status)
        self.tool = None
        self._fill_regions()
        self.region.currentIndexChanged.connect(self._region_changed)

    def closed(self):
        self._stop_trim()

    def _fill_regions(self):
        self.region.clear()
        for m in document.materials_of(self.obj):
            if m["id"] == 0:
                continue
            swatch = QtGui.QPixmap(16, 16)
            swatch.fill(QtGui.QColor(m["color"]))
            self.region.addItem(QtGui.QIcon(swatch), f"{m['id']}: {m['name']}", m["id"])
            if m["id"] == self.obj.ActiveMaterial:
                self.region.setCurrentIndex(self.region.count() - 1)

    def _region_id(self):
        data = self.region.currentData()
        return int(self.obj.ActiveMaterial if data is None else data)

    def _region_changed(self, _index):
        if self.tool is not None:
            self.tool.region = self._region_id()

    def _trim(self, on):
        from . import gui_trim_tool
        if not on:
            self._stop_trim()
            return
        self.tool = gui_trim_tool.start_trim(self.obj, region=self._region_id(),
                                             on_result=self._trimmed, on_error=self._trim_failed,
                                             on_stopped=self._stop_trim)
        self.status.setText("Press on the region's boundary, drag the new course, release on "
                            "the same boundary. Esc or the button ends.")

    def _stop_trim(self):
        if self.tool is not None:
            tool, self.tool = self.tool, None
            if gui_paint_tool.active_tool() is tool:
                gui_paint_tool.stop_active_tool()
        self.trim_button.blockSignals(True)
        self.trim_button.setChecked(False)
        self.trim_button.blockSignals(False)

    def _trimmed(self, r):
        self.status.setText(f"Trimmed: {r['trimmed']} leaves given material {r['other']}, "
                            f"{r['extended']} given the region; {r['stretch_length']:.4g} of "
                            "boundary replaced. Ctrl+Z undoes it.")

    def _trim_failed(self, exc):
        self.status.setText(f"Not trimmed: {exc}")

    def _filter(self):
        r = document.filter_corners(self.obj, self.threshold.value())
        self.status.setText(f"Corner filter: {r.get('reverted', 0)} leaves reverted, "
                            f"{r.get('filled', 0)} filled.")

    def _trace(self):
        wires = results.boundary_wires(self.obj, spacing=self.spacing.value())
        self.status.setText(f"{len(wires)} boundary wires made.")

    def _repaint(self):
        meshes = results.repainted_meshes(self.obj, spacing=self.spacing.value())
        self.status.setText(f"Repainted to the smooth curves: {len(meshes)} meshes, one per "
                            "material, in the part's smooth paint group.")


class _Cancelled(Exception):
    pass


class SplitPanel(_Panel):
    title = "Shotpaint: split"

    def __init__(self, obj):
        super().__init__(obj)
        from . import gui_preferences
        form = QtWidgets.QFormLayout()
        self.mode = QtWidgets.QComboBox()
        self.mode.addItems(list(results.SPLIT_MODES))
        self.mode.setCurrentText(obj.SplitMode)
        form.addRow("Mode", self.mode)
        thickness = float(obj.SkinThickness.Value) or gui_preferences.skin_thickness_mm()
        self.thickness = self._spin(0.001, 1e4, thickness, 3, " mm")
        form.addRow("Skin thickness", self.thickness)
        self.direction = QtWidgets.QComboBox()
        self.direction.addItems([label for label, _ in DIRECTIONS])
        form.addRow("Cut direction", self.direction)
        self.surface = QtWidgets.QComboBox()
        self.surface.addItems(list(results.CUT_SURFACES))
        self.surface.setCurrentText(getattr(obj, "CutSurface", "auto"))
        self.surface.setToolTip("sweep: each boundary swept along the cut direction; span: a "
                                "plane or smooth patch across each border loop (an end cut "
                                "off, a band's slice); auto: the sweep where it can cut, else "
                                "the span")
        form.addRow("Cut surface", self.surface)
        self.layout.addLayout(form)
        self.layout.addWidget(self._button("Split", self._run))
        self.report = QtWidgets.QPlainTextEdit()
        self.report.setReadOnly(True)
        self.layout.addWidget(self.report)
        self.layout.addWidget(self.status)

    def _run(self):
        progress = QtWidgets.QProgressDialog("Splitting...", "Cancel", 0, 0, Gui.getMainWindow())
        progress.setWindowModality(QtCore.Qt.WindowModal)
        progress.setMinimumDuration(0)
        progress.show()

        def on_step(name):  # called by the kernel as each step starts
            progress.setLabelText(f"Splitting: {name}")
            QtWidgets.QApplication.processEvents()
            if progress.wasCanceled():
                raise _Cancelled()

        try:
            direction = DIRECTIONS[self.direction.currentIndex()][1]
            bodies = results.split(self.obj, mode=self.mode.currentText(),
                                   thickness=self.thickness.value(), direction=direction,
                                   on_step=on_step, surface=self.surface.currentText())
        except _Cancelled:
            self.status.setText("Split cancelled.")
            FreeCAD.Console.PrintMessage("Shotpaint: split cancelled.\n")
            return
        except Exception as exc:
            if progress.wasCanceled():
                self.status.setText("Split cancelled.")
                return
            raise exc
        finally:
            progress.close()
        import json
        self.report.setPlainText(results.report_text(self.obj, json.loads(self.obj.SplitReport)))
        self.status.setText(f"{len(bodies)} bodies made.")


class ExportPanel(_Panel):
    title = "Shotpaint: export"
    FORMATS = (("STEP...", "STEP (*.step *.stp)"), ("3MF...", "3MF (*.3mf)"),
               ("STL...", "STL, one file per body (*.stl)"))

    def __init__(self, obj):
        super().__init__(obj)
        self.layout.addWidget(QtWidgets.QLabel("Export the split bodies as:"))
        for text, pattern in self.FORMATS:
            self.layout.addWidget(self._button(text, lambda p=pattern: self._export(p)))
        self.layout.addWidget(self.status)

    def _export(self, pattern):
        path, _ = QtWidgets.QFileDialog.getSaveFileName(self.form, "Export bodies", "", pattern)
        if not path:
            return
        written = results.export_bodies(self.obj, path)
        self.status.setText("Written: " + ", ".join(written))
        FreeCAD.Console.PrintMessage(f"Shotpaint: exported {len(written)} files\n")
