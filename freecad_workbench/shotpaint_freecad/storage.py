"""How a painted part keeps its data inside the .FCStd: two .npz files held
by App::PropertyFileIncluded properties.

The base file is written once, when the painted part is made: the mesh the
painting lives on (for a CAD part its tessellation, stored rather than redone
because a tessellation is only as repeatable as the mesher) and, for a CAD
part, the B-rep as BRep text and the face of each triangle. The paint file
holds the painting as one code string per base triangle (Painting.to_codes),
which Painting.from_codes turns back into the same leaves bit for bit.

Arrays only, no pickles: np.load runs with allow_pickle=False.
"""

import os
import shutil
import tempfile
import zipfile

import numpy as np

FORMAT_VERSION = 1


class StorageError(ValueError):
    """A stored file is missing, unreadable or does not fit its painted part."""


def _text_to_array(text):
    return np.frombuffer(text.encode("utf-8"), dtype=np.uint8)


def _array_to_text(array):
    return bytes(np.asarray(array, dtype=np.uint8)).decode("utf-8")


def _write_npz(name, arrays):
    """Writes arrays to a fresh temporary file called ``name`` and returns its
    path; the caller hands it to a file property, which copies it."""
    folder = tempfile.mkdtemp(prefix="shotpaint_")
    path = os.path.join(folder, name)
    with open(path, "wb") as f:
        np.savez(f, **arrays)
    return path


def _read_npz(path, what):
    if not path or not os.path.isfile(path):
        raise StorageError(f"the {what} file is missing from the document ({path or 'no file'})")
    if not zipfile.is_zipfile(path):
        raise StorageError(f"the {what} file {os.path.basename(path)} is not a Shotpaint .npz file")
    try:
        with np.load(path, allow_pickle=False) as data:
            return {k: data[k] for k in data.files}
    except (OSError, ValueError) as e:
        raise StorageError(f"the {what} file {os.path.basename(path)} cannot be read: {e}") from e


def write_base(points, triangles, kind, brep_text="", face_of=None):
    """The base file for a painted part; returns the temporary path."""
    arrays = {
        "version": np.array(FORMAT_VERSION),
        "kind": _text_to_array(kind),
        "points": np.ascontiguousarray(points, dtype=np.float64),
        "triangles": np.ascontiguousarray(triangles, dtype=np.uint32),
        "brep": _text_to_array(brep_text or ""),
    }
    if face_of is not None:
        arrays["face_of"] = np.ascontiguousarray(face_of, dtype=np.int64)
    return _write_npz("ShotpaintBase.npz", arrays)


def read_base(path):
    """dict: kind, points, triangles, brep (str, "" for a mesh), face_of or None."""
    data = _read_npz(path, "base mesh")
    for key in ("version", "kind", "points", "triangles", "brep"):
        if key not in data:
            raise StorageError(f"the base mesh file lacks '{key}'")
    if int(data["version"]) > FORMAT_VERSION:
        raise StorageError(f"the base mesh file has format {int(data['version'])}; this "
                           f"Shotpaint reads up to {FORMAT_VERSION}: update the workbench")
    return {
        "kind": _array_to_text(data["kind"]),
        "points": data["points"],
        "triangles": data["triangles"],
        "brep": _array_to_text(data["brep"]),
        "face_of": data.get("face_of"),
    }


def write_codes(codes):
    """The paint file: every code's UTF-8 bytes end to end, and their lengths."""
    encoded = [c.encode("utf-8") for c in codes]
    lengths = np.fromiter((len(e) for e in encoded), dtype=np.int64, count=len(encoded))
    blob = np.frombuffer(b"".join(encoded), dtype=np.uint8)
    return _write_npz("ShotpaintPaint.npz", {"version": np.array(FORMAT_VERSION),
                                             "lengths": lengths, "blob": blob})


def read_codes(path, triangle_count):
    """The codes of the paint file, checked against the base mesh's size."""
    data = _read_npz(path, "painting")
    if "lengths" not in data or "blob" not in data:
        raise StorageError("the painting file lacks its codes")
    lengths = data["lengths"]
    if len(lengths) != triangle_count:
        raise StorageError(f"the painting has {len(lengths)} triangles but its mesh has "
                           f"{triangle_count}")
    blob = bytes(data["blob"])
    if int(lengths.sum()) != len(blob):
        raise StorageError("the painting file is truncated")
    ends = np.cumsum(lengths)
    starts = ends - lengths
    return [blob[s:e].decode("utf-8") for s, e in zip(starts.tolist(), ends.tolist())]


def replace_file(source, target):
    """Copies source over target atomically (a reader sees the old or the new file)."""
    staging = target + ".new"
    shutil.copyfile(source, staging)
    os.replace(staging, target)


def discard(path):
    """Removes a temporary file written above (after a property copied it)."""
    try:
        os.remove(path)
        os.rmdir(os.path.dirname(path))
    except OSError:
        pass
