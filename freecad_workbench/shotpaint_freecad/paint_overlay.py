"""The painted mesh as Coin nodes, updated piecewise from numpy arrays.

Coin is fed from numpy because pivy copies an array in one call and a Python
list element by element. Each base triangle owns a run of "slots" (one slot =
one face of the overlay, three corners) in a chunk of neighbouring base
triangles; a stroke sample rewrites only the runs of the base triangles it
changed (Painting.changed_triangles / leaf_triangles), and only the touched
chunks go to OpenGL again. A base triangle that outgrows its run moves to a
roomier run at its chunk's end and its old run is collapsed to zero area.
PaintOverlay.rebuild (undo, redo, restore) packs everything again.
"""

import numpy as np
from pivy import coin

# Runs closer than this many slots are uploaded as one setValues call: a
# call costs about as much as 30 slots' values.
UPLOAD_GAP_SLOTS = 32
# Base triangles per chunk (per SoIndexedFaceSet).
CHUNK_BASES = 2048


def _ranges(starts, lengths):
    """All indices of the runs [starts[i], starts[i] + lengths[i])."""
    lengths = np.asarray(lengths, dtype=np.int64)
    total = int(lengths.sum())
    if total == 0:
        return np.zeros(0, dtype=np.int64)
    offsets = np.repeat(np.asarray(starts, dtype=np.int64) - np.cumsum(lengths) + lengths, lengths)
    return offsets + np.arange(total, dtype=np.int64)


def _runs(sorted_unique):
    """Split sorted slot indices into (first, count) runs, merging small gaps."""
    if len(sorted_unique) == 0:
        return []
    breaks = np.nonzero(np.diff(sorted_unique) > UPLOAD_GAP_SLOTS)[0]
    firsts = np.concatenate(([0], breaks + 1))
    lasts = np.concatenate((breaks, [len(sorted_unique) - 1]))
    return [(int(sorted_unique[a]), int(sorted_unique[b] - sorted_unique[a] + 1))
            for a, b in zip(firsts, lasts)]


def _morton_order(centres):
    """Indices sorting points along a Z-order curve (neighbours stay close)."""
    lo, span = centres.min(axis=0), np.ptp(centres, axis=0).max() or 1.0
    q = np.clip(((centres - lo) / span * 1023.0).astype(np.uint64), 0, 1023)
    key = np.zeros(len(q), dtype=np.uint64)
    for bit in range(10):
        for axis in range(3):
            key |= ((q[:, axis] >> np.uint64(bit)) & np.uint64(1)) << np.uint64(3 * bit + axis)
    return np.argsort(key, kind="stable")


