"""3D exports of a folded REBO: STL, 3MF, OBJ, PLY (mm) and GLB (metres, +Y up).

Every renderer takes what ``rebo_fold.fold3d`` makes: a ``FoldedRebo`` or
``FoldedDouble`` (the zero-thickness rest-state mesh; ``solid=True``
thickens it first, ``caps=True`` adds end plates) or a ``Solid``.  Units:

* STL has no unit field: millimetres, said in the 80-byte header;
* 3MF declares ``unit="millimeter"`` (written here with the standard library,
  one object per layer, so no extra XML dependency is needed);
* OBJ and PLY carry a comment saying millimetres;
* GLB is metres with +Y up, as glTF requires, so a web viewer shows the
  spring upright at true size: (x, y, z) mm -> (x, z, -y) / 1000.
"""

from __future__ import annotations

import io
import zipfile
from typing import Any
from xml.sax.saxutils import quoteattr

import numpy as np

from ..version import __version__

GLB_SCALE = 1e-3                      # mm -> m
Z_UP_TO_Y_UP = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])   # rows: new x, y, z
LAYER_COLOURS = {"outer": (214, 96, 77, 255), "inner": (67, 147, 195, 255), "single": (214, 96, 77, 255),
                 "solid": (200, 200, 200, 255)}


def _named_meshes(obj: Any, solid: bool = False, caps: bool = False) -> list[tuple[str, Any]]:
    """(name, trimesh) pieces of what is to be written, mm."""
    from ..fold3d.solid import Solid, solidify

    if isinstance(obj, Solid):
        return [("solid", obj.mesh)]
    if solid or caps:
        return [("solid", solidify(obj.layers, caps=caps).mesh)]
    if hasattr(obj, "layers"):
        return [(layer.part, layer.mesh) for layer in obj.layers]
    return [("mesh", obj)]          # a bare trimesh


def _one_mesh(obj: Any, solid: bool, caps: bool):
    import trimesh

    pieces = [m for _, m in _named_meshes(obj, solid, caps)]
    return pieces[0] if len(pieces) == 1 else trimesh.util.concatenate(pieces)


def render_stl(obj: Any, solid: bool = False, caps: bool = False, **_: Any) -> bytes:
    """Binary STL in millimetres (the unit is stated in the header)."""
    from trimesh.exchange.stl import export_stl

    data = bytearray(export_stl(_one_mesh(obj, solid, caps)))
    header = f"rebo_fold {__version__} binary STL, units: mm".encode()[:80]
    data[:80] = header.ljust(80, b" ")
    return bytes(data)


def render_obj(obj: Any, solid: bool = False, caps: bool = False, **_: Any) -> bytes:
    """Wavefront OBJ in millimetres (stated in the header comment)."""
    from trimesh.exchange.obj import export_obj

    text = export_obj(_one_mesh(obj, solid, caps), include_normals=False, include_color=False,
                      include_texture=False, header=f"rebo_fold {__version__}; units: mm")
    return text.encode()


def render_ply(obj: Any, solid: bool = False, caps: bool = False, **_: Any) -> bytes:
    """Binary PLY in millimetres (stated in a header comment)."""
    from trimesh.exchange.ply import export_ply

    data = export_ply(_one_mesh(obj, solid, caps), encoding="binary", include_attributes=False)
    first = data.index(b"\n") + 1        # after "ply"
    return data[:first] + f"comment rebo_fold {__version__}; units: mm\n".encode() + data[first:]


def render_3mf(obj: Any, solid: bool = False, caps: bool = False, **_: Any) -> bytes:
    """3MF core-spec package, ``unit="millimeter"``, one object per layer."""
    pieces = _named_meshes(obj, solid, caps)
    objects, items = [], []
    for oid, (name, mesh) in enumerate(pieces, start=1):
        v = np.asarray(mesh.vertices, dtype=float)
        f = np.asarray(mesh.faces, dtype=np.int64)
        verts = "".join(f'<vertex x="{x:.6f}" y="{y:.6f}" z="{z:.6f}"/>' for x, y, z in v.tolist())
        tris = "".join(f'<triangle v1="{a}" v2="{b}" v3="{c}"/>' for a, b, c in f.tolist())
        objects.append(f'<object id="{oid}" name={quoteattr(name)} type="model"><mesh><vertices>{verts}'
                       f'</vertices><triangles>{tris}</triangles></mesh></object>')
        items.append(f'<item objectid="{oid}"/>')
    model = ('<?xml version="1.0" encoding="UTF-8"?>\n'
             '<model unit="millimeter" xml:lang="en-US" '
             'xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02">'
             f'<metadata name="Application">rebo_fold {__version__}</metadata>'
             f'<resources>{"".join(objects)}</resources><build>{"".join(items)}</build></model>')
    content_types = ('<?xml version="1.0" encoding="UTF-8"?>\n'
                     '<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">'
                     '<Default Extension="rels" '
                     'ContentType="application/vnd.openxmlformats-package.relationships+xml"/>'
                     '<Default Extension="model" ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/>'
                     '</Types>')
    rels = ('<?xml version="1.0" encoding="UTF-8"?>\n'
            '<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">'
            '<Relationship Target="/3D/3dmodel.model" Id="rel0" '
            'Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/></Relationships>')
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
        # fixed timestamps keep the bytes reproducible
        for name, text in (("[Content_Types].xml", content_types), ("_rels/.rels", rels),
                           ("3D/3dmodel.model", model)):
            z.writestr(zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0)), text)
    return buf.getvalue()


def to_gltf_frame(vertices_mm: Any) -> np.ndarray:
    """Toolkit frame (mm, z up) to glTF's (metres, +Y up): (x, y, z) -> (x, z, -y) / 1000."""
    return np.asarray(vertices_mm, dtype=float) @ Z_UP_TO_Y_UP.T * GLB_SCALE


def glb_scene(pieces: list[tuple[str, Any, tuple[int, int, int, int]]]) -> bytes:
    """Binary glTF of (name, mesh in mm, RGBA colour) pieces: one coloured node each, metres, +Y up."""
    import trimesh

    scene = trimesh.Scene()
    for name, mesh, colour in pieces:
        m = trimesh.Trimesh(to_gltf_frame(mesh.vertices), mesh.faces, process=False)
        m.visual = trimesh.visual.ColorVisuals(m, face_colors=colour)
        scene.add_geometry(m, node_name=name, geom_name=name)
    scene.metadata.update({"units": "m", "up": "+Y", "source_units": "mm", "generator": f"rebo_fold {__version__}"})
    return trimesh.exchange.gltf.export_glb(scene)


def render_glb(obj: Any, solid: bool = False, caps: bool = False, **_: Any) -> bytes:
    """Binary glTF: metres, +Y up; one coloured node per layer."""
    return glb_scene([(name, mesh, LAYER_COLOURS.get(name, (180, 180, 180, 255)))
                      for name, mesh in _named_meshes(obj, solid, caps)])


MESH_FORMATS = ("stl", "3mf", "obj", "ply", "glb")


def file_meta(fmt: str) -> dict[str, Any]:
    """What the manifest says of a 3D file's numbers."""
    if fmt == "glb":
        return {"units": "m", "up": "+Y", "note": "glTF: metres, +Y up (converted from mm, z-up)"}
    return {"units": "mm"}