class _Chunk:
    """The Coin nodes of a group of neighbouring base triangles, and their numpy
    mirrors. A change re-sends only the chunks it touches to OpenGL; the other
    chunks keep their render caches."""

    def __init__(self, parent):
        self.sep = coin.SoSeparator()
        self.material, self.normals = coin.SoMaterial(), coin.SoNormal()
        self.coords, self.faces = coin.SoCoordinate3(), coin.SoIndexedFaceSet()
        for node in (self.material, self.normals, self.coords, self.faces):
            self.sep.addChild(node)
        parent.addChild(self.sep)
        # pivy looks a field up by name on every attribute access: keep them.
        self.f_point, self.f_normal = self.coords.point, self.normals.vector
        self.f_color, self.f_index = self.material.diffuseColor, self.faces.coordIndex

    def fill(self, xyz, nrm, rgb, mats):
        """Replace everything: one slot per leaf, in the given order."""
        self.xyz, self.nrm, self.rgb, self.slot_material = xyz, nrm, rgb, mats
        self.used = len(mats)
        n = self.used
        self.f_point.setNum(n * 3)
        self.f_point.setValues(0, n * 3, xyz[:n * 3])
        self.f_normal.setNum(n)
        self.f_normal.setValues(0, n, nrm[:n])
        self.f_color.setNum(n)
        self.f_color.setValues(0, n, rgb[:n])
        self._set_face_index(0, n)

    def _set_face_index(self, first, end):
        """coordIndex for faces [first, end): 3 sequential corners then -1."""
        idx = np.empty((end - first, 4), dtype=np.int32)
        idx[:, :3] = np.arange(first * 3, end * 3, dtype=np.int32).reshape(-1, 3)
        idx[:, 3] = -1
        self.f_index.setNum(end * 4)
        self.f_index.setValues(first * 4, len(idx) * 4, idx.reshape(-1))

    def grow(self, needed):
        if needed <= len(self.slot_material):
            return
        cap = max(needed, int(len(self.slot_material) * 1.5) + 256)

        def grown(a, rows):
            out = np.zeros((rows,) + a.shape[1:], dtype=a.dtype)
            out[:len(a)] = a
            return out
        self.xyz, self.nrm = grown(self.xyz, cap * 3), grown(self.nrm, cap)
        self.rgb, self.slot_material = grown(self.rgb, cap), grown(self.slot_material, cap)

    def upload(self, dirty, first_new):
        """Send the dirty slots to Coin: `dirty` holds one array of slot indices
        per field (points, normals, colours); slots past first_new (new ones)
        go up in every field."""
        fields = (self.f_point, self.f_normal, self.f_color)
        values = (self.xyz.reshape(-1, 9), self.nrm, self.rgb)
        widths = (3, 1, 1)  # values per slot in each field
        for f in fields:
            f.enableNotify(False)
        grown = self.used > first_new
        if grown:
            self.f_point.setNum(self.used * 3)
            self.f_normal.setNum(self.used)
            self.f_color.setNum(self.used)
            fresh = np.arange(first_new, self.used)
            dirty = [np.union1d(d, fresh) for d in dirty]
        calls = 0
        # pivy copies a float64 array twice as fast as a float32 one (it reads
        # the values one by one either way), so the runs go up as float64.
        for f, v, width, slots in zip(fields, values, widths, dirty):
            for first, count in _runs(slots):
                block = v[first:first + count].reshape(-1, 3).astype(np.float64)
                f.setValues(first * width, count * width, block)
                calls += 1
        for f in fields:
            f.enableNotify(True)
            f.touch()
        if grown:
            self._set_face_index(first_new, self.used)
        return calls


class PaintOverlay:
    """The painted mesh in Coin: chunks of neighbouring base triangles, each a
    SoMaterial (PER_FACE) + SoNormal (PER_FACE) + SoCoordinate3 + SoIndexedFaceSet.

    Each base triangle owns a run of slots (a slot = a face, three corners) in
    its chunk; a sample rewrites only the runs of the bases it changed. A base
    that outgrows its run gets a roomier one at its chunk's end and its old run
    collapses to zero area; rebuild() packs everything again.
    """

    def __init__(self):
        self.root = coin.SoSeparator()
        hints = coin.SoShapeHints()
        hints.vertexOrdering = coin.SoShapeHints.COUNTERCLOCKWISE
        hints.shapeType = coin.SoShapeHints.UNKNOWN_SHAPE_TYPE  # lit from both sides
        material_binding = coin.SoMaterialBinding()
        material_binding.value = coin.SoMaterialBinding.PER_FACE
        normal_binding = coin.SoNormalBinding()
        normal_binding.value = coin.SoNormalBinding.PER_FACE
        for node in (hints, material_binding, normal_binding):
            self.root.addChild(node)
        self.chunk_root = coin.SoSeparator()
        self.root.addChild(self.chunk_root)
        self.chunks = []
        self.painting = None
        self.update_count = 0    # incremental updates since the last rebuild
        self.update_runs = 0     # setValues runs of the last update
        self.rebuild_count = 0

    @property
    def used(self):
        """Slots in use, all chunks (faces in the Coin nodes)."""
        return sum(c.used for c in self.chunks)

    def _set_base(self, painting):
        self.painting = painting
        pts = np.asarray(painting.base_points, dtype=np.float64)
        tris = np.asarray(painting.base_triangles, dtype=np.int64)
        a, b, c = pts[tris[:, 0]], pts[tris[:, 1]], pts[tris[:, 2]]
        face_n = np.cross(b - a, c - a)  # area-weighted
        vn = np.zeros_like(pts)
        for k in range(3):
            np.add.at(vn, tris[:, k], face_n)
        vn /= np.maximum(np.linalg.norm(vn, axis=1, keepdims=True), 1e-30)
        self.base_a, self.base_e0, self.base_e1 = a, b - a, c - a
        d00 = np.einsum("ij,ij->i", self.base_e0, self.base_e0)
        d01 = np.einsum("ij,ij->i", self.base_e0, self.base_e1)
        d11 = np.einsum("ij,ij->i", self.base_e1, self.base_e1)
        det = d00 * d11 - d01 * d01
        self.base_d = (d00, d01, d11, np.where(np.abs(det) > 1e-300, 1.0 / det, 0.0))
        self.base_vn = vn[tris]  # (m, 3, 3): vertex normals per base corner
        # Chunks and runs follow a Morton order of the base centroids, so that
        # one sample's bases lie in few chunks and few runs.
        order = _morton_order((a + b + c) / 3.0)
        self.rank = np.empty(len(order), dtype=np.int64)
        self.rank[order] = np.arange(len(order))
        self.chunk_of = self.rank // CHUNK_BASES
        self.chunk_root.removeAllChildren()
        self.chunks = [_Chunk(self.chunk_root) for _ in range(int(self.chunk_of.max()) + 1)]

    def _normals_for(self, corners, base_of):
        """One normal per leaf: the base's vertex normals interpolated at the
        leaf's centroid (smooth-looking, a third of per-corner normals)."""
        p = corners.mean(axis=1) - self.base_a[base_of]
        e0, e1 = self.base_e0[base_of], self.base_e1[base_of]
        d00, d01, d11, inv = (x[base_of] for x in self.base_d)
        d20 = np.einsum("ij,ij->i", p, e0)
        d21 = np.einsum("ij,ij->i", p, e1)
        v = (d11 * d20 - d01 * d21) * inv
        w = (d00 * d21 - d01 * d20) * inv
        vn = self.base_vn[base_of]  # (k, 3 base corners, 3)
        n = (1.0 - v - w)[:, None] * vn[:, 0] + v[:, None] * vn[:, 1] + w[:, None] * vn[:, 2]
        n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-30)
        return n.astype(np.float32)

    def rebuild(self, painting, colors):
        """Show the whole painting again (after undo, redo, restore or replace)."""
        if painting is not self.painting:
            self._set_base(painting)
        self.colors = colors
        leaves = painting.leaves()
        base_of = np.asarray(leaves["base_of"], dtype=np.int64)
        order = np.argsort(self.rank[base_of], kind="stable")
        base_of = base_of[order]
        corners = np.asarray(leaves["points"], dtype=np.float64)[
            np.asarray(leaves["triangles"], dtype=np.int64)[order]]
        mats = np.asarray(leaves["materials"], dtype=np.int64)[order]
        self.cap = np.bincount(base_of, minlength=len(self.rank)).astype(np.int64)
        leaf_chunk = self.chunk_of[base_of]
        bounds = np.searchsorted(leaf_chunk, np.arange(len(self.chunks) + 1))
        nrm = self._normals_for(corners, base_of)
        self.start = np.zeros(len(self.rank), dtype=np.int64)
        for c, chunk in enumerate(self.chunks):
            a, b = bounds[c], bounds[c + 1]
            chunk.fill(corners[a:b].reshape(-1, 3).astype(np.float32), nrm[a:b],
                       colors[mats[a:b]], mats[a:b].astype(np.int16))
        # A base's run starts where its first leaf landed in its chunk.
        pos = np.arange(len(base_of)) - bounds[leaf_chunk]
        firsts = np.r_[True, base_of[1:] != base_of[:-1]]
        self.start[base_of[firsts]] = pos[firsts]
        self.rebuild_count += 1
        self.update_count = 0

    def update(self, changed):
        """Rewrite only the runs of the base triangles in `changed`."""
        changed = np.unique(np.asarray(changed, dtype=np.int64))
        if len(changed) == 0:
            return 0
        got = self.painting.leaf_triangles(changed)
        base_of = np.asarray(got["base_of"], dtype=np.int64)
        order = np.argsort(base_of, kind="stable")
        base_of = base_of[order]
        corners = np.asarray(got["corners"], dtype=np.float64)[order]
        mats = np.asarray(got["materials"], dtype=np.int64)[order]
        nrm = self._normals_for(corners, base_of)
        counts = np.bincount(base_of, minlength=len(self.cap))
        # Rank of each leaf within its base: its slot is the run start plus that.
        within = np.arange(len(base_of)) - np.searchsorted(base_of, base_of, side="left")
        runs = 0
        chunk_ids = self.chunk_of[changed]
        for c in np.unique(chunk_ids).tolist():
            chunk = self.chunks[c]
            bases = changed[chunk_ids == c]
            first_new = chunk.used
            # The old runs collapse to a point of their base (zero area) below.
            old = _ranges(self.start[bases], self.cap[bases])
            old_owner = np.repeat(bases, self.cap[bases])
            grow = bases[counts[bases] > self.cap[bases]]
            if len(grow):  # roomier runs at the chunk's end
                sizes = counts[grow] + counts[grow] // 2 + 1
                self.start[grow] = chunk.used + np.cumsum(sizes) - sizes
                self.cap[grow] = sizes
                chunk.used += int(sizes.sum())
                chunk.grow(chunk.used)
                self._collapse(chunk, _ranges(self.start[grow], sizes), np.repeat(grow, sizes))
            mine = np.isin(base_of, bases)
            slots = self.start[base_of[mine]] + within[mine]
            # What the slots showed before, to send only the values that differ:
            # inside a stroke most leaves keep their corners and change colour.
            touched = np.union1d(old, slots)
            before = (chunk.xyz.reshape(-1, 9)[touched], chunk.nrm[touched], chunk.rgb[touched])
            self._collapse(chunk, old, old_owner)
            chunk.xyz.reshape(-1, 3, 3)[slots] = corners[mine]
            chunk.nrm[slots] = nrm[mine]
            chunk.slot_material[slots] = mats[mine]
            chunk.rgb[slots] = self.colors[mats[mine]]
            after = (chunk.xyz.reshape(-1, 9)[touched], chunk.nrm[touched], chunk.rgb[touched])
            dirty = [touched[np.any(x != y, axis=1)] for x, y in zip(before, after)]
            runs += chunk.upload(dirty, first_new)
        self.update_runs = runs
        self.update_count += 1
        return len(changed)

    def _collapse(self, chunk, slots, owners):
        chunk.xyz.reshape(-1, 3, 3)[slots] = self.base_a[owners][:, None, :]
        chunk.slot_material[slots] = 0
        chunk.rgb[slots] = self.colors[0]

    def wasteful(self):
        """True when collapsed slots outnumber the leaves' runs (time to pack)."""
        return self.used > 2 * max(int(self.cap.sum()), 1)

    def recolor(self, colors):
        """New palette colours: rewrite the colour of every face (rare)."""
        self.colors = colors
        for chunk in self.chunks:
            chunk.rgb[:chunk.used] = colors[chunk.slot_material[:chunk.used]]
            chunk.f_color.setValues(0, chunk.used, chunk.rgb[:chunk.used])

    def face_materials(self):
        """Material of each live face, all chunks (for tests)."""
        return np.concatenate([c.slot_material[:c.used] for c in self.chunks])

    def coin_face_corners(self):
        """The face corners as Coin holds them, all chunks, (S, 3, 3) (for tests; slow)."""
        return np.concatenate([np.array([v.getValue() for v in c.f_point.getValues(0)]).reshape(-1, 3, 3)
                               for c in self.chunks])

    def picked_faces_node(self, path):
        """True when a Coin pick path runs through one of the overlay's face sets."""
        return path.containsNode(self.chunk_root)
